"""`mmpr-plan`: YAML scenarios in, verified CSV trajectories out.

    mmpr-plan SCENARIO.yaml [more.yaml ...] [-o OUT|-] [--plot PNG] [--trajectory-yaml FILE]
              [--ros DIR] [--report JSON [--no-timings]] [--certificate JSON] [--allow-uncertified]
              [--jobs N] [-q | -v]

Exit status: 0 every scenario planned and verified; 2 invalid input (usage, unreadable file,
YAML syntax, schema, value out of its domain), reported before any planning; 3 a valid
scenario with no motion (a `PlanningError`, or a plan whose certificate could not be proved,
unless --allow-uncertified; also a solve that used up its time budget, the message naming it);
1 an internal error; 130 interrupted by ^C, 143 by SIGTERM (within a second even during a
solve, which runs in a thread for that; with --jobs the workers are stopped too, and no
partial or temporary file is left; --jobs workers also die with mmpr-plan if it is killed);
while the console script still loads its modules, before anything is read, the same
(`mmpr._entry`: 130 / 143 without a traceback).
With several scenarios the worst status wins (1 > 2 > 3 > 0: a crash is worse than bad input,
which is worse than a scenario without a motion). Status lines and errors go to stderr, never data
(`-o -` puts the one scenario's CSV, and only it, on stdout); nothing partial is ever written
(see `planner.edge.writers`).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from contextlib import contextmanager, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Iterator, Sequence, TextIO

from planner.errors import PlanningError
from planner.edge.addresses import scheduler_argument

# Loaded when first needed (a fast start: `mmpr-plan --help` or a usage error loads neither
# numpy nor CasADi nor pydantic): the scenario schema (pydantic) when the first scenario is
# read, the planner when the first one is planned, the process pool with --jobs.
if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

    from planner.edge.scenario import Scenario

__all__ = ["EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_INVALID", "EXIT_NO_MOTION", "EXIT_OK", "EXIT_TERMINATED",
           "Job", "Outcome",
           "main", "run_job"]

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_INVALID = 2
EXIT_NO_MOTION = 3
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report ^C
EXIT_TERMINATED = 143  # 128 + SIGTERM
_SEVERITY = {EXIT_OK: 0, EXIT_NO_MOTION: 1, EXIT_INVALID: 2, EXIT_INTERNAL: 3, EXIT_INTERRUPTED: 4,
             EXIT_TERMINATED: 4}

PROG = "mmpr-plan"


def worst(statuses: Sequence[int]) -> int:
    """The most severe exit status (0 for none)."""
    return max(statuses, key=lambda s: _SEVERITY.get(s, 4), default=EXIT_OK)


# -- jobs -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Job:
    """One scenario to plan and where its outputs go (None: not wanted; for `csv`: stdout).
    `allow_uncertified`: write a plan whose certificate could not be proved (with a warning)."""

    scenario: Scenario
    label: str
    csv: Path | None
    plot: Path | None = None
    trajectory_yaml: Path | None = None
    verbose: bool = False
    report: Path | None = None
    view: Path | None = None
    stop_at: float | None = None
    allow_uncertified: bool = False
    timings: bool = True  # False (--no-timings): the report without its wall and CPU times
    ros: Path | None = None  # --ros DIR: the ROS 2 files (planner.edge.ros) in this directory
    certificate: Path | None = None  # --certificate: the certificate file of the CSV (docs/certificate.md)


@dataclass
class Outcome:
    """What happened to one job: exit status, a one-line summary, extra detail lines, and
    warnings (printed even with -q)."""

    label: str
    status: int
    summary: str
    details: list[str] = field(default_factory=list)
    files: list = field(default_factory=list)  # (path or None for stdout, bytes) still to write (remote jobs)
    warnings: list[str] = field(default_factory=list)


def _planning_message(exc: PlanningError) -> str:
    text = str(exc) or "(no message)"
    segment = getattr(exc, "segment", None)
    if segment is not None and "segment" not in text:
        text = f"segment {segment}: {text}"
    return f"{type(exc).__name__}: {text}"


def _uncertified(ver) -> str | None:
    """What could not be proved of a plan that asked for a certificate, as "segment S at
    t = T s: certificate: <property>" (None: certified, or no certificate asked for)."""
    if not ver.certify or ver.certified:
        return None
    from planner.model.properties import Check
    v = next((v for v in ver.violations if v.check is Check.CERTIFICATE), None)
    if v is not None:
        at = "" if v.t is None else f" at t = {v.t:.6f} s"
        cert = ver.segments[v.segment].certificate if v.segment is not None and v.segment < len(ver.segments) else None
        return f"segment {v.segment}{at}: {_certificate_name(cert)}: {v.detail or 'not certified'}"
    for s, verdict in enumerate(ver.segments):
        cert = verdict.certificate
        if cert is None:
            return f"segment {s}: certificate: none was computed"
        if not cert.certified:
            at = ("" if cert.failed_time is None else
                  f" between {cert.failed_time[0]:.6f} and {cert.failed_time[1]:.6f} s into the segment")
            return f"segment {s}{at}: {_certificate_name(cert)}: not certified: {cert.reason}"
    return "certificate: " + "; ".join(ver.lines()[:1])  # certified segments, other violations


def _certificate_name(cert) -> str:
    """'certificate', or 'certificate under uncertainty (geometry +-d, tracking +-e)'."""
    u = getattr(cert, "uncertainty", None)
    if u is None:
        return "certificate"
    widths = (f"{u.geometry[0]:g}" if len(set(u.geometry)) == 1
              else ", ".join(f"{n} {d:g}" for n, d in zip(("d1", "d2", "d3", "d4", "l"), u.geometry)))
    return f"certificate under uncertainty (geometry +-{widths}, tracking +-{u.tracking:g})"


