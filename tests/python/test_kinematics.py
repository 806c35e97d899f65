"""cybercue.ik / fk / criterion against `cybercue ik`, `fk`, `criterion --json`,
and against independent formulas: the leg vectors of a 6-6 Stewart platform
computed here in numpy from the platform file, and Eq. (1)'s washout
K s/(s + omega) evaluated at Schroeder's 1 rad/s."""
import json
import math
import re

import numpy as np
import pytest

from conftest import CONFIG_DIR, assert_same_bits, cli_error, read_csv, run_cli, write_csv

PLATFORM = CONFIG_DIR / "platform" / "simona.yaml"
kIkTol = 1e-12        # m, numpy's leg vectors vs the library's
kFkResidualTol = 1e-9  # m, StewartPlatform::kFkTolerance: |ik(fk(l)) - l|
kFkPoseTol = 1e-6      # m / deg, fk(ik(q)) vs q (the leg residual seen through J^-1)
kJsonRelTol = 1e-9    # the CLI's JSON prints 10 significant digits


def load_joints(path):
    """base_joints, platform_joints (6x3, m) and neutral_height, read by hand."""
    text = path.read_text()
    out = {}
    for key in ("base_joints", "platform_joints"):
        block = text.split(key + ":", 1)[1]
        rows = re.findall(r"^\s*-\s*\[([^\]]*)\]", block, flags=re.M)[:6]
        out[key] = np.array([[float(v) for v in r.split(",")] for r in rows])
    out["neutral_height"] = float(re.search(r"^neutral_height:\s*([0-9.]+)", text, re.M).group(1))
    return out


def numpy_ik(pose, g):
    """Leg lengths for x,y,z (m), roll,pitch,yaw (deg): z down, the platform
    frame neutral_height above the base, R = Rz(yaw) Ry(pitch) Rx(roll)."""
    x, y, z = pose[:3]
    r, p, w = np.radians(pose[3:])
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(w), -math.sin(w), 0], [math.sin(w), math.cos(w), 0], [0, 0, 1]])
    origin = np.array([x, y, z - g["neutral_height"]])
    tops = origin + g["platform_joints"] @ (rz @ ry @ rx).T
    return np.linalg.norm(tops - g["base_joints"], axis=1)


def random_poses(n, seed=4):
    rng = np.random.default_rng(seed)
    scale = np.array([0.3, 0.3, 0.2, 10.0, 10.0, 10.0])  # m, deg: well inside the workspace
    return rng.uniform(-1, 1, size=(n, 6)) * scale


def test_ik_matches_cli_batch(cybercue, tmp_path):
    poses = random_poses(50)
    src = tmp_path / "poses.csv"
    write_csv(src, dict(zip(["x", "y", "z", "roll", "pitch", "yaw"], poses.T)))
    out = tmp_path / "legs.csv"
    run_cli("ik", "--platform", PLATFORM, "--poses", src, "--out", out)
    cols, header = read_csv(out)
    assert header == ["l1", "l2", "l3", "l4", "l5", "l6"]
    legs = cybercue.ik(poses, platform=PLATFORM)
    assert legs.shape == (50, 6)
    assert_same_bits(legs, np.column_stack([cols[h] for h in header]), "legs")
    assert_same_bits(cybercue.ik(poses), legs, "default platform")


def test_ik_single_pose_matches_cli(cybercue):
    pose = [0.05, -0.1, 0.02, 3.0, -2.0, 1.5]
    text = run_cli("ik", "--pose=" + ",".join(repr(float(v)) for v in pose)).stdout.splitlines()
    cli = np.array([float(v) for v in text[1].split(",")])
    legs = cybercue.ik(pose)
    assert legs.shape == (6,)
    assert_same_bits(legs, cli, "legs")


def test_ik_matches_numpy_leg_vectors(cybercue):
    g = load_joints(PLATFORM)
    poses = random_poses(20, seed=9)
    legs = cybercue.ik(poses)
    for q, l in zip(poses, legs):
        assert np.max(np.abs(l - numpy_ik(q, g))) < kIkTol


