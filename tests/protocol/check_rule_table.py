#!/usr/bin/env python3
"""Every rule of protocol/PROTOCOL.md has a test: each bold [ID] of the text has a row in
tests/protocol/rules_to_tests.md, every row names a rule of the text, and every test a row names
is a TEST/TEST_F in tests/. Exit 1 with the list of what is missing."""
import pathlib
import re
import sys


def main(root):
    root = pathlib.Path(root)
    text = (root / "protocol" / "PROTOCOL.md").read_text(encoding="utf-8")
    rules = set(re.findall(r"\*\*\[([A-Z][0-9]+)\]", text))
    table = (root / "tests" / "protocol" / "rules_to_tests.md").read_text(encoding="utf-8")
    rows = {}
    for m in re.finditer(r"^\| \[([A-Z][0-9]+)\] \| (.+?) \|$", table, re.M):
        rows[m.group(1)] = [t.strip() for t in m.group(2).split(",") if t.strip()]
    defined = set()
    for source in (root / "tests").rglob("*.cpp"):
        for suite, name in re.findall(r"\bTEST(?:_F)?\(\s*(\w+)\s*,\s*(\w+)\s*\)", source.read_text(encoding="utf-8")):
            defined.add(suite + "." + name)
    problems = [f"rule [{r}] has no row in rules_to_tests.md" for r in sorted(rules - rows.keys())]
    problems += [f"row [{r}] names no rule of PROTOCOL.md" for r in sorted(rows.keys() - rules)]
    for rule, tests in sorted(rows.items()):
        if not tests:
            problems.append(f"rule [{rule}] has no test")
        problems += [f"rule [{rule}]: no test {t} in tests/" for t in tests if t not in defined]
    for p in problems:
        print(p)
    if not problems:
        print(f"ok: {len(rules)} rules, each with a test")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]))
