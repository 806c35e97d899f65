"""`type: mpc` chains from Python: cybercue.Washout loads config/washout/mpc.yaml,
cybercue.cue flies it and gives `cybercue cue`'s columns bit for bit, and a bad
MPC chain raises ValueError with the CLI's one-line message."""
import numpy as np

import cybercue
from conftest import CONFIG_DIR, assert_same_bits, cli_error, read_csv, run_cli, write_csv


def motion(rate=100.0, seconds=4.0):
    t = np.arange(int(seconds * rate) + 1) / rate
    return {
        "t": t,
        "fx": np.where(t > 1.0, 1.0, 0.0),
        "fy": 0.3 * np.sin(1.3 * t),
        "fz": 0.2 * np.sin(t),
        "p": 0.05 * np.sin(0.6 * t),
        "q": 0.04 * np.sin(1.1 * t),
        "r": 0.02 * np.sin(0.4 * t),
    }


def test_washout_loads_an_mpc_chain():
    w = cybercue.Washout("mpc")
    assert w.type == "mpc"
    assert w.channels == []
    assert cybercue.Washout("classical").type == "channels"


def test_cue_with_mpc_equals_cli(tmp_path):
    m = motion()
    write_csv(tmp_path / "m.csv", m)
    run_cli("cue", "--motion", tmp_path / "m.csv", "--washout", "mpc", "--specific-force", "incremental",
            "--no-actuator", "--no-figures", "--out", tmp_path / "out")
    cols, header = read_csv(tmp_path / "out" / "cue.csv")
    got = cybercue.cue(m, washout="mpc", specific_force="incremental", actuator=False)
    assert [k for k in got if k != "metrics"] == header
    for h in header:
        assert_same_bits(got[h], cols[h])
    # The surge step is cued: the pose moves (x or pitch tilt).
    assert np.max(np.abs(got["x"])) + np.max(np.abs(got["pitch"])) > 1e-3


def test_bad_mpc_chain_raises_the_cli_message(tmp_path):
    text = (CONFIG_DIR / "washout" / "mpc.yaml").read_text()
    text = text.replace("../platform/", str(CONFIG_DIR / "platform") + "/")
    text = text.replace("../perception/", str(CONFIG_DIR / "perception") + "/")
    text = text.replace("tilt_angle: 0.3", "tilt_angle: 0.3\n  tilt_rate: 0.05")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    m = motion(seconds=1.0)
    write_csv(tmp_path / "m.csv", m)
    want = cli_error("cue", "--motion", tmp_path / "m.csv", "--washout", bad, "--specific-force", "incremental",
                     "--no-figures", "--out", tmp_path / "out")
    assert "tilt_rate" in want and "rotation threshold" in want
    try:
        cybercue.Washout(str(bad))
    except ValueError as e:
        assert str(e) == want
    else:
        raise AssertionError("accepted")
