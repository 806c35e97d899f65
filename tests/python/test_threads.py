"""The GIL is released during the long calls, shown without timing: the
interpreter's switch interval is set to 1000 s, so no thread can take the GIL
from a thread that holds it (the interpreter only hands it over when the
holder releases it). A counter thread that ticks while another thread is
inside a call can therefore only tick if the call released the GIL. The
control below shows the counter standing still during a call that holds the
GIL. And threads calling identify at once get what one thread gets."""
import sys
import threading
import time

import numpy as np
import pytest

from conftest import assert_same_bits, run_cli

kMaxCalls = 500         # a call is repeated until the counter ticks, at most this often
kMaxSeconds = 60.0      # or for this long (a loaded machine may not run the counter at once)
kControlCalls = 20      # the held-GIL control is deterministic: a few calls suffice
kSwitchInterval = 1000.0  # s: longer than any test


class Counter:
    """Ticks while `go` is set; each tick waits (releasing the GIL) 0.5 ms."""

    def __init__(self):
        self.n = 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self):
        while not self.stop.wait(0.0005):
            self.n += 1

    def __enter__(self):
        self.old = sys.getswitchinterval()
        sys.setswitchinterval(kSwitchInterval)
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        sys.setswitchinterval(self.old)


def ticks_during(call, max_calls=kMaxCalls, max_seconds=kMaxSeconds):
    """Counter ticks seen while `call` runs, stopping at the first call during
    which the counter moved (the caps bound a failing test, they are no
    timing assertion)."""
    end = time.monotonic() + max_seconds
    with Counter() as c:
        for _ in range(max_calls):
            before = c.n
            call()
            moved = c.n - before
            if moved or time.monotonic() > end:
                return moved
    return 0


@pytest.fixture(scope="module")
def inputs(cybercue, tmp_path_factory):
    run = cybercue.simulate("k1-w0.5", seed=2)
    poses = np.tile([0.05, -0.02, 0.01, 2.0, 1.0, -1.0], (20000, 1))
    f = tmp_path_factory.mktemp("threads") / "run.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--out", f)
    return {"run": run, "runs": [run, cybercue.simulate("k1-w0.5", seed=3)], "poses": poses,
            "legs": cybercue.ik(poses[:2000]), "file": f}


CALLS = {
    "simulate": lambda m, i: m.simulate("k1-w0.5"),
    "replay": lambda m, i: m.replay("k1-w0.5", i["run"]["u"]),
    "identify": lambda m, i: m.identify(i["runs"]),
    "frf": lambda m, i: m.frf(i["runs"]),
    "loop": lambda m, i: m.loop("k1-w0.5"),
    "ik": lambda m, i: m.ik(i["poses"]),
    "fk": lambda m, i: m.fk(i["legs"]),
    "read_run": lambda m, i: m.read_run(i["file"]),
}


def test_the_counter_stands_still_while_the_gil_is_held():
    # sum() over a range is one C call that never releases the GIL.
    assert ticks_during(lambda: sum(range(2_000_000)), max_calls=kControlCalls) == 0


@pytest.mark.parametrize("name", sorted(CALLS))
def test_long_calls_release_the_gil(cybercue, inputs, name):
    assert ticks_during(lambda: CALLS[name](cybercue, inputs)) > 0


def without_seconds(r):
    r = dict(r)
    assert isinstance(r.pop("seconds"), float)
    return r


def test_parallel_identify_gives_the_serial_results(cybercue, inputs):
    runs = inputs["runs"]
    jobs = [lambda: cybercue.identify(runs), lambda: cybercue.identify(runs[:1], model="visual", seed=3),
            lambda: cybercue.identify(runs, noise_ar=0)]
    serial = [without_seconds(j()) for j in jobs]
    assert serial[0] != serial[1]
    got = [None] * (2 * len(jobs))

    def work(i):
        got[i] = without_seconds(jobs[i % len(jobs)]())

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(got))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, g in enumerate(got):
        assert g == serial[i % len(jobs)], i


def test_parallel_frf_and_simulate_give_the_serial_results(cybercue, inputs):
    want_frf = cybercue.frf(inputs["runs"])
    want_run = cybercue.simulate("k0.5-w0.5", seed=4)
    got = {}

    def frf():
        got["frf"] = cybercue.frf(inputs["runs"])

    def sim():
        got["run"] = cybercue.simulate("k0.5-w0.5", seed=4)

    threads = [threading.Thread(target=f) for f in (frf, sim)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in ("hpv", "hpm"):
        assert_same_bits(got["frf"][k].view(np.float64), want_frf[k].view(np.float64), k)
    for k in ("u", "phi", "l4"):
        assert_same_bits(got["run"][k], want_run[k], k)
