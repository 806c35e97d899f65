"""cybercue.frf / cybercue.loop against `cybercue frf` (CSV, 10 significant
digits) and `cybercue loop --json` (6 significant digits, null for NaN and
inf), and against independent numbers: the describing function of a
noise-free visual-only pilot is that pilot's Hpv(j omega), computed here in
numpy from its file; at the loop's crossover |Hc (Hpv + Hpm Hw)| = 1 and the
phase there is the phase margin - 180 deg, with Hc from the config's aircraft
and Hw the seed's Eq. (1), both evaluated here in numpy."""
import json
import math

import numpy as np
import pytest

from conftest import CONFIG_DIR, cli_error, read_csv, run_cli

kCsvRel = 1e-9       # the frf CSV's 10 significant digits (rounding <= 5e-10)
kJsonRel = 1e-5      # loop --json's %.6g (rounding <= 5e-6)
kDfRel = 0.01        # noise-free describing function vs the true Hpv, omega < kDfOmegaMax
kDfOmegaMax = 10.0   # rad/s; above it the task's stick hold (dt/2 delay) shows
kUnitGainTol = 1e-6  # |H_ol,d(j omega_c)| - 1 at the crossover
kPhaseTolDeg = 1e-4  # phase at the crossover vs phase margin - 180 (mod 360)

CONDITIONS = ("no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one")


@pytest.fixture(scope="module")
def motion_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("frf")
    files = []
    for s in (1, 2, 3):
        f = d / f"run{s}.csv"
        run_cli("simulate", "--condition", "k1-w0.5", "--seed", s, "--out", f)
        files.append(f)
    return files


def cli_frf(tmp_path, files, *flags):
    out = tmp_path / "frf.csv"
    run_cli("frf", *files, *flags, "--out", out)
    return read_csv(out)


def assert_frf_equals_csv(got, cols, header, prefixes=("",)):
    np.testing.assert_array_equal(got["omega"], cols["omega"])  # "omega" rounds too: compare below
    for pre in prefixes:
        for h in ("hpv", "hpm"):
            z = got[pre + h]
            assert z.dtype == np.complex128
            parts = {"re": z.real, "im": z.imag, "mag": np.abs(z), "phase_deg": np.degrees(np.angle(z))}
            for part, values in parts.items():
                name = f"{pre}{h}_{part}"
                assert name in header
                np.testing.assert_allclose(values, cols[name], rtol=kCsvRel, atol=0, equal_nan=True,
                                           err_msg=name)


def test_frf_matches_cli(cybercue, tmp_path, motion_files):
    cols, header = cli_frf(tmp_path, motion_files)
    got = cybercue.frf(motion_files)
    assert set(got) == {"omega", "target", "hpv", "hpm"}
    np.testing.assert_allclose(got["omega"], cols["omega"], rtol=kCsvRel, atol=0)
    assert got["target"].dtype == np.bool_
    np.testing.assert_array_equal(got["target"], cols["target"] == 1.0)
    got["omega"] = cols["omega"]
    assert_frf_equals_csv(got, cols, header)
    # The forcing frequencies: 10 target and 10 disturbance ones (Table 1).
    assert got["target"].sum() == 10 and (~got["target"]).sum() == 10
    # Arrays give what files give.
    arrays = [cybercue.read_run(f) for f in motion_files]
    again = cybercue.frf(arrays)
    for k in ("omega", "hpv", "hpm"):
        np.testing.assert_array_equal(again[k], cybercue.frf(motion_files)[k])


def test_frf_options_match_cli(cybercue, tmp_path, motion_files):
    result = tmp_path / "result.json"
    run_cli("identify", *motion_files, "--out", result)
    cfg = CONFIG_DIR / "roll-tracking.yaml"
    cols, header = cli_frf(tmp_path, motion_files, "--pilot", result, "--config", cfg,
                           "--window-start", "8.08")
    for pilot in (result, json.loads(result.read_text()), cybercue.load_pilot(result)):
        for config in (cfg, cybercue.load_config(cfg)):
            got = cybercue.frf(motion_files, pilot=pilot, config=config, window_start=8.08)
            np.testing.assert_allclose(got["omega"], cols["omega"], rtol=kCsvRel, atol=0)
            got["omega"] = cols["omega"]
            assert_frf_equals_csv(got, cols, header, prefixes=("", "model_"))