def _verify_written(robot, request, traj, certify: bool, dt: float, tiles: bool = False):
    """The one check of the trajectory as written (rows and between them): the verifier of
    mmpr-verify, `planner.checks.verification.verify_trajectory`, certifying the rows' own cubics
    when the plan was certified; an unproved certificate here is refused like the plan's
    (`run_job`). `tiles`: the certificates keep their boxes (for --certificate)."""
    from planner.checks.verification import verify_trajectory
    return verify_trajectory(robot, request, traj, certify=certify, dt=dt, tiles=tiles)


def _certificate_file(robot, request, traj, csv_check, csv: bytes) -> bytes:
    """The certificate file of the CSV bytes `csv` (the rows `traj`, certified with their boxes
    by `csv_check`): `planner.checks.certificate_file`, rendered by `planner.edge.certificate_json`."""
    import hashlib

    from planner.checks.certificate_file import certificate_of
    from planner.edge.certificate_json import certificate_json_bytes
    cert = certificate_of(robot, request, traj, csv_check, csv_sha256=hashlib.sha256(csv).hexdigest())
    return certificate_json_bytes(cert)


def _pass_times(result, dt: float) -> list[float]:
    """Times (s) at which the plan passes its pass-through waypoints moving (for the plot and
    the page; one passed at rest is a stop, marked as such)."""
    if not result.request.passes_through:
        return []
    from planner.report import waypoint_passes
    return [w["t"] for w in waypoint_passes(result, dt) if not w["stop"] and (w["speed"] > 0 or w["acceleration"] > 0)]


def _write_outputs(files: list) -> None:
    """Write a job's outputs: the files all-or-nothing (`planner.edge.writers.atomic_write_many`),
    then the CSV whose target is None (`-o -`) to stdout, in one write."""
    from planner.edge.writers import atomic_write_many
    atomic_write_many([(p, data) for p, data in files if p is not None])
    for p, data in files:
        if p is None:
            sys.stdout.flush()
            buffer = getattr(sys.stdout, "buffer", None)
            if buffer is None:
                sys.stdout.write(data.decode())
            else:
                buffer.write(data)
                buffer.flush()
            sys.stdout.flush()


def _not_certified(job: Job, unproved: str) -> Outcome:
    """The outcome of a plan whose certificate could not be proved (`_uncertified`)."""
    return Outcome(job.label, EXIT_NO_MOTION, f"no motion: the plan is not certified: {unproved}; "
                   "nothing written (--allow-uncertified writes it anyway)")


