"""Runs the worked example of docs/python.md as written there, and checks that
it recovers the pilot that flew and prints what the doc says it prints."""
import contextlib
import io
import re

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


def test_docs_example_runs_and_recovers_the_pilot():
    code, documented = example_code_and_output()
    assert len(code.splitlines()) <= 25
    ns = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), ns)
    result, truth = ns["result"], ns["truth"]
    assert result["model"] == "multimodal"
    for name, value in truth.items():
        assert abs(result["parameters"][name] - value) <= kStdErrors * result["std_errors"][name], name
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
