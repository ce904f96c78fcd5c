#!/usr/bin/env python3
"""Print the README's table of validation checks from `airship validate --json` output.

Usage: airship validate --json | python3 tests/readme_validation_table.py
The test `readme_lists_every_check` keeps the README's table equal to the command's output
(id, basis and verdict of every check, in order); regenerate the table with this script.
"""
import json
import sys

d = json.load(sys.stdin)
esc = lambda s: s.replace("|", "\\|")
print("| check | source | tolerance | basis | verdict |")
print("|---|---|---|---|---|")
for c in d["checks"]:
    print(f"| `{c['id']}` | {esc(c['source'])} | {esc(c['tolerance'])} | {c['basis']} | {c['verdict']} |")
