"""The console scripts' entry points (pyproject.toml [project.scripts]): ^C and SIGTERM are
handled from the first instant, before a command's module and what it imports (numpy,
CasADi, pydantic, matplotlib: a few tenths of a second to seconds) are loaded.

While the module loads, nothing has been read or written yet, so ^C ends the command at once
with exit status 130 and SIGTERM with 143 (128 + the signal, as a shell reports them), with
the line "<prog>: interrupted" on stderr and no KeyboardInterrupt traceback. Then the command
runs its `main` and handles them itself: mmpr-plan replaces these handlers with its own
(`mmpr.plan._terminate_as_interrupt`: SIGTERM then unwinds like ^C, so that no partial file
is left, and ends with 143); the other commands (mmpr-verify, mmpr-view, mmpr-analyze, mmpr-sim) get Python's defaults back (^C is a KeyboardInterrupt,
reported here as 130 without a traceback; SIGTERM ends the process). A signal the caller
ignores (SIG_IGN: nohup, a background job of a non-interactive shell) stays ignored.

The cyclic garbage collector is off while a command starts (`_run`: its modules load,
mmpr-plan also reads its scenarios), then on again, with what was loaded frozen
(`end_start_up`): the start-up allocates some 10^5 objects that live to the end, which the
collector would otherwise scan again and again (about 2 % of a cold `mmpr-plan`'s
instructions); the work after it is collected as usual.

This module imports only the standard library's gc, signal, os and sys (and, where
MMPR_KERNELS is set, kinematics.kernels, to check its value before any work).
"""

from __future__ import annotations

import gc
import os
import signal
import sys

__all__ = ["EXIT_SIGINT", "EXIT_SIGTERM", "analyze", "end_start_up", "is_early", "plan", "sim", "verify", "view"]

EXIT_SIGINT = 130  # 128 + SIGINT
EXIT_SIGTERM = 143  # 128 + SIGTERM

_prog = "mmpr"


def _early(signum, frame) -> None:  # pragma: no cover - runs on a signal while importing
    """End now: nothing is open or written while the command's modules load."""
    try:
        os.write(2, f"{_prog}: interrupted\n".encode())
    except OSError:
        pass
    os._exit(EXIT_SIGINT if signum == signal.SIGINT else EXIT_SIGTERM)


def is_early(handler) -> bool:
    """Whether `handler` is this module's (a command may replace it as it would a default)."""
    return handler is _early


def _install() -> None:
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) in (signal.default_int_handler, signal.SIG_DFL):
            signal.signal(sig, _early)


def _restore() -> None:
    """Python's defaults back where ours are: ^C a KeyboardInterrupt, SIGTERM the end."""
    for sig, default in ((signal.SIGINT, signal.default_int_handler), (signal.SIGTERM, signal.SIG_DFL)):
        if signal.getsignal(sig) is _early:
            signal.signal(sig, default)


_GC_DEFERRED = False
"""Whether `_run` turned the garbage collector off for the start-up (`end_start_up` turns it on)."""


def end_start_up() -> None:
    """The start-up is over: freeze the objects that exist now (`gc.freeze`: the loaded
    modules, classes and functions, which live to the end anyway, are not scanned again) and
    turn the garbage collector back on, if `_run` had turned it off; else nothing. mmpr-plan
    calls it before its first plan (`mmpr.plan`), the other commands when their module is
    loaded."""
    global _GC_DEFERRED
    if _GC_DEFERRED:
        _GC_DEFERRED = False
        gc.freeze()
        gc.enable()


def _run(prog: str, module: str, keep: bool = False) -> None:
    """Import `module` with the early handlers and the garbage collector off (`end_start_up`),
    then exit with its `main()`'s status; `keep`: leave the handlers and the end of the start-up
    to the command's main (mmpr-plan)."""
    global _prog, _GC_DEFERRED
    _prog = prog
    _install()
    if gc.isenabled():  # not if the caller turned it off
        gc.disable()
        _GC_DEFERRED = True
    try:
        if os.environ.get("MMPR_KERNELS") is not None:
            _check_kernels_choice(prog)  # a typo is a usage error before any work, not an internal one
        import importlib
        main = importlib.import_module(module).main
        if not keep:
            _restore()
            end_start_up()
        status = main()
    except KeyboardInterrupt:
        _restore()
        sys.stderr.write(f"{prog}: interrupted\n")
        status = EXIT_SIGINT
    sys.exit(status)


def _check_kernels_choice(prog: str) -> None:
    """Exit 2 naming MMPR_KERNELS when it is set to no evaluator (kinematics.kernels.requested)."""
    from kinematics.kernels import requested

    try:
        requested()
    except ValueError as exc:
        sys.stderr.write(f"{prog}: error: {exc}\n")
        sys.exit(2)


def plan() -> None:
    """`mmpr-plan` (mmpr.plan.main)."""
    _run("mmpr-plan", "mmpr.plan", keep=True)


def verify() -> None:
    """`mmpr-verify` (mmpr.verify.main)."""
    _run("mmpr-verify", "mmpr.verify")


def analyze() -> None:
    """`mmpr-analyze` (mmpr.analyze.main)."""
    _run("mmpr-analyze", "mmpr.analyze")


def view() -> None:
    """`mmpr-view` (mmpr.view.main)."""
    _run("mmpr-view", "mmpr.view")


def sim() -> None:
    """`mmpr-sim` (mmpr.sim.main)."""
    _run("mmpr-sim", "mmpr.sim")