def numpy_hpv(p, w):
    s = 1j * w
    hnm = p["omega_nm"] ** 2 / (s * s + 2 * p["zeta_nm"] * p["omega_nm"] * s + p["omega_nm"] ** 2)
    return p["K_v"] * (1 + p["T_L"] * s) * np.exp(-p["tau_v"] * s) * hnm


def read_pilot_yaml(path):
    out = {}
    for line in path.read_text().splitlines():
        key, _, rest = line.partition(":")
        if key in ("K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"):
            out[key] = float(rest.split("#")[0])
    return out


def test_frf_of_a_noise_free_visual_pilot_is_its_hpv(cybercue):
    truth = read_pilot_yaml(CONFIG_DIR / "pilots" / "no-motion.yaml")
    run = cybercue.simulate("no-motion", remnant=False)
    got = cybercue.frf(run)
    assert np.all(np.isnan(got["hpm"]))  # no motion: Hpm is not defined
    low = got["omega"] < kDfOmegaMax
    assert low.sum() >= 10
    want = numpy_hpv(truth, got["omega"][low])
    rel = np.abs(got["hpv"][low] / want - 1)
    assert rel.max() < kDfRel, rel


def test_frf_bad_input_is_value_error_with_cli_message(cybercue, tmp_path):
    missing = tmp_path / "missing.csv"
    with pytest.raises(ValueError) as e:
        cybercue.frf([missing])
    assert str(e.value) == cli_error("frf", missing)
    with pytest.raises(ValueError, match="no runs given"):
        cybercue.frf([])
    # A window that does not hold whole periods of the config's forcing
    # frequencies, as the CLI refuses it.
    run = tmp_path / "run.csv"
    run_cli("simulate", "--condition", "k1-w0.5", "--out", run)
    cfg = CONFIG_DIR / "roll-tracking.yaml"
    with pytest.raises(ValueError) as e:
        cybercue.frf(run, window_start=10.0, config=cfg)
    assert str(e.value) == cli_error("frf", run, "--window-start", "10", "--config", cfg)
    assert "whole periods" in str(e.value)


def cli_loop(*flags):
    return json.loads(run_cli("loop", *flags, "--json").stdout)


def assert_loop_equals_json(got, cli):
    assert set(got) == set(cli)
    for key in ("condition", "pilot", "stick_hold", "stable", "rhp_closed_loop_poles", "stability_method"):
        assert got[key] == cli[key], key
    for key in ("K", "omega"):
        want = cli[key]
        assert (not math.isfinite(got[key])) if want is None else got[key] == pytest.approx(want, rel=kJsonRel)
    for loop in ("disturbance", "target"):
        g, c = got[loop], cli[loop]
        assert set(g) == set(c)
        for key, want in c.items():
            if key == "crossings_rad_s":
                assert g[key].dtype == np.float64
                np.testing.assert_allclose(g[key], want, rtol=kJsonRel, atol=0)
            elif want is None:
                assert not math.isfinite(g[key]), (loop, key, g[key])
            else:
                assert g[key] == pytest.approx(want, rel=kJsonRel, abs=1e-12), (loop, key)


@pytest.mark.parametrize("condition", CONDITIONS)
@pytest.mark.parametrize("hold", [False, True])
def test_loop_matches_cli_json(cybercue, condition, hold):
    flags = ["--condition", condition] + (["--hold"] if hold else [])
    assert_loop_equals_json(cybercue.loop(condition, hold=hold), cli_loop(*flags))


