"""cybercue.simulate / cybercue.replay against `cybercue simulate` / `replay`:
the same numbers bit for bit as the run CSV the CLI writes."""
import threading

import numpy as np
import pytest

from conftest import CONFIG_DIR, assert_same_bits, cli_error, read_csv, run_cli, write_csv

# Replaying a run's own stick reproduces it up to the deg -> rad -> deg round
# trip of u (a few ulps), amplified by the loop over 9000 ticks.
kReplayRelTol = 1e-9


def assert_run_equals_csv(run, path):
    cols, header = read_csv(path)
    assert list(run) == header
    for name in header:
        if name == "limited":
            assert run[name].dtype == np.bool_
            assert np.array_equal(run[name], cols[name] == 1.0)
        else:
            assert run[name].dtype == np.float64
            assert_same_bits(run[name], cols[name], name)


@pytest.mark.parametrize(
    "condition,kwargs,flags",
    [
        ("k1-w0.5", dict(seed=7), ["--seed", "7"]),
        ("no-motion", dict(), []),
        ("one-to-one", dict(remnant=False), ["--remnant", "off"]),
        ("k0.8-w0.3", dict(pilot=CONFIG_DIR / "pilots" / "no-motion.yaml", seed=3),
         ["--pilot", CONFIG_DIR / "pilots" / "no-motion.yaml", "--seed", "3"]),
    ],
)
def test_simulate_matches_cli(cybercue, tmp_path, condition, kwargs, flags):
    out = tmp_path / "run.csv"
    run_cli("simulate", "--condition", condition, *flags, "--out", out)
    run = cybercue.simulate(condition, **kwargs)
    assert tuple(run) == cybercue.RUN_COLUMNS
    assert_run_equals_csv(run, out)


def test_simulate_seed_and_remnant(cybercue):
    a = cybercue.simulate("k1-w0.5", seed=1)
    b = cybercue.simulate("k1-w0.5", seed=2)
    assert not np.array_equal(a["u"], b["u"])  # the remnant differs
    c = cybercue.simulate("k1-w0.5", seed=1, remnant=False)
    d = cybercue.simulate("k1-w0.5", seed=2, remnant=False)
    assert_same_bits(c["u"], d["u"], "u without remnant")
    # The config given explicitly (a pathlib.Path) is the default one.
    e = cybercue.simulate("k1-w0.5", seed=1, config=CONFIG_DIR / "roll-tracking.yaml")
    assert_same_bits(e["u"], a["u"], "u with config=")
    # t_k = k dt, 90 s at 100 Hz.
    assert len(a["t"]) == 9000
    assert np.allclose(a["t"], np.arange(9000) * 0.01, rtol=0, atol=1e-9)


def test_replay_matches_cli(cybercue, tmp_path):
    sim = cybercue.simulate("k0.5-w0.5", seed=5)
    stick = tmp_path / "stick.csv"
    write_csv(stick, {"t": sim["t"], "u": sim["u"]})
    out = tmp_path / "replay.csv"
    run_cli("replay", "--condition", "k0.5-w0.5", "--stick", stick, "--out", out)
    from_file = cybercue.replay("k0.5-w0.5", stick)
    from_str = cybercue.replay("k0.5-w0.5", str(stick))
    from_array = cybercue.replay("k0.5-w0.5", sim["u"])
    for run in (from_file, from_str, from_array):
        assert_run_equals_csv(run, out)
    # Replaying the simulated pilot's stick flies the simulated run again.
    for name in ("phi", "e", "phi_w", "roll", "l1"):
        scale = np.max(np.abs(sim[name]))
        assert np.max(np.abs(from_array[name] - sim[name])) <= kReplayRelTol * scale, name


