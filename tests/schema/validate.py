"""validate.py SCHEMA JSON... - checks JSON files against a JSON schema
(draft 2020-12) with python3-jsonschema; prints the first error of each
failing file and exits 1 when any fails."""
import json
import sys

import jsonschema


def main(argv):
    with open(argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    status = 0
    for path in argv[2:]:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.path))
        if errors:
            e = errors[0]
            where = "/".join(str(p) for p in e.path) or "(top)"
            print("%s: %s: %s" % (path, where, e.message))
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
