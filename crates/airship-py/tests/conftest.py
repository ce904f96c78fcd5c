"""Shared helpers: the `airship` binary the results are compared with, and its outputs.

The binary is `$AIRSHIP_CLI`, else `$CARGO_TARGET_DIR/release/airship`, else the workspace's
`target/release/airship` (built by `cargo test --release` / `cargo build --release` first).
"""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]


def cli_path() -> str:
    if os.environ.get("AIRSHIP_CLI"):
        return os.environ["AIRSHIP_CLI"]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return str(target / "release" / "airship")


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not os.access(path, os.X_OK):
        pytest.fail(f"{path}: the airship binary is not built (cargo build --release first)")

    def run(*args, ok=(0,)):
        p = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert p.returncode in ok, f"airship {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return p.stdout

    run.json = lambda *args, ok=(0,): json.loads(run(*args, "--json", ok=ok))
    return run


def read_csv_columns(path):
    """A CSV as numpy columns: Python's float() of each cell is the nearest double of the text,
    i.e. the number the CLI formatted (shortest round-trip digits), exactly."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {
        name: np.array([float(r[j]) for r in body]) for j, name in enumerate(header)
    }


def read_summary(text):
    """A batch summary CSV (stdout of `airship batch`) as columns; empty cells are NaN."""
    rows = list(csv.reader(text.strip().splitlines()))
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        if name in ("run", "scenario", "status"):
            out[name] = cells
        else:
            out[name] = np.array([float(c) if c else np.nan for c in cells])
    return out


def same_numbers(a, b):
    """Bit-identical arrays (NaN matching NaN)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))
