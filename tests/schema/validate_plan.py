#!/usr/bin/env python3
"""Validates plan documents against idl/schema/kvp-plan-1.schema.json (python3-jsonschema).

usage: validate_plan.py SCHEMA FILE...   each FILE holds one JSON document, or with --lines one
document per line. Prints one line per invalid document (file, document, path, message) and
exits 1 if any is invalid, 0 otherwise.
"""
import json
import sys

import jsonschema


def main(argv):
    lines = "--lines" in argv
    args = [a for a in argv[1:] if a != "--lines"]
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(args[0]) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    bad = 0
    count = 0
    for name in args[1:]:
        with open(name) as f:
            docs = [json.loads(l) for l in f if l.strip()] if lines else [json.load(f)]
        for i, doc in enumerate(docs):
            count += 1
            for error in validator.iter_errors(doc):
                bad += 1
                path = "/".join(str(p) for p in error.absolute_path)
                print(f"{name}[{i}]: /{path}: {error.message[:300]}")
    print(f"{count} documents, {bad} errors")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
