#!/usr/bin/python3
"""The JSON Schema of `acsroute schema` against an independent validator (Debian's
python3-jsonschema, Draft7Validator): the schema is a valid draft-07 schema; every shipped
scenario (scenarios/*.json but the sweeps), the valid scenarios of tests/data and the variant
examples of tests/data/schema-valid/ (which the loader must accept as well) pass it; every
file of tests/data/schema-bad/both/ is rejected by the schema AND by the loader (`acsroute check
FILE` exits 2 with the manifest's message fragment on stderr); every file of
tests/data/schema-bad/loader-only/ is rejected by the loader and accepted by the schema (the rules
a JSON Schema cannot express, docs/schema.md).

Usage: validate_scenario_schema.py ACSROUTE SOURCE_DIR
Exit: 0 all as expected, 1 some case not, 77 python3-jsonschema missing (skipped).
Run with /usr/bin/python3: Debian's modules are not on a pyenv python's path.
"""
import glob
import json
import os
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    print("validate_scenario_schema: python3-jsonschema is not installed "
          "(scripts/install-deps.sh): skipped")
    sys.exit(77)


def load(path):
    # utf-8-sig: the loader accepts a byte-order mark, and so must the test.
    with open(path, encoding="utf-8-sig") as f:
        return json.load(f)


def main():
    acsroute, source = sys.argv[1], sys.argv[2]
    failures = []

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "scenario.schema.json")
        r = subprocess.run([acsroute, "schema", "--out", out], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"acsroute schema --out exited {r.returncode}: {r.stderr}")
            return 1
        schema = load(out)
    if schema.get("$schema") != "http://json-schema.org/draft-07/schema#":
        failures.append(f"$schema is {schema.get('$schema')!r}, expected draft-07")
    try:
        jsonschema.Draft7Validator.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        print(f"the schema is not a valid draft-07 schema: {e.message} at {list(e.path)}")
        return 1
    validator = jsonschema.Draft7Validator(schema)

    def errors(doc):
        return sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))

    # Shipped and test scenarios that the loader accepts: the schema must accept them too.
    valid = [p for p in sorted(glob.glob(os.path.join(source, "scenarios", "*.json")))
             if "axes" not in load(p)]  # a sweep (gains-example.json) is not a scenario
    valid += [os.path.join(source, "tests", "data", "scenario", n)
              for n in ("paper.json", "geojson_route.json")]
    valid += [os.path.join(source, "tests", "data", "malformed", "valid", "scenario.json"),
              os.path.join(source, "tests", "data", "malformed", "files",
                           "bom_scenario_valid.json"),
              os.path.join(source, "tests", "data", "malformed", "files",
                           "crlf_scenario_valid.json")]
    # Valid files of the variants the shipped scenarios do not use (OMM, kepler_j2, custom
    # Earth, pyramid and custom wheels, blur, propagation): the loader must accept them too.
    variants = sorted(glob.glob(os.path.join(source, "tests", "data", "schema-valid", "*.json")))
    for p in variants:
        r = subprocess.run([acsroute, "check", p], capture_output=True, text=True, timeout=300)
        if r.returncode not in (0, 1):
            failures.append(f"{os.path.relpath(p, source)}: the loader rejects it (exit "
                            f"{r.returncode}): {r.stderr.strip()}")
    valid += variants
    if len(valid) < 14:
        failures.append(f"only {len(valid)} valid scenarios found")
    for p in valid:
        errs = errors(load(p))
        if errs:
            e = errs[0]
            failures.append(f"{os.path.relpath(p, source)}: the schema rejects a valid scenario: "
                            f"{'.'.join(map(str, e.absolute_path))}: {e.message}")
        else:
            print(f"ok valid        {os.path.relpath(p, source)}")

    bad_dir = os.path.join(source, "tests", "data", "schema-bad")
    manifest = load(os.path.join(bad_dir, "cases.json"))
    for kind, directory, schema_rejects in (("both", "both", True),
                                            ("loader_only", "loader-only", False)):
        cases = manifest[kind]
        files = sorted(os.path.splitext(os.path.basename(p))[0]
                       for p in glob.glob(os.path.join(bad_dir, directory, "*.json")))
        if sorted(cases) != files:
            failures.append(f"{directory}/: files {files} differ from the manifest's {kind} cases "
                            f"{sorted(cases)}")
        if kind == "both" and len(files) < 15:
            failures.append(f"{directory}/: only {len(files)} cases")
        for name in files:
            path = os.path.join(bad_dir, directory, name + ".json")
            rel = os.path.relpath(path, source)
            r = subprocess.run([acsroute, "check", path], capture_output=True, text=True,
                               timeout=120)
            fragment = cases.get(name, "")
            if r.returncode != 2 or f"{path}: {fragment}" not in r.stderr:
                failures.append(f"{rel}: the loader gave exit {r.returncode} and {r.stderr.strip()!r}"
                                f", expected exit 2 and '{path}: {fragment}'")
                continue
            errs = errors(load(path))
            if schema_rejects and not errs:
                failures.append(f"{rel}: the loader rejects it but the schema accepts it")
            elif not schema_rejects and errs:
                e = errs[0]
                failures.append(f"{rel}: a loader-only case that the schema rejects: "
                                f"{'.'.join(map(str, e.absolute_path))}: {e.message}")
            else:
                where = f" (schema: {'.'.join(map(str, errs[0].absolute_path)) or '(top)'}: " \
                        f"{errs[0].message[:80]})" if errs else ""
                print(f"ok {kind:<12} {name}{where}")

    for f in failures:
        print("FAIL " + f)
    print(f"validate_scenario_schema: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