def run_job(job: Job, write: bool = True) -> Outcome:
    """Plan one scenario and write its outputs atomically (`write=False`: return them in
    `Outcome.files` instead, for a remote worker whose disk is not ours). A plan whose
    certificate could not be proved is no motion (exit 3, nothing written) unless
    `job.allow_uncertified`. Never raises (except on ^C)."""
    from planner.edge.scenario import ScenarioError
    from planner.edge.writers import OutputTargetError, csv_bytes, plot_png_bytes, trajectory_yaml_bytes

    scenario = job.scenario
    t0 = time.perf_counter()
    try:
        try:
            from planner import plan
        except ImportError as exc:
            return Outcome(job.label, EXIT_INTERNAL, f"internal error: the planner is not "
                                                     f"available ({exc})")
        robot, request = scenario.to_request()
        if job.stop_at is None:  # too many rows even for the fastest motion: exit 2 before planning
            from planner.pipeline import least_duration
            scenario.check_rows(least_duration(robot, request))
        args: tuple = (robot, request)
        if request.passes_through or request.has_paths:  # each pass (a path's leg) on the written grid: plan on it
            from planner.pipeline import PlannerOptions
            args += (PlannerOptions(output_dt=scenario.output.dt),)
        _end_start_up()
        result = _interruptible(plan, *args)
        if job.stop_at is not None:  # the motion up to T, then the fastest verified stop
            from planner.online import stopped
            result = _interruptible(stopped, result, job.stop_at)
        scenario.check_rows(result.duration)  # too many rows at output.dt: exit 2, before sampling
        unproved = _uncertified(result.verification)
        if unproved is not None and not job.allow_uncertified:
            return _not_certified(job, unproved)
        traj = result.trajectory(scenario.output.dt)
        keep = {"tiles": True} if job.certificate is not None else {}  # the boxes, for --certificate
        csv_check = _verify_written(robot, result.request, traj, result.verification.certify or bool(keep),
                                    scenario.output.dt, **keep)
        if not csv_check.ok:
            return Outcome(job.label, EXIT_NO_MOTION, "no motion: the sampled trajectory fails "
                           "verification: " + "; ".join(csv_check.lines()[:3]))
        unproved = unproved or _uncertified(csv_check)
        if unproved is not None and not job.allow_uncertified:
            return _not_certified(job, unproved)
        if job.certificate is not None and not csv_check.certified:
            return Outcome(job.label, EXIT_NO_MOTION, f"no motion: --certificate: the rows are not certified "
                           f"({_uncertified(csv_check) or 'no certificate'}), so there is no certificate to "
                           "write; nothing written")
        t_plan = time.perf_counter() - t0
        files = [(job.csv, csv_bytes(traj))]
        if job.certificate is not None:
            try:
                files.append((job.certificate, _certificate_file(robot, result.request, traj, csv_check,
                                                                 files[0][1])))
            except ValueError as exc:  # e.g. a segment of one row: no boxes to write
                return Outcome(job.label, EXIT_NO_MOTION, f"no motion: --certificate: {exc}; nothing written")
        if job.report is not None:
            import json
            report = result.report(scenario.output.dt)
            if not job.timings:
                report = _without_timings(report, result.stats)
            files.append((job.report, (json.dumps(report, indent=2) + "\n").encode()))
        if job.trajectory_yaml is not None:
            files.append((job.trajectory_yaml, trajectory_yaml_bytes(traj)))
        if job.ros is not None:
            from planner.edge.ros import ros_files
            lim = scenario.limits
            files += ros_files(job.ros, scenario.stem, traj, lim, result.report(scenario.output.dt)["switches"],
                               l=robot.geometry.l, dwell=scenario.transitions.dwell, dt=scenario.output.dt,
                               velocity_scaling=scenario.velocity_scaling,
                               acceleration_scaling=scenario.acceleration_scaling, max_force=lim.max_force)
        if job.plot is not None:
            files.append((job.plot, plot_png_bytes(traj, request.limits, result.request.margins,
                                                   title=scenario.display_name, unit=scenario.robot.unit,
                                                   passes=_pass_times(result, scenario.output.dt),
                                                   paths=[p for _, p in result.request.paths()])))
        if job.view is not None:
            from viewer.html import playback_html_bytes
            from viewer.scene import Scene
            scene = Scene.from_trajectory(traj, robot, _pass_times(result, scenario.output.dt),
                                          [p for _, p in result.request.paths()])
            files.append((job.view, playback_html_bytes(scene, result.request.margins, scenario.display_name)))
        _check_interrupted()
        if write:
            _write_outputs(files)
    except PlanningError as exc:
        return Outcome(job.label, EXIT_NO_MOTION, f"no motion: {_planning_message(exc)}")
    except ScenarioError as exc:  # to_request re-validates; the row limit of output.dt
        return Outcome(job.label, EXIT_INVALID, "invalid: " + "; ".join(exc.lines()))
    except OutputTargetError as exc:  # became a FIFO or a device since the check before planning
        return Outcome(job.label, EXIT_INVALID, f"invalid output: {exc}; nothing written")
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # the CLI edge: report, do not crash the other scenarios
        import traceback  # only here: nothing else on a plan's path imports it
        details = traceback.format_exc().rstrip().splitlines() if job.verbose else []
        return Outcome(job.label, EXIT_INTERNAL,
                       f"internal error: {type(exc).__name__}: {exc}"
                       + ("" if job.verbose else " (run with -v for the traceback)"), details)
    modes = _mode_sequence(traj.mode)
    n_seg = int(traj.segment.max()) + 1 if len(traj) else 0
    summary = (f"ok: {n_seg} segment{'' if n_seg == 1 else 's'}, mode{'' if len(modes) == 1 else 's'} "
               f"{'-'.join(str(m) for m in modes)}, {traj.duration:.3f} s, {len(traj)} samples "
               f"-> {'stdout' if job.csv is None else job.csv}")
    warnings = [] if unproved is None else [
        f"not certified: {unproved}; written anyway (--allow-uncertified)"]
    details = []
    if job.verbose:
        details.append(f"planned and sampled in {t_plan:.2f} s, written in "
                       f"{time.perf_counter() - t0 - t_plan:.2f} s")
        ver = result.verification
        details.append(f"verified{' and certified' if ver.certified else ''}: route "
                       f"{'-'.join(str(m) for m in result.stats.route)}, status {result.status.value}")
        for s, v in enumerate(ver.segments):
            cert = v.certificate
            details.append(
                f"segment {s} (mode {v.mode}): min s_A det A {v.min_det_a:.6g} "
                f"(margin {result.request.margins.det_a[v.mode]:.4g}), min |det B| {v.min_det_b:.6g} "
                f"(margin {result.request.margins.det_b[v.mode]:.4g})"
                + (f"; certified >= {cert.min_det_a:.6g} and >= {cert.min_det_b:.6g}"
                   if cert is not None and cert.certified else ""))
        if result.request.uncertainty is not None:
            u = result.request.uncertainty
            tol = result.tracking_tolerance(scenario.output.dt) if ver.certified else None
            unit = scenario.robot.unit
            details.append(
                f"{_certificate_name(ver.segments[0].certificate) if ver.segments else 'uncertainty'}: "
                + ("no wider margins needed" if result.stats.uncertainty_inflation == 1.0 else
                   f"planned with margins x{result.stats.uncertainty_inflation:g} wider for it")
                + (f"; certified for tracking errors up to {tol.tracking:.4g} {unit} (within "
                   f"{tol.precision:.3g} relative; {u.tracking:g} {unit} asked)" if tol is not None else ""))
        if request.waypoints:
            from planner.report import waypoint_passes
            for w in waypoint_passes(result, scenario.output.dt):
                at = "not reached" if w["t"] is None else f"t = {w['t']:.6f} s"
                details.append(f"waypoints[{w['index']}] ({'stop' if w['stop'] else 'pass-through'}): {at}, "
                               f"speed |rho'| {w['speed']:.6g} {scenario.robot.unit}/s, "
                               f"|rho''| {w['acceleration']:.6g} {scenario.robot.unit}/s^2")
        if request.has_paths:
            from planner.report import path_findings
            for f in path_findings(result):
                details.append(f"{f['stop']}.path ({f['kind']}): segment {f['segment']}, {f['duration']:.6g} s, "
                               f"within {f['max_distance']:.3g} of path_tolerance")
        details.extend(f"wrote {p}" for p in (job.csv, job.trajectory_yaml, job.plot, job.report,
                                              job.view, job.certificate) if p)
        if job.ros is not None:
            details.append(f"wrote the ROS 2 files of {scenario.stem} in {job.ros}")
    return Outcome(job.label, EXIT_OK, summary, details, [] if write else files, warnings)


