#!/usr/bin/python3
"""The layer rule of docs/architecture.md: a file in src/<folder>/ may #include "<other>/..." only
for the folders listed in <folder>'s row of the table there, and every folder of src/ has a row.

Usage: check_layers.py <docs/architecture.md> <src folder>
Prints one line per violation (file:line: what) and exits 1 if there is any, else 0."""
import pathlib
import re
import sys

ROW = re.compile(r"^\|\s*`src/([A-Za-z0-9_]+)/`\s*\|.*\|\s*([A-Za-z0-9_, ]+?)\s*\|\s*$")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SOURCES = (".hpp", ".cpp", ".h", ".hpp.in")


def layer_table(markdown):
    """{folder: set of folders it may include} from the rows `src/<folder>/` | ... | a, b |."""
    table = {}
    for line in markdown.splitlines():
        m = ROW.match(line)
        if m:
            table[m.group(1)] = {name.strip() for name in m.group(2).split(",") if name.strip()}
    return table


def violations(src, table):
    src = pathlib.Path(src)
    found = []
    folders = sorted(p.name for p in src.iterdir() if p.is_dir())
    for folder in folders:
        if folder not in table:
            found.append(f"{src / folder}: no row for src/{folder}/ in the layer table of docs/architecture.md")
    for folder, allowed in sorted(table.items()):
        for name in sorted(allowed - set(table)):
            found.append(f"docs/architecture.md: src/{folder}/ may include '{name}', which is no folder of the table")
    for path in sorted(src.rglob("*")):
        if not path.is_file() or not path.name.endswith(SOURCES):
            continue
        folder = path.relative_to(src).parts[0]
        if folder not in table:
            continue  # reported above
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1).split("/")[0]
            if "/" not in m.group(1) or target not in table:
                found.append(f"{path}:{number}: #include \"{m.group(1)}\" names no folder of src/ "
                             f"(project headers are \"folder/file.hpp\", external ones <...>)")
            elif target not in table[folder]:
                found.append(f"{path}:{number}: src/{folder}/ may not include \"{m.group(1)}\" "
                             f"(allowed: {', '.join(sorted(table[folder]))}; docs/architecture.md)")
    return found


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    table = layer_table(pathlib.Path(argv[1]).read_text())
    if not table:
        sys.exit(f"{argv[1]}: no layer table (rows | `src/<folder>/` | ... | may include |)")
    found = violations(argv[2], table)
    for v in found:
        print(v)
    if found:
        print(f"layers: {len(found)} violation(s) of the layer rule")
        return 1
    print(f"layers: {len(table)} folders, every include follows docs/architecture.md")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