def test_concurrent_runs_give_what_one_thread_gives(cybercue):
    # The GIL is released during a run, so two threads can fly at once; they
    # must get what one thread gets. (Whether the runs overlapped in time is
    # not asserted: no timing in unit tests.)
    expect = cybercue.simulate("k1-w0.5", seed=11)
    got = [None, None]

    def fly(i):
        got[i] = cybercue.simulate("k1-w0.5", seed=11)

    threads = [threading.Thread(target=fly, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        for name in ("u", "phi", "l6"):
            assert_same_bits(g[name], expect[name], name)


def test_bad_condition_is_value_error_with_cli_message(cybercue, tmp_path):
    msg = cli_error("simulate", "--condition", "nope", "--out", tmp_path / "x.csv")
    with pytest.raises(ValueError) as e:
        cybercue.simulate("nope")
    assert str(e.value) == msg
    with pytest.raises(ValueError) as e:
        cybercue.replay("nope", np.zeros(9000))
    assert str(e.value) == msg


def test_bad_pilot_file_is_value_error_with_cli_message(cybercue, tmp_path):
    bad = tmp_path / "pilot.yaml"
    bad.write_text("K_v: 1.8\nT_L: 0.2\nbogus: 3\n")
    msg = cli_error("simulate", "--condition", "k1-w0.5", "--pilot", bad, "--out", tmp_path / "x.csv")
    with pytest.raises(ValueError) as e:
        cybercue.simulate("k1-w0.5", pilot=bad)
    assert str(e.value) == msg
    assert not (tmp_path / "x.csv").exists()


def test_bad_stick_file_is_value_error_with_cli_message(cybercue, tmp_path):
    stick = tmp_path / "stick.csv"
    write_csv(stick, {"t": np.arange(9000) * 0.02, "u": np.zeros(9000)})  # 50 Hz, not 100
    msg = cli_error("replay", "--condition", "k1-w0.5", "--stick", stick, "--out", tmp_path / "x.csv")
    with pytest.raises(ValueError) as e:
        cybercue.replay("k1-w0.5", stick)
    assert str(e.value) == msg
    assert "wrong sample rate" in msg


@pytest.mark.parametrize(
    "stick,fragment",
    [
        (np.zeros(10), "too short: 10 samples, need 9000"),
        (np.zeros((9000, 2)), "1-D array"),
        (np.r_[np.zeros(100), np.nan, np.zeros(8999)], "sample 100 is not finite"),
    ],
)
def test_bad_stick_array_is_value_error(cybercue, stick, fragment):
    with pytest.raises(ValueError, match=fragment):
        cybercue.replay("k1-w0.5", stick)


def test_simulate_with_pilot_dicts_matches_cli_pilot_files(cybercue, tmp_path):
    # An identify() result flies as `simulate --pilot result.json` does.
    runs = []
    for s in (1, 2):
        f = tmp_path / f"r{s}.csv"
        run_cli("simulate", "--condition", "k1-w0.5", "--seed", s, "--out", f)
        runs.append(f)
    result = tmp_path / "result.json"
    run_cli("identify", *runs, "--out", result)
    out = tmp_path / "identified.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--pilot", result, "--out", out)
    assert_run_equals_csv(cybercue.simulate("k1-w0.5", pilot=cybercue.identify(runs)), out)
    # A pilot's own keys, as a pilot YAML file flies.
    pilot = {"K_v": 1.5, "T_L": 0.25, "tau_v": 0.3, "K_m": 1.0, "tau_m": 0.2, "omega_nm": 11.0,
             "zeta_nm": 0.3, "remnant": {"K_n": 0.004, "T_n": 0.15}}
    yaml = tmp_path / "pilot.yaml"
    yaml.write_text("".join(f"{k}: {v!r}\n" for k, v in pilot.items() if k != "remnant") +
                    "remnant: {K_n: 0.004, T_n: 0.15}\n")
    out = tmp_path / "own.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--pilot", yaml, "--seed", 9, "--out", out)
    assert_run_equals_csv(cybercue.simulate("k1-w0.5", pilot=pilot, seed=9), out)
    with pytest.raises(ValueError, match="K_v"):
        cybercue.simulate("k1-w0.5", pilot=dict(pilot, K_v=-1.0))


def test_read_run_gives_what_simulate_gives(cybercue, tmp_path):
    out = tmp_path / "run.csv"
    run_cli("simulate", "--condition", "k0.5-w0.5", "--seed", 4, "--out", out)
    back = cybercue.read_run(out)
    assert_run_equals_csv(back, out)  # the independent reader of conftest
    sim = cybercue.simulate("k0.5-w0.5", seed=4)
    assert list(back) == list(sim)
    for name in sim:
        assert_same_bits(back[name], sim[name], name)
    with pytest.raises(ValueError) as e:
        cybercue.read_run(tmp_path / "missing.csv")
    assert str(e.value) == cli_error("identify", tmp_path / "missing.csv")
