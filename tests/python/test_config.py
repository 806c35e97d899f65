"""The config objects (Config, Platform, Washout, Pilot): their fields against
the YAML files read here with PyYAML (an independent reader) and converted to
SI by hand; the objects in place of files give the CLI's numbers bit for bit;
bad files raise ValueError with the CLI's message; an installed package's
bundled config/ is the default unless $CYBERCUE_CONFIG_DIR says otherwise."""
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import CONFIG_DIR, assert_same_bits, cli_error, read_csv, run_cli

yaml = pytest.importorskip("yaml")

EXPERIMENT = CONFIG_DIR / "roll-tracking.yaml"
PLATFORM = CONFIG_DIR / "platform" / "simona.yaml"
CLASSICAL = CONFIG_DIR / "washout" / "classical.yaml"
PILOTS = ("motion", "no-motion")
kHpTol = 1e-12  # relative: the module's Hpv/Hpm vs the formulas in numpy


def load_yaml(path):
    return yaml.safe_load(Path(path).read_text())


def test_config_fields_are_the_file_in_si(cybercue):
    y = load_yaml(EXPERIMENT)
    c = cybercue.load_config()
    assert c.file == str(EXPERIMENT) and repr(c) == f"cybercue.Config('{EXPERIMENT}')"
    assert c.dt == 1.0 / y["sample_rate_hz"] and c.sample_rate_hz == pytest.approx(y["sample_rate_hz"])
    assert c.duration == y["duration_s"] and c.window == y["measurement_window_s"]
    assert c.ticks == round(y["duration_s"] * y["sample_rate_hz"])
    assert c.stick_gain == y["stick_gain"]
    wm = 2 * math.pi / y["forcing"]["base_period_s"]
    for name in ("target", "disturbance"):
        f, got = y["forcing"][name], getattr(c, name)
        np.testing.assert_allclose(got["omega"], np.array(f["n"]) * wm, rtol=1e-15)
        np.testing.assert_allclose(got["amplitude"], np.radians(f["amplitude_deg"]), rtol=1e-15)
        np.testing.assert_array_equal(got["phase"], f["phase_rad"])
    np.testing.assert_array_equal(c.aircraft["num"], y["aircraft"]["num"])
    np.testing.assert_array_equal(c.aircraft["den"], y["aircraft"]["den"])
    integ = y["aircraft"]["integrator"]
    assert c.aircraft["integrator"] == {"method": integ["method"], "rtol": integ["rtol"],
                                        "atol": integ["atol"], "order": integ["order"]}
    assert c.conditions == [{"name": k["name"], "K": k["K"], "omega": k["omega"]} for k in y["conditions"]]
    assert c.condition("k0.7-w0.3") == {"name": "k0.7-w0.3", "K": 0.7, "omega": 0.3}
    assert c.criterion_file == str(CONFIG_DIR / y["criterion"])
    assert c.platform_file == str(CONFIG_DIR / y["platform"])
    assert c.pilot_files == {k: str(CONFIG_DIR / v) for k, v in y["pilots"].items()}
    assert c.pilot_file("no-motion") == str(CONFIG_DIR / y["pilots"]["no-motion"])
    assert c.pilot_file("k0.7-w0.3") == str(CONFIG_DIR / y["pilots"]["motion"])
    # The same object from an explicit path and from the class.
    assert cybercue.Config(EXPERIMENT).conditions == cybercue.Config().conditions == c.conditions
    with pytest.raises(AttributeError):
        c.dt = 0.02


def test_platform_fields_are_the_file(cybercue):
    y = load_yaml(PLATFORM)
    p = cybercue.load_platform()
    assert p.file == str(PLATFORM)
    np.testing.assert_array_equal(p.base_joints, y["base_joints"])
    np.testing.assert_array_equal(p.platform_joints, y["platform_joints"])
    assert p.base_joints.shape == (6, 3)
    assert p.neutral_height == y["neutral_height"]
    assert (p.leg_min, p.leg_max) == (y["leg_length"]["min"], y["leg_length"]["max"])
    assert p.leg_speed_max == y["leg_speed_max"]
    assert p.limiter["knee"] == y["limiter"]["knee"]
    for key, value in y["engage"].items():
        assert p.engage[key] == value, key
    mm = y["motion_model"]
    for key in p.motion_model:
        if key in mm:
            assert p.motion_model[key] == mm[key], key
    with pytest.raises(AttributeError):
        p.leg_min = 0.0


