"""Runs the worked example of docs/python.md as written there (in a temporary
directory, matplotlib without a display), and checks that it recovers the
pilot that flew, prints what the doc says it prints and writes its Bode plot."""
import contextlib
import io
import re

import pytest

from conftest import SOURCE_DIR

DOC = SOURCE_DIR / "docs" / "python.md"
kStdErrors = 4.0       # identified parameter within 4 standard errors of the flown one
kDocNumberRel = 0.01   # printed numbers within 1 % of the doc's (catches a stale doc)
kDocNumberAbs = 1e-3


def example_code_and_output():
    text = DOC.read_text()
    block = text.split("<!-- example:begin -->", 1)[1].split("<!-- example:end -->", 1)[0]
    code = re.search(r"```python\n(.*?)```", block, re.S).group(1)
    after = text.split("<!-- example:end -->", 1)[1]
    printed = re.search(r"```\n(.*?)```", after, re.S).group(1)
    return code, printed


def numbers(s):
    return [float(x) for x in re.findall(r"-?\d+\.\d+|-?\d+", s)]


kMaxCodeLines = 22  # "about 20 lines": statements, without blank lines and comments


def test_docs_example_runs_and_recovers_the_pilot(tmp_path, monkeypatch):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    code, documented = example_code_and_output()
    lines = [l for l in code.splitlines() if l.strip() and not l.lstrip().startswith("#")]
    assert len(lines) <= kMaxCodeLines
    monkeypatch.chdir(tmp_path)
    ns = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), ns)
    result, truth = ns["result"], ns["truth"]
    assert result["model"] == "multimodal"
    # The pilot file the config flies for k1-w0.5 is the one the doc names.
    assert truth.file.endswith("pilots/motion.yaml")
    for name, se in result["std_errors"].items():
        assert abs(result["parameters"][name] - getattr(truth, name)) <= kStdErrors * se, name
    # The Bode plot: a PNG, with the model curve and the 20 forcing-frequency estimates.
    assert (tmp_path / "hpv-bode.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    mag = ns["mag"]
    assert [len(l.get_xdata()) for l in mag.get_lines()] == [len(ns["w"]), 20]
    # Averaging five runs lowers the error variance (the remnant's part).
    w = ns["window"]
    assert ns["np"].var(ns["mean"]["e"][w]) < ns["np"].var(ns["runs"][0]["e"][w])
    printed = out.getvalue().splitlines()
    doc_lines = documented.strip().splitlines()
    assert len(printed) == len(doc_lines)
    for got, want in zip(printed, doc_lines):
        assert re.sub(r"[-\d.]+", "#", got) == re.sub(r"[-\d.]+", "#", want), (got, want)
        for g, w in zip(numbers(got), numbers(want)):
            assert abs(g - w) <= max(kDocNumberAbs, kDocNumberRel * abs(w)), (got, want)
