#!/usr/bin/env bash
# The merge job after a batch job array (scripts/slurm/batch-array.sbatch; docs/batch.md
# "Scale-out with Slurm"): runs
#   acsroute merge ROUTES [--base B] --out OUT/all OUT/shard-*
# which checks that the shards hold every candidate of ROUTES once and writes OUT/all/
# results.jsonl (in index order), summary.csv and batch-report.{html,md}, as one unsharded
# batch would.
#
# Usage: sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/merge.sbatch OUT ROUTES --base B
# (the ROUTES and --base of the array; ACSROUTE as there). As there, the job succeeds when the
# merge ran to the end whatever the verdicts, and fails (exit 2) when it stopped: a candidate
# missing or twice, a line of another route set, an OUT/all that holds a results.jsonl already.
#SBATCH --job-name=acsroute-merge
#SBATCH --output=slurm-%j.out
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --dependency=afterok:JOBID $0 OUT ROUTES [--base B]" >&2
  exit 2
fi
out="$1"
routes="$2"
shift 2
acsroute="${ACSROUTE:-acsroute}"
shopt -s nullglob
shards=("$out"/shard-*/)  # directories only
shards=("${shards[@]%/}")
if [ ${#shards[@]} -eq 0 ]; then
  echo "merge: no shard directories $out/shard-* (did the array run?)" >&2
  exit 2
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
set +e
"$acsroute" merge "$routes" "$@" --out "$out/all" "${shards[@]}" | tee "$log"
rc=${PIPESTATUS[0]}
set -e
if grep -q '^wrote ' "$log"; then
  echo "merge: complete (acsroute merge exit code $rc: 0 all feasible, 1 some infeasible," \
    "2 some error rows)"
  exit 0
fi
echo "merge: did not complete (acsroute merge exit code $rc)" >&2
exit "$rc"