_SOLVERS: list = []
"""Threads of `_interruptible` calls that an interrupt left running (see `main`)."""


def _interruptible(fn, *args):
    """fn(*args) in a worker thread while this (the main) thread waits for it in short slices.

    CasADi's solvers run in C for seconds, and Python runs a signal handler only in the main
    thread between bytecodes: a plan in the main thread would take ^C or SIGTERM only when its
    solve returned. Here the handler runs within a slice (0.05 s); the KeyboardInterrupt it
    raises leaves the thread running (daemonic, kept in _SOLVERS), and the CLI then ends the
    process without waiting for it (`main`). Outside the main thread fn runs directly."""
    import threading
    if threading.current_thread() is not threading.main_thread():
        return fn(*args)
    box: dict = {}

    def target():
        try:
            box["value"] = fn(*args)
        except BaseException as exc:  # handed to the caller
            box["error"] = exc

    thread = threading.Thread(target=target, name=f"{PROG}-solve", daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(0.05)
    except BaseException:
        _SOLVERS.append(thread)
        raise
    if "error" in box:
        error = box.pop("error")
        try:
            raise error
        finally:
            del error
    return box["value"]


def _drop_times(value):
    """A mapping (nested) without its keys named t_*: times in s (wall clock or CPU)."""
    if isinstance(value, dict):
        return {k: _drop_times(v) for k, v in value.items() if not (isinstance(k, str) and k.startswith("t_"))}
    return value


def _without_timings(report: dict, stats) -> dict:
    """The plan report without the fields that differ between identical runs (--no-timings):
    every `t_*` of `stats` (t_plan, t_nlp, t_verify) and of `stats.solver` (t_wall_total,
    t_proc_total, also inside a fallback solver's statistics, `stats.solver.fallback`); the
    solver's values are written as `planner.report.plan_report` writes them."""
    out = dict(report)
    out["stats"] = {k: v for k, v in report["stats"].items() if not k.startswith("t_")}
    out["stats"]["solver"] = {k: (v if isinstance(v, (bool, int, float, str)) else str(v))
                              for k, v in _drop_times(dict(stats.solver)).items()}
    return out


def _remote_job(job: Job) -> Outcome:
    """`run_job` on a Dask worker: the outputs come back as bytes (planner.edge.executor)."""
    return run_job(job, write=False)


def _run_on_cluster(address: str, jobs: list[Job], reporter) -> list[int]:
    """Every job on the Dask cluster at `address` (planner.edge.executor: a killed worker's job is
    rescheduled); each job's files are written here as it finishes. ^C cancels the jobs."""
    from planner.edge.executor import Executor

    statuses = []
    try:
        with Executor(scheduler=address) as ex:
            for done in ex.imap_unordered(_remote_job, jobs, key_prefix="mmpr-plan"):
                outcome = done.value if done.error is None else Outcome(
                    jobs[done.index].label, EXIT_INTERNAL,
                    f"internal error: worker failed: {type(done.error).__name__}: {done.error}")
                if outcome.files:
                    from planner.edge.writers import OutputTargetError
                    try:
                        _write_outputs(outcome.files)
                    except OutputTargetError as exc:
                        outcome = Outcome(outcome.label, EXIT_INVALID, f"invalid output: {exc}; nothing written")
                statuses.append(outcome.status)
                reporter.report(outcome)
    except (OSError, ValueError) as exc:  # the scheduler cannot be reached, or a bad address
        reporter.error(str(exc))
        statuses.append(EXIT_INVALID)
    return statuses


def _mode_sequence(mode) -> list[int]:
    out: list[int] = []
    for m in (int(v) for v in mode):
        if not out or out[-1] != m:
            out.append(m)
    return out


# -- reporting ------------------------------------------------------------------------------------
class Reporter:
    """Status lines on stderr (one per scenario, and its warnings even when quiet) and, on a
    terminal, a progress bar."""

    def __init__(self, stream: TextIO, total: int, quiet: bool, verbose: bool):
        self.stream = stream
        self.total = total
        self.done = 0
        self.quiet = quiet
        self.verbose = verbose
        try:
            self.bar = (not quiet) and total > 0 and stream.isatty()
        except (AttributeError, ValueError):
            self.bar = False

    def _clear(self) -> None:
        if self.bar:
            self.stream.write("\r\033[K")

    def _draw(self) -> None:
        if self.bar:
            width = 30
            filled = int(width * self.done / max(self.total, 1))
            self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total}")
            self.stream.flush()

    def start(self) -> None:
        self._draw()

    def report(self, outcome: Outcome, count: bool = True) -> None:
        if count:
            self.done += 1
        if not (self.quiet and outcome.status == EXIT_OK):
            self._clear()
            self.stream.write(f"{outcome.label}: {outcome.summary}\n")
            if self.verbose or outcome.status != EXIT_OK:
                for line in outcome.details:
                    self.stream.write(f"    {line}\n")
        if outcome.warnings:
            self._clear()
            for line in outcome.warnings:
                self.stream.write(f"{outcome.label}: warning: {line}\n")
        self._draw()
        self.stream.flush()

    def error(self, message: str) -> None:
        self._clear()
        self.stream.write(f"{PROG}: error: {message}\n")
        self._draw()
        self.stream.flush()

    def finish(self) -> None:
        if self.bar:
            self._clear()
            self.stream.flush()


# -- arguments ------------------------------------------------------------------------------------
class UsageError(Exception):
    """Bad command line (exit 2)."""