def test_loop_with_a_pilot_matches_cli(cybercue):
    f = CONFIG_DIR / "pilots" / "no-motion.yaml"
    cli = cli_loop("--condition", "k1-w0.5", "--pilot", f)
    assert_loop_equals_json(cybercue.loop("k1-w0.5", pilot=f), cli)
    # A Pilot object or a dict of the same pilot: the same numbers, no file.
    p = cybercue.load_pilot(f)
    for pilot in (p, p.to_dict()):
        got = cybercue.loop("k1-w0.5", pilot=pilot)
        assert (got["pilot"] is None) == isinstance(pilot, dict)
        got["pilot"] = cli["pilot"]
        assert_loop_equals_json(got, cli)


def test_loop_text_tells_none_from_inf(cybercue):
    # The text form prints "none" for NaN (no crossover) and "inf" for +inf
    # (no phase crossover), which the JSON's null cannot tell apart.
    for condition in CONDITIONS:
        text = run_cli("loop", "--condition", condition).stdout.splitlines()
        got = cybercue.loop(condition)
        for name in ("disturbance", "target"):
            fields = next(line.split() for line in text if line.startswith(name))[1:]
            keys = ("crossover_rad_s", "phase_margin_deg", "phase_crossover_rad_s", "gain_margin_db")
            for key, field in zip(keys, fields):
                v = got[name][key]
                if field == "none":
                    assert math.isnan(v), (condition, name, key)
                elif field == "inf":
                    assert v == math.inf, (condition, name, key)
                else:
                    assert math.isfinite(v) and abs(v - float(field)) <= 0.051 * max(1.0, abs(v)), (key, v, field)


@pytest.mark.parametrize("condition", ["k0.5-w0.5", "k1-w0.5", "one-to-one", "no-motion"])
def test_loop_crossover_is_unit_gain_of_the_open_loop(cybercue, condition):
    cfg = cybercue.load_config()
    c = cfg.condition(condition)
    p = read_pilot_yaml(__import__("pathlib").Path(cfg.pilot_file(condition)))
    got = cybercue.loop(condition)
    wc, pm = got["disturbance"]["crossover_rad_s"], got["disturbance"]["phase_margin_deg"]
    s = 1j * wc
    num, den = cfg.aircraft["num"], cfg.aircraft["den"]
    hc = cfg.stick_gain * np.polyval(num, s) / np.polyval(den, s)
    # Hpm = K_m s^2 Hsc e^(-tau_m s) Hnm, Hsc = (1 + 0.11 s)/((1 + 5.9 s)(1 + 0.005 s)).
    hnm = p["omega_nm"] ** 2 / (s * s + 2 * p["zeta_nm"] * p["omega_nm"] * s + p["omega_nm"] ** 2)
    hsc = (1 + 0.11 * s) / ((1 + 5.9 * s) * (1 + 0.005 * s))
    hpm = p["K_m"] * s * s * hsc * np.exp(-p["tau_m"] * s) * hnm
    if math.isinf(c["omega"]) or c["K"] == 0:
        hw = 0.0
    else:
        hw = c["K"] * s / (s + c["omega"])
    hol = hc * (numpy_hpv(p, wc) + hpm * hw)
    assert abs(abs(hol) - 1) < kUnitGainTol
    d = (math.degrees(np.angle(hol)) - (pm - 180.0)) % 360.0
    assert min(d, 360.0 - d) < kPhaseTolDeg


def test_loop_bad_input_is_value_error_with_cli_message(cybercue, tmp_path):
    with pytest.raises(ValueError) as e:
        cybercue.loop("nope")
    assert str(e.value) == cli_error("loop", "--condition", "nope")
    bad = tmp_path / "pilot.yaml"
    bad.write_text("K_v: 1.8\n")
    with pytest.raises(ValueError) as e:
        cybercue.loop("k1-w0.5", pilot=bad)
    assert str(e.value) == cli_error("loop", "--condition", "k1-w0.5", "--pilot", bad)
