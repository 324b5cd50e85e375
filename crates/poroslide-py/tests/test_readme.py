"""The README's Python example runs as written, and prints what its comments say."""

import contextlib
import io
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def test_readme_python_example_runs():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "no python block in the README"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {"__name__": "__main__"})
    lines = out.getvalue().splitlines()
    a0, tau, pe0 = (float(x) for x in lines[0].split())
    assert round(a0 * 1e6, 1) == 138.0 and round(tau, 2) == 19.0 and round(pe0, 3) == 6.196
    kind, ratio = lines[1].split()
    assert kind == "overshoot" and round(float(ratio), 3) == 1.273
