#!/usr/bin/env python3
"""`visionpipe schema` checked with a real JSON Schema validator (python3-jsonschema, draft-07),
as an editor's YAML extension would use it:

- the schema itself is a valid draft-07 schema;
- no false alarms: every pipeline in pipelines/ and tests/core/cli/data/ that `visionpipe validate`
  accepts is accepted by the schema too;
- it catches what it can see: broken.yaml's unknown key, out-of-range value and unknown stage.

Usage: check_schema.py VISIONPIPE_CLI SOURCE_DIR SCRATCH_DIR
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema
import yaml


def main():
    cli, source_dir, scratch = sys.argv[1:4]
    os.makedirs(scratch, exist_ok=True)
    schema_file = os.path.join(scratch, "pipeline.schema.json")
    subprocess.run([cli, "schema", "-o", schema_file], check=True)
    with open(schema_file) as f:
        schema = json.load(f)
    jsonschema.Draft7Validator.check_schema(schema)
    validator = jsonschema.Draft7Validator(schema)

    passed, failed = 0, 0
    files = sorted(glob.glob(os.path.join(source_dir, "pipelines", "**", "*.yaml"), recursive=True))
    files += sorted(glob.glob(os.path.join(source_dir, "tests", "core", "cli", "data", "*.yaml")))
    pipelines = {}  # path -> document
    for path in files:
        try:
            with open(path) as f:
                doc = yaml.safe_load(f)
        except yaml.YAMLError:
            continue  # not a pipeline (e.g. an OpenCV FileStorage calibration file)
        if not isinstance(doc, dict) or not ({"nodes", "extends"} & doc.keys()):
            continue
        if "subgraph" in doc:
            continue  # a subgraph file: checked through the pipelines that use it
        pipelines[path] = doc
    # One `validate` for all of them (each is validated on its own; its JSON says which passed),
    # since every process loads every plugin. --no-file-checks: the schema speaks of keys and
    # values, not of whether the files they name exist here.
    out = subprocess.run([cli, "validate", "--no-file-checks", "--format", "json", *pipelines],
                         capture_output=True, text=True)
    try:
        report = json.loads(out.stdout)
    except json.JSONDecodeError:
        print(f"FAIL visionpipe validate wrote no JSON (exit {out.returncode}): {out.stderr}")
        return 1
    results = report["pipelines"] if "pipelines" in report else [report]
    accepted_by_file = {r["file"]: r["ok"] for r in results}
    if len(accepted_by_file) != len(pipelines):
        print(f"FAIL validate reported {len(accepted_by_file)} files of {len(pipelines)}")
        return 1
    for path, doc in pipelines.items():
        accepted = accepted_by_file[path]
        errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(doc)]
        name = os.path.relpath(path, source_dir)
        shipped = name.startswith("pipelines" + os.sep)
        if shipped and not accepted:
            print(f"FAIL {name}: a shipped pipeline does not validate")
            failed += 1
        elif accepted and errors:
            print(f"FAIL {name}: valid pipeline, but the schema objects: {errors}")
            failed += 1
        else:
            passed += 1

    broken = os.path.join(source_dir, "tests", "core", "cli", "data", "broken.yaml")
    with open(broken) as f:
        found = {tuple(e.absolute_path) for e in validator.iter_errors(yaml.safe_load(f))}
    expected = {("nodes", 0, "params"), ("nodes", 1, "params", "aperture_size"), ("nodes", 3, "stage")}
    if expected <= found:
        passed += 1
    else:
        print(f"FAIL broken.yaml: schema errors at {sorted(found)}, expected at least {sorted(expected)}")
        failed += 1

    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
