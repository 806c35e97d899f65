"""No call writes to stdout: file descriptor 1 (where C++ printf/std::cout and
Python print both end up) is captured around each call and must stay empty;
C's stdio buffers are flushed before the capture is read, so buffered printf
output would be seen too. The bad-input calls are included: their message goes
into the ValueError."""
import ctypes
import warnings

import numpy as np
import pytest

from conftest import CONFIG_DIR

PILOT = CONFIG_DIR / "pilots" / "motion.yaml"


@pytest.fixture(scope="module")
def run(cybercue):
    return cybercue.simulate("k1-w0.5", seed=3)


CALLS = {
    "simulate": lambda m, r, tmp: m.simulate("k1-w0.5", pilot=PILOT, washout="classical"),
    "replay": lambda m, r, tmp: m.replay("k0.5-w0.5", r["u"]),
    "identify": lambda m, r, tmp: m.identify(r),
    "frf": lambda m, r, tmp: m.frf(r, pilot=PILOT),
    "loop": lambda m, r, tmp: m.loop("k1-w0.5", hold=True),
    "criterion": lambda m, r, tmp: m.criterion(),
    "ik": lambda m, r, tmp: m.ik([[0, 0, 0, 0, 0, 0], [0, 0, -1.0, 0, 0, 0]]),  # warns: to stderr
    "fk": lambda m, r, tmp: m.fk(m.ik([0.1, 0, 0, 1, 2, 3])),
    "read_run": lambda m, r, tmp: m.read_run(write_run(m, tmp)),
    "load_config": lambda m, r, tmp: m.load_config(),
    "load_platform": lambda m, r, tmp: m.load_platform(),
    "load_washout": lambda m, r, tmp: m.load_washout("classical").channels,
    "load_pilot": lambda m, r, tmp: m.load_pilot(PILOT).hpv(np.ones(3)),
    "config_dir": lambda m, r, tmp: m.config_dir(),
}

BAD_CALLS = {
    "simulate": lambda m, tmp: m.simulate("nope"),
    "identify": lambda m, tmp: m.identify(tmp / "missing.csv"),
    "frf": lambda m, tmp: m.frf([]),
    "loop": lambda m, tmp: m.loop("k1-w0.5", pilot=tmp / "missing.yaml"),
    "fk": lambda m, tmp: m.fk([9.0] * 6),
    "load_washout": lambda m, tmp: m.load_washout("no-such-chain"),
}


LIBC = ctypes.CDLL(None)


def fd1_after(call):
    """What reached fd 1 during call(), C stdio flushed."""
    call()
    LIBC.fflush(None)


def write_run(m, tmp):
    """A run file written here from simulate()'s arrays (the module writes none)."""
    r = m.simulate("k1-w0.5", remnant=False)
    f = tmp / "run.csv"
    cols = list(r)
    with open(f, "w") as out:
        out.write(",".join(cols) + "\n")
        for i in range(len(r["t"])):
            out.write(",".join(repr(float(r[c][i])) if c != "limited" else str(int(r[c][i])) for c in cols) + "\n")
    return f


@pytest.mark.parametrize("name", sorted(CALLS))
def test_calls_print_nothing_to_stdout(cybercue, run, tmp_path, capfd, name):
    capfd.readouterr()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fd1_after(lambda: CALLS[name](cybercue, run, tmp_path))
    out, _ = capfd.readouterr()
    assert out == ""


@pytest.mark.parametrize("name", sorted(BAD_CALLS))
def test_bad_calls_print_nothing_to_stdout(cybercue, tmp_path, capfd, name):
    capfd.readouterr()
    with pytest.raises(ValueError):
        fd1_after(lambda: BAD_CALLS[name](cybercue, tmp_path))
    LIBC.fflush(None)
    out, _ = capfd.readouterr()
    assert out == ""


def test_the_capture_sees_buffered_c_output(capfd):
    # The check can fail: C's buffered printf is captured once flushed.
    capfd.readouterr()
    fd1_after(lambda: LIBC.printf(b"x"))
    assert capfd.readouterr().out == "x"
