"""The README's '## Library use' section runs as written.

Every ```python code block under the '## Library use' heading (up to the next '## '
heading) is executed, in order, in one namespace, with the repository root as the working
directory.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
HEADING = "## Library use"


def library_use_blocks(text: str) -> list[str]:
    """The python code blocks of the '## Library use' section (empty if none)."""
    lines = text.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == HEADING)
    except StopIteration:
        return []
    end = next((i for i in range(start + 1, len(lines)) if re.match(r"^##\s", lines[i])), len(lines))
    section = "\n".join(lines[start + 1:end])
    return [m.group(1) for m in re.finditer(r"^```(?:python|py)[ \t]*\n(.*?)^```", section, re.S | re.M)]


def test_library_use_section_extraction_finds_only_python_blocks_of_that_section():
    text = ("# t\n## Other\n```python\nraise SystemExit\n```\n## Library use\ntext\n"
            "```python\na = 1\n```\n```bash\nexit 1\n```\n```python\nb = a + 1\n```\n## Next\n"
            "```python\nraise SystemExit\n```\n")
    assert library_use_blocks(text) == ["a = 1\n", "b = a + 1\n"]
    assert library_use_blocks("# t\n## Install\n") == []


def test_readme_library_use_code_runs(monkeypatch):
    assert README.exists(), f"{README} is missing"
    blocks = library_use_blocks(README.read_text(encoding="utf-8"))
    if not blocks:
        pytest.fail(f"README.md has no ```python code block under a '{HEADING}' heading: "
                    "the library's documented use is untested")
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace: dict = {"__name__": "__readme__"}
    for k, code in enumerate(blocks):
        try:
            exec(compile(code, f"README.md:{HEADING}:block{k + 1}", "exec"), namespace)  # noqa: S102
        except Exception as exc:  # report which block failed
            raise AssertionError(f"README '{HEADING}' block {k + 1} failed: {exc!r}\n{code}") from exc
