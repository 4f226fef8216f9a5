"""An earlier revision checked out for a benchmark to compare with: `checked_out(rev, path)`.

    with _baseline.checked_out("16f00a8", Path(tmp) / "base") as root:
        ...  # run the revision's code from root (sys.path, not the editable install)

`git worktree add --detach` into path, then the revision's optional compiled extensions built
in place (`setup.py build_ext --inplace`, when it has a setup.py: the interval kernels since
4e1bfd9), as `pip install -e .` builds them for this tree: without them a baseline would run
its numpy fallbacks and look slower than it is. The worktree is removed on exit.
"""

from __future__ import annotations

import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

ROOT = Path(__file__).resolve().parents[1]


@contextmanager
def checked_out(rev: str, path: Path) -> Iterator[Path]:
    """The revision's tree at path (its extensions built), removed on exit."""
    subprocess.run(["git", "worktree", "add", "--detach", str(path), rev], cwd=ROOT, check=True,
                   capture_output=True)
    try:
        if (path / "setup.py").exists():
            built = subprocess.run([sys.executable, "setup.py", "-q", "build_ext", "--inplace"], cwd=path,
                                   capture_output=True, text=True)
            if built.returncode != 0:  # optional, as for a user without a compiler: say so, go on
                print(f"baseline {rev}: its extensions did not build; its fallbacks run:\n{built.stderr[-800:]}",
                      file=sys.stderr)
        yield path
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", str(path)], cwd=ROOT, capture_output=True)
