"""Shared helpers of the Python module's tests: the CLI they compare with, and
a CSV reader independent of the module (Python's float() is correctly rounded,
so the CLI's shortest round-trip decimals read back to the exact doubles)."""
import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE_DIR = Path(os.environ.get("CYBERCUE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CONFIG_DIR = Path(os.environ.get("CYBERCUE_CONFIG_DIR", SOURCE_DIR / "config"))
CLI = os.environ.get("CYBERCUE_BIN", str(SOURCE_DIR / "build" / "bin" / "cybercue"))
ERROR_PREFIX = "cybercue: error: "


def run_cli(*args, check=True):
    """Runs the cybercue CLI; returns the CompletedProcess (text)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"cybercue {' '.join(map(str, args))} failed: {p.stderr}")
    return p


def cli_error(*args):
    """The one-line message the CLI prints for bad input (exit 1)."""
    p = run_cli(*args, check=False)
    assert p.returncode == 1, (p.returncode, p.stderr)
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith(ERROR_PREFIX), line
    return line[len(ERROR_PREFIX):]


def read_csv(path):
    """{column: float64 array} and the header order of a CSV file."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {h: np.array([float(r[i]) for r in rows[1:]], dtype=np.float64) for i, h in enumerate(header)}
    return cols, header


def write_csv(path, columns):
    """Writes {name: array} with repr() (shortest round-trip) decimals."""
    names = list(columns)
    n = len(columns[names[0]])
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for i in range(n):
            f.write(",".join(repr(float(columns[c][i])) for c in names) + "\n")


def assert_same_bits(a, b, what=""):
    """Exactly the same doubles, except that -0 equals 0: the CLI prints -0 as
    0 (io::FormatDouble), so a CSV cannot tell them apart."""
    a = np.asarray(a, dtype=np.float64) + 0.0  # -0 + 0 = +0
    b = np.asarray(b, dtype=np.float64) + 0.0
    assert a.shape == b.shape, (what, a.shape, b.shape)
    bad = np.flatnonzero(a.view(np.uint64) != b.view(np.uint64))
    assert bad.size == 0, f"{what}: {bad.size} values differ, first at {bad[0]}: {a.flat[bad[0]]!r} vs {b.flat[bad[0]]!r}"


@pytest.fixture(scope="session")
def cybercue():
    import cybercue as m
    return m