def test_washout_fields_are_the_file(cybercue):
    y = load_yaml(CLASSICAL)
    w = cybercue.load_washout("classical")  # a shipped chain by name
    assert w.file == str(CLASSICAL)
    assert [c["name"] for c in w.channels] == [c["name"] for c in y["channels"]]
    for got, want in zip(w.channels, y["channels"]):
        assert (got["input"], got["output"]) == (want["input"], want["output"])
        assert [b["type"] for b in got["blocks"]] == [b["type"] for b in want["blocks"]]
        for gb, wb in zip(got["blocks"], want["blocks"]):
            for key, value in wb.items():
                assert gb[key] == value, (got["name"], key)
    assert w.scale == y["scale"]
    assert w.limit == y["limit"]
    np.testing.assert_array_equal(w.aircraft_point, y["pilot_reference_point"]["aircraft"])
    np.testing.assert_array_equal(w.cabin_point, y["pilot_reference_point"]["cabin"])
    # A path gives the same chain; a chain without limits has inf limits.
    assert cybercue.Washout(CLASSICAL).channels == w.channels
    eq1 = cybercue.load_washout(CONFIG_DIR / "washout" / "eq1-k1-w0.5.yaml")
    assert eq1.limit == {k: math.inf for k in ("fx", "fy", "fz", "p", "q", "r")}
    assert eq1.channels[0]["blocks"][0]["omega"] == 0.5


def numpy_pilot(p, w):
    s = 1j * np.asarray(w, dtype=float)
    hnm = p["omega_nm"] ** 2 / (s * s + 2 * p["zeta_nm"] * p["omega_nm"] * s + p["omega_nm"] ** 2)
    hsc = (1 + 0.11 * s) / ((1 + 5.9 * s) * (1 + 0.005 * s))
    hpv = p["K_v"] * (1 + p["T_L"] * s) * np.exp(-p["tau_v"] * s) * hnm
    hpm = p["K_m"] * s * s * hsc * np.exp(-p["tau_m"] * s) * hnm
    return hpv, hpm


@pytest.mark.parametrize("name", PILOTS)
def test_pilot_fields_and_responses(cybercue, name):
    f = CONFIG_DIR / "pilots" / f"{name}.yaml"
    y = load_yaml(f)
    p = cybercue.load_pilot(f)
    assert p.file == str(f)
    for key in ("K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"):
        assert getattr(p, key) == y[key], key
    assert (p.K_n, p.T_n) == (y["remnant"]["K_n"], y["remnant"]["T_n"])
    assert p.to_dict() == {k: y[k] for k in ("K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm", "remnant")}
    w = np.array([[0.1, 1.0], [3.0, 20.0]])
    hpv, hpm = numpy_pilot(y, w)
    assert p.hpv(w).shape == (2, 2) and p.hpv(w).dtype == np.complex128
    np.testing.assert_allclose(p.hpv(w), hpv, rtol=kHpTol, atol=0)
    np.testing.assert_allclose(p.hpm(w), hpm, rtol=kHpTol, atol=1e-300)
    assert cybercue.Pilot(p.to_dict()).file is None


def test_pilot_from_an_identify_result(cybercue, tmp_path):
    run = tmp_path / "run.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--out", run)
    result_file = tmp_path / "result.json"
    run_cli("identify", run, "--out", result_file)
    result = cybercue.identify(run)
    for p in (cybercue.load_pilot(result), cybercue.load_pilot(result_file)):
        for key, value in result["parameters"].items():
            assert getattr(p, key) == value, key
        assert p.K_n == 0.0  # an identify result flies without remnant


def test_objects_fly_as_the_cli_flies_their_files(cybercue, tmp_path):
    pilot = CONFIG_DIR / "pilots" / "no-motion.yaml"
    out = tmp_path / "run.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--config", EXPERIMENT, "--platform", PLATFORM,
            "--washout", CLASSICAL, "--pilot", pilot, "--seed", 5, "--out", out)
    cols, header = read_csv(out)
    run = cybercue.simulate("k1-w0.5", pilot=cybercue.load_pilot(pilot), seed=5,
                            config=cybercue.load_config(EXPERIMENT), platform=cybercue.load_platform(PLATFORM),
                            washout=cybercue.load_washout("classical"))
    for name in header:
        if name != "limited":
            assert_same_bits(run[name], cols[name], name)
    by_name = cybercue.simulate("k1-w0.5", pilot=pilot, seed=5, washout="classical")
    for name in ("u", "x", "roll", "l3"):
        assert_same_bits(by_name[name], cols[name], name)
    # replay with objects, ik / fk with a Platform, criterion with a Config.
    stick = tmp_path / "stick.csv"
    stick.write_text("t,u\n" + "".join(f"{float(t)!r},{float(u)!r}\n" for t, u in zip(run["t"], run["u"])))
    rout = tmp_path / "replay.csv"
    run_cli("replay", "--condition", "k1-w0.5", "--stick", stick, "--washout", CLASSICAL, "--out", rout)
    rcols, _ = read_csv(rout)
    rep = cybercue.replay("k1-w0.5", stick, config=cybercue.load_config(),
                          platform=cybercue.load_platform(), washout=cybercue.load_washout(CLASSICAL))
    for name in ("phi", "u", "y", "pitch", "l1"):
        assert_same_bits(rep[name], rcols[name], name)
    poses = np.array([[0.1, 0.0, -0.05, 2.0, -1.0, 3.0]])
    plat = cybercue.load_platform()
    assert_same_bits(cybercue.ik(poses, platform=plat), cybercue.ik(poses, platform=PLATFORM), "ik")
    legs = cybercue.ik(poses)
    assert_same_bits(cybercue.fk(legs, platform=plat), cybercue.fk(legs), "fk")
    assert cybercue.criterion(cybercue.load_config()) == cybercue.criterion(EXPERIMENT)


