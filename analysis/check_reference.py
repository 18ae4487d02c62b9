#!/usr/bin/python3
"""Validate a reference-data folder: analysis/check_reference.py [folder]

Prints one line per file (file, source, number of scalars, curves, notes) and exits 0, or prints the
one-line error (file: field path: problem) to stderr and exits 1. Default folder: analysis/reference.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from edbd_reference import DEFAULT_FOLDER, ReferenceDataError, load_reference  # noqa: E402


def main(argv: list[str]) -> int:
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__.strip(), file=sys.stderr if len(argv) > 2 else sys.stdout)
        return 2 if len(argv) > 2 else 0
    folder = Path(argv[1]) if len(argv) == 2 else DEFAULT_FOLDER
    try:
        refs = load_reference(folder)
    except ReferenceDataError as e:
        print(e, file=sys.stderr)
        return 1
    for src in refs.sources:
        sub = refs.for_source(src.key)
        print(f"{src.file.name}: {src.key}: {len(sub.all_scalars)} scalars, {len(sub.all_curves)} curves, "
              f"{len(sub.all_notes)} notes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