def _jobs(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def _stop_time(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a time >= 0 s, got {text!r}")
    return value


def _version() -> str:
    """The installed distribution's version (pyproject.toml's)."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("mmpr")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "unknown (not installed)"


class _VersionAction(argparse.Action):
    """--version: prints "<prog> <version>" and exits 0, as argparse's "version" action, but
    reads the version (importlib.metadata: tens of milliseconds) only when asked for it."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings=option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        parser._print_message(f"{PROG} {_version()}\n", sys.stdout)
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Plan verified, jerk-limited actuator trajectories of the 3-PRPiR robot "
                    "from YAML scenario files, written as CSV.",
        epilog="Exit status: 0 planned and verified; 2 invalid input; 3 no motion for a valid "
               "scenario (or no certificate, unless --allow-uncertified, or a used-up time budget); "
               "1 internal error; 130 interrupted by ^C, 143 by SIGTERM. With several scenarios, "
               "the worst.")
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO.yaml", type=Path,
                   help="scenario file(s)")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="CSV file (one scenario), '-' for stdout (one scenario), or directory "
                        "(default: <scenario stem>.csv in the current directory)")
    p.add_argument("--plot", metavar="PNG",
                   help="also write a PNG plot (a directory with several scenarios)")
    p.add_argument("--trajectory-yaml", metavar="FILE",
                   help="also write a ROS JointTrajectory-shaped YAML (in a directory: "
                        "<stem>.trajectory.yaml); never replaces a file that is not one of these")
    p.add_argument("--ros", metavar="DIR", type=Path,
                   help="also write the ROS 2 files in DIR (created if missing): per segment "
                        "<stem>.segment<k>.yaml (JointTrajectory and joint_trajectory_controller "
                        "constraints), <stem>.joint_limits.yaml (MoveIt) and <stem>.README.md")
    p.add_argument("--report", metavar="JSON",
                   help="also write the plan report: segments, mode switches (when the motion "
                        "stopped and resumed, the switch pose), margins, verification, solver "
                        "statistics (a directory with several scenarios)")
    p.add_argument("--view", metavar="HTML",
                   help="also write the 3D playback page of mmpr-view (a directory with several "
                        "scenarios)")
    p.add_argument("--certificate", metavar="JSON",
                   help="also write the certificate of the CSV (docs/certificate.md): the boxes that "
                        "tile its time, with what each proves, which `mmpr-verify SCENARIO CSV "
                        "--certificate JSON` re-checks without any search (a directory with several "
                        "scenarios: <stem>.certificate.json)")
    p.add_argument("--no-timings", action="store_true",
                   help="leave the wall and CPU times (stats.t_plan, t_nlp, t_verify, the solver's "
                        "t_wall_total, t_proc_total) out of --report, so that identical runs write "
                        "byte-identical reports")
    p.add_argument("--allow-uncertified", action="store_true",
                   help="write a plan whose certificate could not be proved (exit 0, with a "
                        "warning even with -q; the report says certified: false) instead of "
                        "exiting 3 with nothing written")
    p.add_argument("--stop-at", type=_stop_time, metavar="T",
                   help="write the motion up to T s followed by the fastest verified stop from "
                        "its state at T (T at or after the end: the whole motion)")
    p.add_argument("--scheduler", metavar="ADDRESS", type=scheduler_argument,
                   help="plan on the Dask cluster at ADDRESS (tcp://HOST:PORT, e.g. tcp://host:8786; "
                        "its workers need mmpr installed); the outputs come back and are written here")
    p.add_argument("-j", "--jobs", type=_jobs, default=1, metavar="N",
                   help="plan up to N scenarios in parallel processes (default 1)")
    p.add_argument("--version", action=_VersionAction, help="show program's version number and exit")
    g = p.add_mutually_exclusive_group()
    g.add_argument("-q", "--quiet", action="store_true", help="report failures only")
    g.add_argument("-v", "--verbose", action="store_true",
                   help="more detail: timings, files written, the planner's log, tracebacks")
    return p


def _is_dir_target(value: str | None, several: bool) -> bool:
    """Whether an output option names a directory: several scenarios, an existing directory,
    or a path written with a trailing slash."""
    return value is not None and (several or value.endswith(("/", os.sep)) or Path(value).is_dir())


def _target(option: str, raw: str | None, stem: str, suffix: str, several: bool,
            default_dir: Path | None) -> Path | None:
    """Where one output of one scenario goes; raises UsageError for impossible places."""
    if raw is None:
        return None if default_dir is None else default_dir / f"{stem}{suffix}"
    value = Path(raw)
    if _is_dir_target(raw, several):
        if value.exists() and not value.is_dir():
            raise UsageError(f"{option}: {value} is a file, but several scenarios need a directory")
        if not value.exists() and value.suffix and not raw.endswith(("/", os.sep)):
            # A new FILE.csv would become a directory of that name: surely not what was meant.
            raise UsageError(f"{option}: {raw} names a file, but several scenarios need a directory "
                             f"(write {raw}/ to create a directory of that name)")
        return value / f"{stem}{suffix}"
    parent = value.parent
    if not parent.is_dir():
        raise UsageError(f"{option}: directory {parent} does not exist")
    return value


