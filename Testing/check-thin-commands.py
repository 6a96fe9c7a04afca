#!/usr/bin/env python3
"""The command line stays thin: no Run* function in Applications/src longer than 80 lines (signature to closing brace),
and the Applications sources smaller than Core's. Prints every offender; exits 1 if there is one.

usage: check-thin-commands.py CHECKOUT
"""
import pathlib
import re
import sys

LIMIT = 80
SIGNATURE = re.compile(r"^(Run\w*)\s*\(")


def run_functions(path):
    lines = path.read_text().split("\n")
    for number, line in enumerate(lines):
        match = SIGNATURE.match(line)
        if not match or line.rstrip().endswith(";"):
            continue
        # The return type sits on the line above (clang-format's AlwaysBreakAfterReturnType); the body ends at the
        # first closing brace in column 0.
        start = number - 1 if number > 0 and lines[number - 1].strip() else number
        for end in range(number, len(lines)):
            if lines[end].startswith("}"):
                yield match.group(1), start + 1, end - start + 1
                break


def source_lines(folder, patterns):
    return sum(len(p.read_text().split("\n")) - 1 for pattern in patterns for p in folder.glob(pattern))


def main(checkout):
    root = pathlib.Path(checkout)
    bad = 0
    for path in sorted((root / "Applications" / "src").glob("*.cxx")):
        for name, line, length in run_functions(path):
            if length > LIMIT:
                print(f"{path.relative_to(root)}:{line}: {name} is {length} lines (limit {LIMIT})")
                bad += 1
    applications = source_lines(root / "Applications", ["src/*.cxx", "include/*.h"])
    core = source_lines(root / "Modules" / "Core", ["src/*.cxx", "include/*.h", "include/*.hxx"])
    print(f"Applications {applications} lines, Core {core} lines")
    if applications >= core:
        print("Applications is not smaller than Core: move library logic into its module")
        bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