def test_fk_inverts_ik_and_matches_cli(cybercue):
    poses = random_poses(10, seed=2)
    legs = cybercue.ik(poses)
    back = cybercue.fk(legs)
    assert back.shape == (10, 6)
    assert np.max(np.abs(cybercue.ik(back) - legs)) < kFkResidualTol
    assert np.max(np.abs(back - poses)) < kFkPoseTol
    for l, q in zip(legs[:3], back[:3]):
        text = run_cli("fk", "--lengths", ",".join(repr(float(v)) for v in l)).stdout.splitlines()
        assert text[0] == "x,y,z,roll,pitch,yaw"
        assert_same_bits(q, np.array([float(v) for v in text[1].split(",")]), "pose")
        assert_same_bits(cybercue.fk(l), q, "single row")


def test_fk_out_of_range_is_value_error_with_cli_message(cybercue):
    lengths = [2.0, 2.8, 2.8, 2.8, 2.8, 2.8]
    msg = cli_error("fk", "--lengths", ",".join(map(str, lengths)))
    with pytest.raises(ValueError) as e:
        cybercue.fk(lengths)
    # The CLI names its option, the module its argument.
    assert str(e.value) == msg.replace("--lengths: ", "lengths: ", 1)
    with pytest.raises(ValueError, match="lengths: row 1: l1 = 2 m is outside leg_length"):
        cybercue.fk([[2.8] * 6, lengths])


@pytest.mark.parametrize(
    "bad,fragment",
    [
        ([0, 0, 0, 0, 0], "shape"),
        (np.zeros((3, 5)), "shape"),
        ([[0, 0, 0, 0, 0, 0], [0, 0, float("nan"), 0, 0, 0]], "row 1, column 2 is not a finite number"),
        ("abc", "array of 6 numbers"),
    ],
)
def test_ik_bad_input_is_value_error(cybercue, bad, fragment):
    with pytest.raises(ValueError, match=fragment):
        cybercue.ik(bad)


def test_ik_warns_outside_leg_range(cybercue):
    with pytest.warns(UserWarning, match="1 of 2 poses need legs outside leg_length"):
        cybercue.ik([[0, 0, 0, 0, 0, 0], [0, 0, -1.0, 0, 0, 0]])


def test_bad_platform_file_is_value_error_with_cli_message(cybercue, tmp_path):
    bad = tmp_path / "p.yaml"
    bad.write_text(PLATFORM.read_text().replace("neutral_height:", "neutral_heigth:"))
    msg = cli_error("ik", "--platform", bad, "--pose=0,0,0,0,0,0")
    with pytest.raises(ValueError) as e:
        cybercue.ik([0, 0, 0, 0, 0, 0], platform=bad)
    assert str(e.value) == msg


def test_criterion_matches_cli_json_and_eq1(cybercue):
    cli = json.loads(run_cli("criterion", "--json").stdout)["conditions"]
    got = cybercue.criterion()["conditions"]
    assert [c["name"] for c in got] == [c["name"] for c in cli]
    for g, c in zip(got, cli):
        assert g["region"] == c["region"]
        for key in ("K", "omega", "gain", "phase_deg"):
            want = float(c[key])  # "inf" -> inf
            if math.isinf(want):
                assert g[key] == want
            else:
                assert g[key] == pytest.approx(want, rel=kJsonRelTol, abs=1e-12), (g["name"], key)
        # Eq. (1) at 1 rad/s: |K j/(j + omega)| = K/sqrt(1 + omega^2),
        # phase = atan(omega) (90 deg without motion: omega = inf).
        k, w = g["K"], g["omega"]
        gain = 0.0 if math.isinf(w) else k / math.sqrt(1 + w * w)
        assert g["gain"] == pytest.approx(gain, abs=1e-12)
        assert g["phase_deg"] == pytest.approx(math.degrees(math.atan(w)), abs=1e-9)


def test_criterion_bad_config_is_value_error_with_cli_message(cybercue, tmp_path):
    msg = cli_error("criterion", "--config", tmp_path / "missing.yaml")
    with pytest.raises(ValueError) as e:
        cybercue.criterion(config=tmp_path / "missing.yaml")
    assert str(e.value) == msg
