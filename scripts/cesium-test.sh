#!/usr/bin/env bash
# The CZML output read by the real CesiumJS in headless Chromium (docs/czml.md "Tests"):
#   1. installs the pinned CesiumJS and playwright-core (tests/cesium/package.json and
#      package-lock.json) with `npm ci` into BUILD_DIR/cesium-node (skipped when the lock file
#      is unchanged since the last install; npm's cache in ACSROUTE_NPM_CACHE, default
#      ~/.cache/acsroute-npm, outside the source tree);
#   2. writes CZML with `acsroute simulate --czml` for scenarios/paper-l1000.json (undated) and
#      scenarios/tle-coast-example.json (dated), and `acsroute run --czml` for the latter (with
#      every check's worst point), and the tool's own values for each with
#      BUILD_DIR/tests/cesium/acsroute_czml_expected (from the library's data, not the CZML);
#   3. serves them with Cesium's Build/Cesium on 127.0.0.1 (python3 -m http.server) and opens
#      tests/cesium/czml-check.html in headless Chromium (/usr/bin/chromium, or CHROMIUM) through
#      tests/cesium/run-browser.cjs: Cesium.CzmlDataSource.load of each file must give no load
#      error, the expected entities, and at sample nodes and between them the satellite's
#      position in FIXED to 1 m and its orientation to 1e-9 of the tool's values, the observation
#      point, the polylines' ends and the worst points to 1 m;
#   4. if WebGL works headless (SwiftShader), renders one frame of a Viewer with the last file
#      and saves BUILD_DIR/cesium-test/screenshot.png.
# Exit 0 all agree, 1 a mismatch or load error (printed), 2 bad usage or a missing tool. Kills
# the server on exit. About 40 s on 2 shared cores: npm ci ~10 s with a warm cache (only when the
# lock file changed), most of the rest the software rendering.
#
# Usage: bash scripts/cesium-test.sh BUILD_DIR   (BUILD_DIR holds the acsroute executable)
set -euo pipefail

repo_root="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -ne 1 ]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"
acsroute="$build/acsroute"
expected_tool="$build/tests/cesium/acsroute_czml_expected"
chromium="${CHROMIUM:-/usr/bin/chromium}"
npm_cache="${ACSROUTE_NPM_CACHE:-$HOME/.cache/acsroute-npm}"
fail() {
  echo "cesium-test: FAIL: $*" >&2
  exit 1
}
missing() {
  echo "cesium-test: $* (scripts/install-deps.sh installs it)" >&2
  exit 2
}
[ -x "$acsroute" ] || missing "no executable $acsroute (build first)"
if [ ! -x "$expected_tool" ]; then
  cmake --build "$build" --target acsroute_czml_expected -j2 >/dev/null ||
    fail "cannot build acsroute_czml_expected"
fi
for tool in node npm python3; do
  command -v "$tool" >/dev/null || missing "no $tool"
done
[ -x "$chromium" ] || missing "no chromium at $chromium"

t_start=$(date +%s.%N)
elapsed() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$(date +%s.%N)"; }

# --- 1. CesiumJS and the driver, pinned
node_dir="$build/cesium-node"
mkdir -p "$node_dir"
if ! cmp -s "$repo_root/tests/cesium/package-lock.json" "$node_dir/installed-lock.json" ||
  [ ! -f "$node_dir/node_modules/cesium/Build/Cesium/Cesium.js" ]; then
  echo "cesium-test: npm ci (Node $(node --version), cache $npm_cache)"
  cp "$repo_root/tests/cesium/package.json" "$repo_root/tests/cesium/package-lock.json" "$node_dir/"
  rm -f "$node_dir/installed-lock.json"
  t_npm=$(date +%s.%N)
  (cd "$node_dir" && timeout 600 npm ci --ignore-scripts --no-audit --no-fund --prefer-offline \
    --cache "$npm_cache" --loglevel=error) || fail "npm ci failed"
  cp "$repo_root/tests/cesium/package-lock.json" "$node_dir/installed-lock.json"
  echo "cesium-test: npm ci took $(elapsed "$t_npm") s"
else
  echo "cesium-test: CesiumJS and playwright-core already installed in $node_dir"
fi
cesium_build="$node_dir/node_modules/cesium/Build/Cesium"
echo "cesium-test: CesiumJS $(node -p "require('$node_dir/node_modules/cesium/package.json').version")," \
  "playwright-core $(node -p "require('$node_dir/node_modules/playwright-core/package.json').version")," \
  "$("$chromium" --version 2>/dev/null | head -1)"

# --- 2. the files and the tool's values
work="$build/cesium-test"
rm -rf "$work"
mkdir -p "$work/www"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then
    kill "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

www="$work/www"
ln -s "$cesium_build" "$www/cesium"
cp "$repo_root/tests/cesium/czml-check.html" "$www/"
make_case() {  # NAME COMMAND SCENARIO
  local name="$1" command="$2" scenario="$repo_root/$3"
  local rc=0
  "$acsroute" "$command" "$scenario" --json --czml "$www/$name.czml" >"$work/$name.json" ||
    rc=$?
  [ "$rc" -eq 0 ] || fail "acsroute $command $3 --czml exited $rc"
  [ -s "$www/$name.czml" ] || fail "acsroute $command $3 wrote no CZML"
  "$expected_tool" "$command" "$scenario" "$www/$name.expected.json" ||
    fail "acsroute_czml_expected $command $3 failed"
  echo "cesium-test: $name: acsroute $command $3 --czml ($(wc -c <"$www/$name.czml") bytes)"
}
make_case undated-simulate simulate scenarios/paper-l1000.json
make_case dated-simulate simulate scenarios/tle-coast-example.json
make_case dated-run run scenarios/tle-coast-example.json

# --- 3. the server and the browser
python3 -u -m http.server 0 --bind 127.0.0.1 --directory "$www" >"$work/server.log" 2>&1 &
server_pid=$!
port=""
for _ in $(seq 1 50); do
  port="$(sed -n 's/.*port \([0-9][0-9]*\).*/\1/p' "$work/server.log" | head -1)"
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || fail "the HTTP server did not start: $(cat "$work/server.log")"
echo "cesium-test: serving $www on 127.0.0.1:$port"

t_browser=$(date +%s.%N)
rc=0
NODE_PATH="$node_dir/node_modules" timeout 150 node "$repo_root/tests/cesium/run-browser.cjs" \
  "http://127.0.0.1:$port/czml-check.html?cases=undated-simulate,dated-simulate,dated-run" \
  "$work/screenshot.png" "$chromium" | tee "$work/browser.log" || rc=$?
echo "cesium-test: browser part took $(elapsed "$t_browser") s, all $(elapsed "$t_start") s"
[ "$rc" -eq 0 ] || fail "Cesium's reading of the CZML differs from the tool's values (above)"
if grep -q "RENDERED=1" "$work/browser.log"; then
  echo "cesium-test: WebGL rendering worked headless; screenshot $work/screenshot.png"
else
  echo "cesium-test: WebGL not available headless: data-source test only, no rendering"
fi
echo "cesium-test: OK"