def _check_targets(jobs: list[Job], inputs: list[Path]) -> None:
    """No two outputs on one file, none on an input scenario, directories writable."""
    from planner.edge.writers import target_problem
    seen: dict[Path, str] = {}
    input_files = {p.resolve() for p in inputs if p.is_file()}
    for job in jobs:
        for kind, path in (("csv", job.csv), ("plot", job.plot), ("trajectory yaml", job.trajectory_yaml),
                           ("report", job.report), ("view", job.view), ("certificate", job.certificate)):
            if path is None:
                continue
            key = path.resolve()
            if key in seen:
                raise UsageError(f"{job.label} and {seen[key]} would both write {path}; give "
                                 f"distinct scenario stems or separate output options")
            if key in input_files:
                raise UsageError(f"the {kind} output {path} is an input scenario file")
            if path.is_dir():
                raise UsageError(f"the {kind} output {path} is a directory")
            problem = target_problem(path)  # a FIFO, /dev/null: before anything opens it
            if problem is not None:
                hint = " (`-o -` writes the CSV to stdout)" if kind == "csv" else ""
                raise UsageError(f"the {kind} output {path} {problem}{hint}")
            if path.exists() and not _replaceable(path):
                raise UsageError(f"the {kind} output {path} is read-only; make it writable or "
                                 f"choose another output")
            if kind == "trajectory yaml" and path.exists() and not _is_trajectory_yaml(path):
                raise UsageError(f"--trajectory-yaml: {path} exists and is not a trajectory YAML "
                                 f"written by {PROG} (its first line is not 'segments:'); not "
                                 f"replacing it: move it or choose another path")
            seen[key] = job.label


_TRAJECTORY_YAML_HEAD = b"segments:\n"
"""How a trajectory YAML of ours begins (`planner.edge.writers.trajectory_yaml_bytes`)."""


def _is_trajectory_yaml(path: Path) -> bool:
    """Whether an existing file is a trajectory YAML written by mmpr-plan, by its first line
    (only those bytes are read); unreadable: no."""
    try:
        with open(path, "rb") as f:
            return f.read(len(_TRAJECTORY_YAML_HEAD)) == _TRAJECTORY_YAML_HEAD
    except OSError:
        return False


def _replaceable(path: Path) -> bool:
    """Whether an existing output may be replaced: we may write it, and its permission bits
    allow writing to someone (the rename would replace a read-only file, even as root)."""
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return os.access(path, os.W_OK) and bool(mode & 0o222)


def _make_dirs(option: str, raw: str | None, several: bool) -> None:
    """Create a missing output directory (only once every check has passed)."""
    if _is_dir_target(raw, several) and not Path(raw).exists():  # type: ignore[arg-type]
        value = Path(raw)  # type: ignore[arg-type]
        try:
            value.mkdir(parents=True)
        except OSError as exc:
            raise UsageError(f"{option}: cannot create directory {value}: {exc.strerror}") from None


def _check_writable(jobs: list[Job]) -> None:
    dirs = {p.parent for job in jobs for p in (job.csv, job.plot, job.trajectory_yaml, job.report,
                                               job.view, job.certificate) if p}
    for d in sorted(dirs):
        if not os.access(d if str(d) else ".", os.W_OK | os.X_OK):
            raise UsageError(f"cannot write to directory {d}")


def _setup_logging(verbose: bool) -> None:
    if verbose:
        import logging  # only for -v (with concurrent.futures, --jobs: 5-10 ms of a cold start)
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("    %(name)s: %(message)s"))
        for name in ("planner", "kinematics"):
            log = logging.getLogger(name)
            log.setLevel(logging.INFO)
            if not log.handlers:
                log.addHandler(handler)


def _pool(workers: int) -> ProcessPoolExecutor:
    """The batch's workers: processes forked from a forkserver that preloads the planner.

    Not planner.edge.executor's Dask cluster: its start ignores ^C for seconds (about 5 s here)
    and its stop() could not interrupt running jobs (Client.run with wait=False needs a
    coroutine; get_worker() fails inside Client.run), so ^C left the jobs running and
    writing; tests/commands/test_cli_interrupt.py shows it. Here ^C reaches `_stop_workers`."""
    import multiprocessing as mp
    import signal
    import threading
    from concurrent.futures import ProcessPoolExecutor
    method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
    ctx = mp.get_context(method)
    if method == "forkserver":
        # mmpr._forkserver first: the forkserver dies with this process (`die_with_parent`).
        # The schema and the planner by name: mmpr.plan loads them only when first needed.
        ctx.set_forkserver_preload(["mmpr._forkserver", "mmpr.plan", "planner.edge.scenario", "planner.pipeline",
                                    "planner.edge.writers"])
        # The forkserver inherits an ignored SIGINT across its exec, so a ^C to the process
        # group while it imports the planner cannot print its traceback; only the spawn
        # itself (milliseconds) runs with ^C ignored here.
        main = threading.current_thread() is threading.main_thread()
        old = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
        try:
            from multiprocessing import forkserver
            forkserver.ensure_running()
        finally:
            if main:
                signal.signal(signal.SIGINT, old)
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_worker_init,
                               initargs=(os.getpid(),))


def die_with_parent(parent: int | None = None) -> None:
    """Have the kernel SIGKILL this process when its parent dies (Linux PR_SET_PDEATHSIG; a
    no-op elsewhere), so that `--jobs` workers and their forkserver never outlive mmpr-plan,
    even when it is SIGKILLed and cannot stop them. `parent`: a pid that must still be alive
    (else this process exits at once: it died before the request took effect)."""
    import signal
    if not sys.platform.startswith("linux"):
        return
    with suppress(Exception):
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    if parent is not None:
        try:
            os.kill(parent, 0)
        except ProcessLookupError:
            os._exit(EXIT_INTERRUPTED)
        except OSError:
            pass


def _worker_init(parent: int | None = None) -> None:
    """Workers die with their parent (the forkserver, which dies with mmpr-plan, pid `parent`:
    `die_with_parent`) and leave ^C to the parent (a terminal sends it to the whole process
    group), which stops them with SIGTERM (`_worker_sigterm`)."""
    import signal
    die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _worker_sigterm)


