"""The command line of the generators of committed C (`python -m kinematics.interval_c`,
`python -m kinematics.point_c`): write the file, or with --check say whether the committed one is
the generator's output (exit 1 when stale)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Callable


def generator_main(path: Path, generate: Callable[[], str], module: str, what: str,
                   argv: list[str] | None = None) -> int:
    """Run the generator `generate` of the file `path` (its `python -m module`; `what` for
    --help): exit status 0, or 1 when --check finds the committed file stale."""
    ap = argparse.ArgumentParser(description=f"Generate {path.parent.name}/{path.name} from {what}.")
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed file differs from the generator's")
    args = ap.parse_args(argv)
    text = generate()
    if args.check:
        same = path.exists() and path.read_text() == text
        print(f"{path.name}: {'up to date' if same else f'STALE: run python -m {module}'}")
        return 0 if same else 1
    path.write_text(text)
    print(f"wrote {path} ({len(text.splitlines())} lines)")
    return 0
