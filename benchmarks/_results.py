"""The `--results` flag of every benchmark: rewrite its own section of benchmarks/RESULTS.md.

    ap = argparse.ArgumentParser(...)
    _results.add_argument(ap)
    args = ap.parse_args(argv)
    with _results.recorded(args.results, "pipeline_bench", "Request to verified actuator profile"):
        ...  # everything the benchmark prints to stdout is its report

What the benchmark prints to stdout inside the block is shown as usual and, when `--results`
is given and the block ends without an exception, becomes the body of the section between
`<!-- begin: NAME -->` and `<!-- end: NAME -->` (appended at the end of the file if the markers
are missing; the rest of the file is kept). The section states the command line, the commit
(`git rev-parse --short HEAD`, "+ uncommitted changes" when tracked .py files differ from
it), the date, the run's wall time and the machine. Progress and diagnostics belong on
stderr, which is not recorded.
"""

from __future__ import annotations

import io
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path


def median_seconds(fn, repeats: int, clock=time.perf_counter) -> float:
    """Median time of `repeats` calls of fn() (s), on `clock` (wall by default; pass
    time.process_time for CPU time where other work shares the cores)."""
    times = []
    for _ in range(repeats):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return float(statistics.median(times))

BENCH_DIR = Path(__file__).resolve().parent
ROOT = BENCH_DIR.parent
RESULTS = BENCH_DIR / "RESULTS.md"


def add_argument(parser) -> None:
    parser.add_argument("--results", action="store_true",
                        help="rewrite this benchmark's section of benchmarks/RESULTS.md with what it prints")


def markers(name: str) -> tuple[str, str]:
    return f"<!-- begin: {name} -->", f"<!-- end: {name} -->"


def _git(*args: str) -> str | None:
    try:
        res = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return res.stdout if res.returncode == 0 else None


def commit() -> str:
    """`git rev-parse --short HEAD`, and '+ uncommitted changes (files)' when tracked .py files differ."""
    head = (_git("rev-parse", "--short", "HEAD") or "").strip() or "unknown commit"
    status = _git("status", "--porcelain", "--untracked-files=no") or ""
    changed = [ln[3:].split(" -> ")[-1] for ln in status.splitlines() if ln[3:].strip().endswith(".py")]
    if changed:
        shown = ", ".join(changed[:3]) + (f" and {len(changed) - 3} more" if len(changed) > 3 else "")
        return f"{head} + uncommitted changes ({shown})"
    return head


def command(argv: list[str] | None = None) -> str:
    """The command line, with the interpreter and the script relative to the repository root."""
    argv = list(sys.argv if argv is None else argv)

    def rel(p: str) -> str:
        try:
            return str(Path(p).absolute().relative_to(ROOT))
        except ValueError:
            return p
    return shlex.join([rel(sys.executable), rel(argv[0]), *argv[1:]])


def cpu_name() -> str:
    """The CPU's model name (from /proc/cpuinfo where there is one)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> str:
    nproc = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    nice = os.nice(0) if hasattr(os, "nice") else 0
    return (f"nproc {nproc} ({platform.machine()}, {cpu_name()}), {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}" + (f", niceness {nice}" if nice else ""))


def _load() -> str:
    try:
        return f"{os.getloadavg()[0]:.1f}"
    except OSError:
        return "?"


def _markdown(text: str) -> str:
    """Blank lines around tables and between plain lines, so that each renders on its own."""
    out: list[str] = []
    for line in text.strip("\n").splitlines():
        prev = out[-1] if out else ""
        table, prev_table = line.startswith("|"), prev.startswith("|")
        listed = line.lstrip().startswith(("- ", "* ")) or line.startswith("  ")
        if prev.strip() and line.strip() and (table != prev_table or (not table and not listed)):
            out.append("")
        out.append(line)
    return "\n".join(out)


def about(doc: str | None) -> str:
    """A benchmark's docstring without its first line and its usage lines: what it measures."""
    lines = (doc or "").strip("\n").splitlines()[1:]
    kept = [ln for ln in lines if not ln.startswith("    ") or ln.strip().startswith("-")]
    return "\n".join(kept).strip("\n")


def section(name: str, title: str, body: str, *, cmd: str, when: str, code: str, wall: float,
            mach: str, load: tuple[str, str], note: str = "", fenced: bool = False) -> str:
    begin, end = markers(name)
    body = f"```text\n{body.strip(chr(10))}\n```" if fenced else _markdown(body)
    head = (f"Commit {code}, {when}, {wall:.0f} s; {mach}; load average {load[0]} at the start, "
            f"{load[1]} at the end.")
    parts = [begin, f"## {title}", "", f"    {cmd}", "", head, ""]
    if note:
        parts += [note.strip(), ""]
    parts += [body, end]
    return "\n".join(parts)


def replace_section(doc: str, name: str, text: str) -> str:
    begin, end = markers(name)
    if begin in doc and end in doc and doc.index(begin) < doc.index(end):
        a, b = doc.index(begin), doc.index(end) + len(end)
        return doc[:a] + text + doc[b:]
    return doc.rstrip("\n") + "\n\n" + text + "\n"


def write(name: str, text: str, path: Path = RESULTS) -> None:
    doc = path.read_text() if path.exists() else "# Benchmark results\n"
    new = replace_section(doc, name, text)
    tmp = path.with_suffix(".md.tmp")
    tmp.write_text(new)
    os.replace(tmp, path)


class _Tee(io.TextIOBase):
    def __init__(self, out):
        self.out, self.buf = out, io.StringIO()

    def write(self, s: str) -> int:
        self.out.write(s)
        self.buf.write(s)
        return len(s)

    def flush(self) -> None:
        self.out.flush()


@contextmanager
def recorded(enabled: bool, name: str, title: str, *, doc: str | None = None, note: str = "",
             fenced: bool = False, path: Path = RESULTS, argv: list[str] | None = None):
    """Tee stdout; at a normal exit with `enabled`, write it as the section `name` of RESULTS.md,
    after `note` or, by default, what the benchmark's docstring `doc` says it measures."""
    if not re.fullmatch(r"[a-z0-9_]+", name):
        raise ValueError(name)
    code, cmd, when, load0 = commit(), command(argv), time.strftime("%Y-%m-%d"), _load()
    t0 = time.perf_counter()
    tee, saved = _Tee(sys.stdout), sys.stdout
    sys.stdout = tee
    try:
        yield tee
    finally:
        sys.stdout = saved
    if enabled:
        text = section(name, title, tee.buf.getvalue(), cmd=cmd, when=when, code=code,
                       wall=time.perf_counter() - t0, mach=machine(), load=(load0, _load()), note=note or about(doc),
                       fenced=fenced)
        write(name, text, path)
        print(f"wrote the section '{name}' of {path}", file=sys.stderr)