def _worker_sigterm(signum, frame) -> None:  # pragma: no cover - runs in a worker process
    """Stop now. While files are being written, unwind like ^C so the temporaries are removed
    (then exit); elsewhere no temporary exists, so exit at once: unwinding through IPOPT would
    let CasADi report it as a solver failure and the planner try the next route."""
    from planner.edge import writers
    if writers.writing():
        raise KeyboardInterrupt
    os._exit(EXIT_INTERRUPTED)


def _run_in_worker(job: Job) -> Outcome:
    """`run_job` in a pool worker; stopped while writing, it removes its temporaries and exits."""
    try:
        return run_job(job)
    except KeyboardInterrupt:
        os._exit(EXIT_INTERRUPTED)


def _stop_workers(pool: ProcessPoolExecutor, timeout: float = 10.0) -> None:
    """Cancel what has not started, SIGTERM the workers and wait until they have cleaned up."""
    # ProcessPoolExecutor has no public way to stop running work before Python 3.14;
    # shutdown() forgets the processes, so they are taken first. They are stopped before the
    # shutdown, which removes the queues a worker still starting up would read.
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for proc in procs:
        with suppress(Exception):
            proc.terminate()
    deadline = time.monotonic() + timeout
    for proc in procs:
        with suppress(Exception):
            proc.join(max(0.0, deadline - time.monotonic()))
    pool.shutdown(wait=False, cancel_futures=True)


def _as_completed(futures, poll: float = 0.2) -> Iterator:
    """as_completed with timed waits: a signal that the kernel hands to another thread (the
    executor's) reaches the main thread's handler only when it runs, not in an untimed wait."""
    from concurrent.futures import FIRST_COMPLETED, wait
    pending = set(futures)
    while pending:
        done, pending = wait(pending, timeout=poll, return_when=FIRST_COMPLETED)
        yield from done


_INTERRUPTED = False
"""Set by ^C / SIGTERM while `main` runs, even where a library swallowed the interrupt."""
_HANDLING = False
"""Whether `main` handles ^C and SIGTERM itself (the caller had left both at their defaults)."""


_DEFER = False
"""While set, ^C / SIGTERM are only recorded (`_deferred_interrupts`)."""


_SIGNAL: int | None = None
"""The signal (SIGINT or SIGTERM) that interrupted `main` last, for its exit status."""


def _on_interrupt(signum, frame) -> None:  # pragma: no cover - exercised by a signal
    global _INTERRUPTED, _SIGNAL
    _INTERRUPTED = True
    _SIGNAL = signum
    if not _DEFER:
        raise KeyboardInterrupt


@contextmanager
def _deferred_interrupts() -> Iterator[None]:
    """Record ^C instead of raising it inside the block, then raise it: starting the workers
    must not be cut in the middle (a half-launched worker prints a traceback)."""
    global _DEFER
    _DEFER = True
    try:
        yield
    finally:
        _DEFER = False
    _check_interrupted()


def _ignore_interrupts() -> None:
    """Ignore further ^C and SIGTERM (until `main` returns and restores the handlers)."""
    import signal
    import threading
    if _HANDLING and threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            with suppress(ValueError, OSError):
                signal.signal(sig, signal.SIG_IGN)


def _check_interrupted() -> None:
    """Raise KeyboardInterrupt if an interrupt came and was swallowed: CasADi turns ^C during
    IPOPT into a solver failure, after which the planner would try the next route and write."""
    if _INTERRUPTED:
        raise KeyboardInterrupt


@contextmanager
def _terminate_as_interrupt() -> Iterator[None]:
    """While active, SIGTERM unwinds like ^C, so temporary files are removed and no output
    is partial, and both are remembered (`_check_interrupted`); the previous handlers are
    restored afterwards."""
    import signal
    import threading

    from mmpr._entry import is_early
    global _INTERRUPTED, _HANDLING, _SIGNAL
    _INTERRUPTED = False
    _SIGNAL = None
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for sig, default in ((signal.SIGTERM, signal.SIG_DFL), (signal.SIGINT, signal.default_int_handler)):
            with suppress(ValueError, OSError):
                current = signal.getsignal(sig)
                if current in (default, None) or is_early(current):  # the console script's (mmpr._entry)
                    previous[sig] = signal.signal(sig, _on_interrupt)
    _HANDLING = len(previous) == 2
    try:
        yield
    finally:
        _HANDLING = False
        for sig, handler in previous.items():
            signal.signal(sig, handler)


# -- main -------------------------------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; returns the exit status (the console script exits with it)."""
    parser = build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse printed usage and the error
        return EXIT_OK if exc.code in (0, None) else EXIT_INVALID

    _setup_logging(args.verbose)
    with _terminate_as_interrupt():
        try:
            status = _run(args, parser)
        except KeyboardInterrupt:  # while reading scenarios: nothing written yet
            sys.stderr.write(f"{PROG}: interrupted\n")
            status = _interrupted_status()
    deadline = time.monotonic() + 0.3  # a solve about to return is let finish
    for thread in _SOLVERS:
        thread.join(max(0.0, deadline - time.monotonic()))
    if _SOLVERS:
        # A solve that an interrupt left running (`_interruptible`): nothing of it is written
        # and the clean-up is done; waiting for it, or letting the interpreter's shutdown run
        # beside it in CasADi's C code, is neither prompt nor safe, so the process ends here.
        # Also when it did return meanwhile: the libraries' exit handlers (OpenBLAS's) may still
        # print to stdout about memory its interrupted solve held.
        with suppress(Exception):
            sys.stdout.flush()
        with suppress(Exception):
            sys.stderr.flush()
        os._exit(status)
    return status


