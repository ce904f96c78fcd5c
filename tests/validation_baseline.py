#!/usr/bin/env python3
"""Compare `airship validate --json` output with the committed baseline of passing checks.

    python3 tests/validation_baseline.py VALIDATION.json            # CI: fail on a regression
    python3 tests/validation_baseline.py VALIDATION.json --update   # rewrite the baseline

tests/validation_baseline.json lists the ids of the checks that passed when it was last updated.
A check in it that no longer passes (fails, turns into a known miss, or disappears) is a
regression: exit status 1. Checks that fail and are not in the baseline are reported, not fatal;
checks that pass and are not in the baseline are reported as candidates for `--update`.
"""

import json
import os
import sys

BASELINE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "validation_baseline.json")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        sys.exit(__doc__)
    with open(args[0]) as f:
        report = json.load(f)
    verdict = {c["id"]: c["verdict"] for c in report["checks"]}
    passing = [c["id"] for c in report["checks"] if c["verdict"] == "pass"]
    if "--update" in sys.argv:
        with open(BASELINE, "w") as f:
            json.dump({"passed": passing}, f, indent=2)
            f.write("\n")
        print(f"baseline: {len(passing)} passing checks written to {BASELINE}")
        return 0
    with open(BASELINE) as f:
        base = json.load(f)["passed"]
    regressions = [i for i in base if verdict.get(i) != "pass"]
    new = [i for i in passing if i not in base]
    failing = [i for i, v in verdict.items() if v == "fail" and i not in base]
    print(f"validate: {report['passed']} passed, {report['failed']} failed; "
          f"baseline {len(base)} checks")
    for i in failing:
        print(f"  failing (not in the baseline): {i}")
    for i in new:
        print(f"  passing, not yet in the baseline (update with --update): {i}")
    for i in regressions:
        print(f"REGRESSION: {i} passed in the baseline, now {verdict.get(i, 'missing')}")
    return 1 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())
