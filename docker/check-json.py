#!/usr/bin/python3
"""Validates a JSON document against one of the JSON Schemas (draft 7) in schemas/, resolving the relative
$refs between the schema files from the same folder. Prints every violation with its JSON pointer.
Usage: docker/check-json.py SCHEMA_FILE DOCUMENT_FILE      (exit 0 valid, 1 invalid, 2 unreadable)
Needs Debian's python3-jsonschema (scripts/install-deps.sh all)."""
import json
import pathlib
import sys

import jsonschema


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    schema_path = pathlib.Path(sys.argv[1]).resolve()
    try:
        schema = json.loads(schema_path.read_text())
        document = json.loads(pathlib.Path(sys.argv[2]).read_text())
    except (OSError, ValueError) as e:
        print(f"check-json: {e}", file=sys.stderr)
        return 2
    jsonschema.Draft7Validator.check_schema(schema)
    resolver = jsonschema.RefResolver(base_uri=schema_path.as_uri(), referrer=schema)
    validator = jsonschema.Draft7Validator(schema, resolver=resolver)
    errors = sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path))
    for e in errors:
        pointer = "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in e.absolute_path)
        print(f"check-json: {pointer or '/'}: {e.message}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
