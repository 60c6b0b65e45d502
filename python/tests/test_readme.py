"""The README's Python example prints what the README says it prints."""

import contextlib
import io
import os
import re

from conftest import ROOT


def test_the_readme_example_runs_as_printed():
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Python: `import northfinder`"):]
    code, printed = re.search(r"```python\n(.*?)```\n\n```text\n(.*?)```", section, re.S).groups()
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)  # the example's paths are the repository's
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert out.getvalue() == printed