def _interrupted_status() -> int:
    """130 for ^C (SIGINT or a KeyboardInterrupt), 143 for SIGTERM."""
    import signal
    return EXIT_TERMINATED if _SIGNAL == signal.SIGTERM else EXIT_INTERRUPTED


def _end_start_up() -> None:
    """The console script's start-up is over (`mmpr._entry.end_start_up`: the garbage
    collector, off while the modules and the scenarios loaded, on again); a no-op when main
    was not started by the console script, and after the first call."""
    from mmpr._entry import end_start_up
    end_start_up()


def _run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    stderr = sys.stderr
    paths: list[Path] = args.scenarios
    several = len(paths) > 1
    reporter = Reporter(stderr, len(paths), args.quiet, args.verbose)
    statuses: list[int] = []

    # 1. Validate every scenario before planning anything.
    from planner.edge.scenario import Scenario, ScenarioError
    loaded: list[tuple[Path, Scenario]] = []
    for path in paths:
        try:
            loaded.append((path, Scenario.from_yaml(path)))
        except ScenarioError as exc:
            statuses.append(EXIT_INVALID)
            for line in exc.lines():
                reporter.report(Outcome(str(path), EXIT_INVALID, f"invalid: {line}"), count=False)
            reporter.done += 1

    # 2. Decide where every output goes; bad places are usage errors, before any planning.
    jobs: list[Job] = []
    to_stdout = args.output == "-"
    output = None if to_stdout else args.output
    try:
        if to_stdout and several:
            raise UsageError("-o -: the CSV goes to stdout for one scenario only; give a "
                             "directory for several")
        for option, value in (("-o", output), ("--plot", args.plot),
                              ("--trajectory-yaml", args.trajectory_yaml), ("--report", args.report),
                              ("--view", args.view), ("--certificate", args.certificate)):
            if several and value is not None and Path(value).exists() and not Path(value).is_dir():
                raise UsageError(f"{option}: {value} is a file, but several scenarios need a directory")
        for path, scenario in loaded:
            stem = scenario.stem
            jobs.append(Job(
                scenario=scenario, label=str(path),
                csv=None if to_stdout else _target("-o", output, stem, ".csv", several, Path(".")),
                plot=_target("--plot", args.plot, stem, ".png", several, None),
                trajectory_yaml=_target("--trajectory-yaml", args.trajectory_yaml, stem,
                                        ".trajectory.yaml", several, None),
                verbose=args.verbose,
                report=_target("--report", args.report, stem, ".json", several, None),
                view=_target("--view", args.view, stem, ".html", several, None),
                stop_at=args.stop_at, allow_uncertified=args.allow_uncertified,
                timings=not args.no_timings, ros=args.ros,
                certificate=_target("--certificate", args.certificate, stem, ".certificate.json", several, None)))
        if args.ros is not None and args.ros.exists() and not args.ros.is_dir():
            raise UsageError(f"--ros: {args.ros} is not a directory")
        _check_targets(jobs, paths)
        if jobs:
            for option, value in (("-o", output), ("--plot", args.plot),
                                  ("--trajectory-yaml", args.trajectory_yaml), ("--report", args.report),
                                  ("--view", args.view), ("--certificate", args.certificate)):
                _make_dirs(option, value, several)
            if args.ros is not None and not args.ros.exists():
                try:
                    args.ros.mkdir(parents=True)
                except OSError as exc:
                    raise UsageError(f"--ros: cannot create directory {args.ros}: {exc.strerror}") from None
            if args.ros is not None and not os.access(args.ros, os.W_OK | os.X_OK):
                raise UsageError(f"--ros: cannot write to directory {args.ros}")
            _check_writable(jobs)
    except UsageError as exc:
        reporter.finish()
        parser.print_usage(stderr)
        stderr.write(f"{PROG}: error: {exc}\n")
        return EXIT_INVALID

    # 3. Plan: in this process, or in a pool of worker processes.
    reporter.start()
    if args.scheduler is not None or (args.jobs > 1 and len(jobs) > 1):
        _end_start_up()  # in this process, run_job's first plan ends it
    try:
        if args.scheduler is not None:
            statuses += _run_on_cluster(args.scheduler, jobs, reporter)
        elif args.jobs > 1 and len(jobs) > 1:
            with _deferred_interrupts():
                pool = _pool(min(args.jobs, len(jobs)))
            with pool:
                try:
                    with _deferred_interrupts():  # submit starts the worker processes
                        futures = {pool.submit(_run_in_worker, job): job for job in jobs}
                    for fut in _as_completed(futures):
                        try:
                            outcome = fut.result()
                        except Exception as exc:  # a worker died
                            outcome = Outcome(futures[fut].label, EXIT_INTERNAL,
                                              f"internal error: worker failed: {type(exc).__name__}: {exc}")
                        statuses.append(outcome.status)
                        reporter.report(outcome)
                except KeyboardInterrupt:
                    _ignore_interrupts()  # a second ^C must not cut the clean-up short
                    _stop_workers(pool)  # before the pool's exit, which would wait for every job
                    raise
        else:
            for job in jobs:
                outcome = run_job(job)
                _check_interrupted()  # the job may have failed because an interrupt was swallowed
                statuses.append(outcome.status)
                reporter.report(outcome)
    except KeyboardInterrupt:
        reporter.finish()
        stderr.write(f"{PROG}: interrupted\n")
        return _interrupted_status()
    reporter.finish()
    return worst(statuses)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