def bad_copy(tmp_path, src, old, new, name):
    text = Path(src).read_text()
    assert old in text
    f = tmp_path / name
    f.write_text(text.replace(old, new, 1))
    return f


def test_bad_files_are_value_errors_with_cli_messages(cybercue, tmp_path):
    x = tmp_path / "x.csv"
    cfg = bad_copy(tmp_path, EXPERIMENT, "duration_s:", "duration_z:", "bad-config.yaml")
    with pytest.raises(ValueError) as e:
        cybercue.load_config(cfg)
    assert str(e.value) == cli_error("simulate", "--condition", "k1-w0.5", "--config", cfg, "--out", x)
    plat = bad_copy(tmp_path, PLATFORM, "leg_speed_max: 1.0", "leg_speed_max: -1.0", "bad-platform.yaml")
    with pytest.raises(ValueError) as e:
        cybercue.Platform(plat)
    assert str(e.value) == cli_error("ik", "--platform", plat, "--pose=0,0,0,0,0,0")
    wash = bad_copy(tmp_path, CLASSICAL, "type: integrator", "type: integrater", "bad-washout.yaml")
    with pytest.raises(ValueError) as e:
        cybercue.load_washout(wash)
    assert str(e.value) == cli_error("simulate", "--condition", "k1-w0.5", "--washout", wash, "--out", x)
    with pytest.raises(ValueError) as e:
        cybercue.load_washout("no-such-chain")
    missing = CONFIG_DIR / "washout" / "no-such-chain.yaml"
    assert str(e.value) == cli_error("simulate", "--condition", "k1-w0.5", "--washout", missing, "--out", x)
    pil = bad_copy(tmp_path, CONFIG_DIR / "pilots" / "motion.yaml", "tau_v: 0.28", "tau_v: 2.8", "bad-pilot.yaml")
    with pytest.raises(ValueError) as e:
        cybercue.load_pilot(pil)
    assert str(e.value) == cli_error("simulate", "--condition", "k1-w0.5", "--pilot", pil, "--out", x)
    with pytest.raises(ValueError, match="tau_v"):
        cybercue.Pilot(dict(cybercue.load_pilot(CONFIG_DIR / "pilots" / "motion.yaml").to_dict(), tau_v=2.8))
    with pytest.raises(ValueError, match="expected a pilot YAML"):
        cybercue.load_pilot(42)
    assert not x.exists()


def package_copy(tmp_path, cybercue):
    """The package as a wheel installs it: cybercue/ with config/ inside, here
    ticking at 50 Hz so that its defaults are recognisable."""
    pkg = tmp_path / "site" / "cybercue"
    shutil.copytree(Path(cybercue.__file__).parent, pkg, ignore=shutil.ignore_patterns("config", "__pycache__"))
    shutil.copytree(CONFIG_DIR, pkg / "config")
    cfg = pkg / "config" / "roll-tracking.yaml"
    text = cfg.read_text()
    assert "sample_rate_hz: 100 " in text
    cfg.write_text(text.replace("sample_rate_hz: 100 ", "sample_rate_hz: 50 ", 1))
    return pkg


def test_an_installed_package_defaults_to_its_bundled_config(cybercue, tmp_path):
    pkg = package_copy(tmp_path, cybercue)
    code = ("import cybercue; print(cybercue.__file__); print(cybercue.config_dir()); "
            "print(cybercue.load_config().dt); print(len(cybercue.simulate('k1-w0.5')['t']))")
    env = {k: v for k, v in os.environ.items() if k not in ("CYBERCUE_CONFIG_DIR", "PYTHONPATH")}
    env["PYTHONPATH"] = str(pkg.parent)
    # cwd: python -c puts the working directory first on sys.path (ctest runs in build/python).
    run = dict(env=env, cwd=tmp_path, capture_output=True, text=True, check=True)
    out = subprocess.run([sys.executable, "-c", code], **run)
    assert out.stdout.split() == [str(pkg / "__init__.py"), str(pkg / "config"), "0.02", "4500"]
    env["CYBERCUE_CONFIG_DIR"] = str(CONFIG_DIR)  # the variable wins, as for the CLI
    out = subprocess.run([sys.executable, "-c", code], **run)
    assert out.stdout.split() == [str(pkg / "__init__.py"), str(CONFIG_DIR), "0.01", "9000"]
