"""Scenario files: the YAML a user writes, validated into a `PlanRequest`.

A scenario is a YAML mapping; docs/scenarios.md documents every key, its default and unit::

    name: mode2-to-mode4                     # optional (default: the file's stem)
    robot: {d1: 0.5, d2: 1.0, d3: 0.1, d4: 0.1, l: 1.0, unit: u}   # optional; the paper's
                                             # (+ inertia: {...}, for mmpr-sim only)
    working_mode: [1, 1, 1]                  # optional; signs of rho_i - C_i,y
    limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0, stroke: [-3, 3]}
                                             # (+ max_force, for mmpr-sim only)
                                             # stroke also [[min, max]] x 3, one per actuator
    velocity_scaling: 1.0                    # optional, (0, 1]: x max_velocity (MoveIt's)
    acceleration_scaling: 1.0                # optional, (0, 1]: x max_acceleration; jerk kept
    pose_bounds: {y: [-1, 1], alpha: [-0.3, 0.3]}   # optional; alpha an arc in [-pi, pi]
    margins: {det_a: 0.01, det_b: {1: 0.2}}  # optional; scalar = every mode, mapping = those modes
    transitions: {policy: home, dwell: 0.5}  # optional; home | manifold, dwell s at rest
    objective: time                          # optional; time | smooth
    start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
                                             # or {mode, rho, velocity, acceleration, pose (a hint)}
    goal:  {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}
    waypoints: []                            # optional ordered list of {mode, pose, stop, path}
                                             # stop: false passes it at speed (same mode as the stops around it)
                                             # path: line | {arc: {via: POSE}} (goal and waypoints): the
                                             # pose follows it from the stop before (same mode)
    path_tolerance: {position: 1e-5, angle: 1e-5}   # optional; robot unit (default 1e-5 l), rad
    output: {dt: 0.001}                      # optional; CSV sample period, s

Pose keys are the mode's own coordinates (mode 1: x, y, z; modes 2, 3: x, y, alpha; mode 4:
y, z, alpha), lengths in the robot's unit and alpha in rad (|alpha| <= pi). Margins not given
are derived from the scenario's robot (`planner.model.problem.default_margins`): 3 % of |det A| and
1 % of |det B| at the mode's home pose (`MARGIN_FRACTION_DET_A`, `MARGIN_FRACTION_DET_B`); for
the paper's robot, det A: mode 1: 0.0569, 2: 0.00214, 3: 0.00427, 4: 0.0188, det B: 0.0469. Unknown keys, duplicate
keys, wrong types and values out of their domain are all errors: `ScenarioError`, whose
`issues` name the field path, e.g. ``goal.pose.alpha: field required``.

The file is read with PyYAML's safe loader (a `yaml.SafeLoader` subclass that also rejects
duplicate keys (also keys equal as values, 2 and 0x2) and merge keys (``<<``), reads YAML-1.2 style exponents such as ``1e-3`` as numbers and reports a value
its tag cannot construct, such as ``!!int 1.5``, as an input error naming the field).

Bounds (docs/scenarios.md, "Size limits"), each an input error: the file at most
MAX_FILE_BYTES (1 MiB), nested at most MAX_YAML_DEPTH levels, at most MAX_YAML_NODES values
with every alias counted as what it stands for (an alias bomb stops at once);
transitions.dwell <= MAX_DWELL s; each limit <= MAX_LIMIT; each pose coordinate at most
MAX_REACH_FACTOR x the robot's largest dimension; and, known only once the motion is
planned, at most MAX_ROWS rows at output.dt (`check_rows`, `Scenario.check_rows`: an
OutputTooLongError naming output.dt, raised before any row is sampled).
"""

from __future__ import annotations

from contextlib import suppress
import math
import os
import re
import stat
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Sequence, get_args

import yaml
from pydantic import (AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field,
                      PrivateAttr, ValidationError, ValidationInfo, field_validator, model_validator)
from pydantic_core import InitErrorDetails, PydanticCustomError

from kinematics import MODE_NUMBERS, Mode, Robot, Uncertainty, spec
from planner.model.trajectory import MAX_ROWS
from planner.model.path import PathSpec, PathTolerance, position_coords
from planner.model.problem import (MAX_DT, MAX_DWELL, MAX_LIMIT, MIN_DT, ActuatorStart, Limits, Margins, PlanRequest,
                                   Transitions, Waypoint, check_angle, check_angle_bound, check_pass_through)

__all__ = ["InertiaSpec", "Issue", "MAX_REACH_FACTOR", "MAX_ROWS", "OutputTooLongError", "Scenario", "ScenarioError", "check_rows",
           "format_loc", "load_yaml"]

# MIN_DT, MAX_DT (output.dt), MAX_DWELL (transitions.dwell) and MAX_LIMIT (each limit) are the
# library's (planner.model.problem), as are the alpha rules (check_angle, check_angle_bound):
# a scenario file and a library call accept the same values.
MAX_REACH_FACTOR = 1e6
"""A pose coordinate (x, y, z of a start, waypoint or goal) is at most this many times the
robot's largest dimension in magnitude: far beyond its reach (about d2 + l), and small enough
that the kinematics' squares cannot overflow (a pose of 1e308 did, reported as [inf, ...])."""
# MAX_ROWS (planner.model.trajectory): beyond it `check_rows` raises OutputTooLongError, naming output.dt
MAX_FILE_BYTES = 1 << 20
"""Largest accepted scenario file (or text), bytes: 1 MiB (a scenario is a few hundred bytes)."""
MAX_YAML_DEPTH = 32
"""Deepest accepted nesting of YAML collections (a scenario needs 5: limits.stroke's pairs)."""
MAX_YAML_NODES = 10_000
"""Most values (nodes: keys, scalars, lists, mappings) a scenario document may hold, every
alias counted as the nodes it stands for (a scenario has about 50; a waypoint adds 11)."""


# -- errors ---------------------------------------------------------------------------------
Issue = tuple[str, str]
"""(field path, message), e.g. ('goal.pose.alpha', 'field required'); path '' = the file."""


class ScenarioError(ValueError):
    """An invalid scenario: unreadable file, YAML syntax, schema or value out of its domain.

    `issues` lists (field path, message) pairs; `source` is the file (or None)."""

    def __init__(self, issues: Sequence[Issue], source: str | Path | None = None):
        self.issues: tuple[Issue, ...] = tuple(issues)
        self.source = None if source is None else str(source)
        super().__init__(str(self))

    def lines(self) -> list[str]:
        """One 'path: message' line per issue (without the source)."""
        return [f"{p}: {m}" if p else m for p, m in self.issues]

    def __str__(self) -> str:
        prefix = f"{self.source}: " if self.source else ""
        return "\n".join(prefix + line for line in self.lines())


class OutputTooLongError(ScenarioError):
    """A motion whose trajectory at output.dt would have more than MAX_ROWS rows; the issue
    names `output.dt`. `duration` (s), `dt` (s) and `rows` (estimated; inf if it overflows)."""

    def __init__(self, duration: float, dt: float, rows: float, source: str | Path | None = None):
        self.duration, self.dt, self.rows = duration, dt, rows
        if not math.isfinite(duration):
            msg = f"the motion's duration is {duration} s, so no trajectory can be written"
        else:
            count = f"{rows:,.0f}" if math.isfinite(rows) and rows < 1e15 else f"{rows:.3g}"
            need = duration / (MAX_ROWS - 1)
            fix = (f"make output.dt at least {_round_up(need)} s or the motion shorter" if need <= MAX_DT
                   else f"even output.dt = {MAX_DT:g} s (its largest) is too fine: make the motion shorter")
            msg = (f"the motion lasts {duration:.6g} s: sampled every {dt:g} s that is {count} rows, more "
                   f"than the limit of {MAX_ROWS:,} (docs/scenarios.md); {fix}")
        super().__init__([("output.dt", msg)], source)


def _round_up(x: float) -> str:
    """x rounded up to 2 significant digits (a dt that surely fits)."""
    if not (math.isfinite(x) and x > 0):
        return f"{x:g}"
    scale = 10.0 ** (math.floor(math.log10(x)) - 1)
    return f"{math.ceil(x / scale * (1 - 1e-12)) * scale:.2g}"


def check_rows(duration: float, dt: float, source: str | Path | None = None) -> int:
    """The number of rows of a trajectory of `duration` s sampled every `dt` s (duration / dt
    rounded up, + 1; the output grid may add a few); raises OutputTooLongError (naming
    output.dt, with the duration, dt and the count) above MAX_ROWS or for a duration that is
    not finite. Call it before sampling: the rows would take minutes and gigabytes."""
    duration, dt = float(duration), float(dt)
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt: must be positive and finite, got {dt}")
    ratio = duration / dt if math.isfinite(duration) else math.inf
    if not math.isfinite(ratio):
        raise OutputTooLongError(duration, dt, math.inf, source)
    rows = max(math.ceil(ratio - 1e-9), 0) + 1
    if rows > MAX_ROWS:
        raise OutputTooLongError(duration, dt, rows, source)
    return rows


def format_loc(loc: Sequence[str | int]) -> str:
    """A pydantic loc tuple as a field path: ('waypoints', 0, 'pose', 'x') -> 'waypoints[0].pose.x'."""
    out = ""
    for part in loc:
        if isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _short(value: Any, limit: int = 60) -> str:
    try:
        text = repr(value)
    except ValueError:  # an int of more digits than Python converts (sys.int_info)
        text = f"<an integer of about {int(value.bit_length() * 0.30103)} digits>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _allowed_keys(loc: Sequence[str | int]) -> list[str] | None:
    """Field names of the model that a loc (ending in the unknown key) points into."""
    model: Any = Scenario
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)) or part not in model.model_fields:
            return None
        model = _model_of(model.model_fields[part].annotation)
    if isinstance(model, type) and issubclass(model, BaseModel):
        return list(model.model_fields)
    return None


def _model_of(annotation: Any) -> Any:
    """The BaseModel inside an annotation such as `X`, `X | None`, `list[X]`, `tuple[X, ...]`."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_of(arg)
        if found is not None:
            return found
    return None


def _issue_from_error(err: dict[str, Any]) -> Issue:
    """Our wording of one pydantic error dict."""
    loc = list(err["loc"])
    kind = err["type"]
    msg: str = err["msg"]
    key_error = bool(loc) and loc[-1] == "[key]"
    if key_error:
        loc = loc[:-1]
    path = format_loc(loc)
    if kind == "missing":
        return path, "field required"
    if kind == "extra_forbidden":
        allowed = _allowed_keys(loc)
        if allowed:
            import difflib  # only for an unknown key's hint (its import is a cold start's cost)

            close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            return path, f"unknown key (allowed: {', '.join(allowed)}){hint}"
        return path, "unknown key"
    if kind == "value_error" and msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    elif kind == "assertion_error" and msg.startswith("Assertion failed, "):
        msg = msg[len("Assertion failed, "):]
    msg = msg[:1].lower() + msg[1:]
    if key_error:
        return path, f"invalid key: {msg}"
    if kind not in ("value_error", "unknown_pose_key", "mmpr_value") and "input" in err:
        msg += f", got {_short(err['input'])}"
    return path, msg


def _issues_from_validation(exc: ValidationError) -> list[Issue]:
    seen: list[Issue] = []
    for err in exc.errors(include_url=False):
        issue = _issue_from_error(err)
        if issue not in seen:
            seen.append(issue)
    return seen


# -- YAML -----------------------------------------------------------------------------------
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
"""Numbers like 1e-3 (no dot), which YAML 1.1 resolvers leave as strings."""


class _LoadError(yaml.YAMLError):
    """A document beyond the loader's bounds, or a value its tag cannot construct: the field
    path (keys and indices from the root) where it was found, a message and the position."""

    def __init__(self, path: Sequence[str | int], message: str, mark: Any = None):
        super().__init__(message)
        self.path = tuple(path)
        self.message = message
        self.mark = mark


def _path_part(index: Any) -> str | int:
    """A path component from PyYAML's compose_node `index`: a mapping key's node or a sequence index."""
    if isinstance(index, int):
        return index
    if isinstance(index, yaml.ScalarNode):
        return index.value
    return "?"  # a key (or a complex key's value)


def _field_of(path: Sequence[str | int]) -> str:
    """A field to name for a path: down to its last key among the first 4 components (a path
    that nests deeply in lists names the field that holds the lists)."""
    head = list(path[:4])
    while head and not isinstance(head[-1], str):
        head.pop()
    return format_loc(head)


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, bounded and stricter: the document may nest at most
    MAX_YAML_DEPTH levels and hold at most MAX_YAML_NODES nodes, counting every alias as the
    nodes it stands for (so that an alias bomb stops at once); an alias inside its own anchor
    (a recursive structure), duplicate mapping keys (PyYAML keeps the last one silently),
    also keys written differently that are equal as values (2, 0x2, 2.0, +2, true and 1), and
    merge keys (``<<: *anchor``) are errors; unquoted numbers like 1e-3 are floats (YAML 1.2); a value its tag cannot
    construct (``!!int 1.5``) is an error naming its field. Otherwise yaml.safe_load's."""

    def __init__(self, stream: str):
        super().__init__(stream)
        self._path: list[str | int] = []  # from the root to the node being composed
        self._nodes = 0  # composed so far, aliases counted as their expansion
        self._deepest = 0  # the deepest level reached in the node being composed (aliases expanded)
        self._anchored: dict[str, tuple[int, int]] = {}  # anchor -> (nodes, height) of its node
        self._open: set[str] = set()  # anchors of the collections being composed
        self._where: dict[int, tuple[str | int, ...]] = {}  # id(node) -> its path, for errors

    def _reach(self, nodes: int, depth: int, mark: Any) -> None:
        self._nodes += nodes
        if depth > MAX_YAML_DEPTH:
            raise _LoadError(self._path, f"nested more than {MAX_YAML_DEPTH} levels deep (a scenario "
                                         f"needs 5)", mark)
        if self._nodes > MAX_YAML_NODES:
            raise _LoadError(self._path, f"the document has more than {MAX_YAML_NODES} values, aliases "
                                         f"expanded (a scenario has about 50)", mark)
        self._deepest = max(self._deepest, depth)

    def compose_node(self, parent: Any, index: Any) -> Any:
        if parent is not None:
            self._path.append(_path_part(index))
        try:
            return self._compose_counted(parent, index)
        finally:
            if parent is not None:
                self._path.pop()

    def _compose_counted(self, parent: Any, index: Any) -> Any:
        depth = len(self._path) + 1
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            if event.anchor in self._open:
                raise _LoadError(self._path, f"the alias *{event.anchor} is inside its own anchor "
                                             f"(a recursive structure)", event.start_mark)
            nodes, height = self._anchored.get(event.anchor, (1, 1))  # undefined: PyYAML's error
            self._reach(nodes, depth + height - 1, event.start_mark)
            return super().compose_node(parent, index)
        before, outer = self._nodes, self._deepest
        self._deepest = 0
        self._reach(1, depth, event.start_mark)
        anchor = event.anchor
        if anchor is not None:
            self._open.add(anchor)
        node = super().compose_node(parent, index)
        self._open.discard(anchor)  # type: ignore[arg-type]
        if anchor is not None:
            self._anchored[anchor] = (self._nodes - before, self._deepest - depth + 1)
        self._deepest = max(outer, self._deepest)
        self._where.setdefault(id(node), tuple(self._path))
        return node

    def compose_mapping_node(self, anchor: Any) -> Any:
        node = super().compose_mapping_node(anchor)
        written: set[str] = set()  # the keys as written
        values: dict[Any, str] = {}  # the values of the keys that are not strings, and how written
        for key, _ in node.value:
            if key.tag == "tag:yaml.org,2002:merge":  # `<<: *anchor`
                raise _LoadError(self._path, "merge keys (<<) are not supported: write the keys out",
                                 key.start_mark)
            if isinstance(key, yaml.ScalarNode):
                if key.value in written:
                    raise _LoadError(self._path, f"duplicate key {key.value!r}", key.start_mark)
                written.add(key.value)
                value = self.construct_object(key)
                if type(value) is not str:
                    with suppress(TypeError):  # unhashable: PyYAML's own error follows
                        if value in values:
                            raise _LoadError(self._path, f"duplicate key {key.value!r}: the same as the "
                                                         f"key {values[value]!r}", key.start_mark)
                        values[value] = key.value
        return node

    def construct_object(self, node: Any, deep: bool = False) -> Any:
        try:
            return super().construct_object(node, deep)
        except (ValueError, KeyError, TypeError, OverflowError) as exc:
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            what = _short(node.value) if isinstance(node, yaml.ScalarNode) else f"this {node.id}"
            raise _LoadError(self._where.get(id(node), ()), f"cannot read {what} as {tag}",
                             node.start_mark) from exc


_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789"))


def _at(mark: Any) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""


def load_yaml(text: str, source: str | Path | None = None) -> Any:
    """Parse YAML text safely (`_Loader`: yaml.safe_load's semantics, within the documented
    bounds: MAX_FILE_BYTES, MAX_YAML_DEPTH, MAX_YAML_NODES); every problem is a ScenarioError,
    with the line and column, naming the field where one is known."""
    size = len(text) if len(text) > MAX_FILE_BYTES else len(text.encode("utf-8", "surrogatepass"))
    if size > MAX_FILE_BYTES:
        raise ScenarioError([("", _too_large(size))], source)
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        return None if node is None else loader.construct_document(node)
    except _LoadError as exc:
        where = f" ({_at(exc.mark)})" if exc.mark is not None else ""
        raise ScenarioError([(_field_of(exc.path), exc.message + where)], source) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{_at(mark)}: " if mark else ""
        what = " ".join(str(p) for p in (exc.context, exc.problem) if p)
        raise ScenarioError([("", f"YAML syntax error: {where}{what}")], source) from None
    except yaml.YAMLError as exc:
        raise ScenarioError([("", f"YAML syntax error: {exc}")], source) from None
    except (ValueError, KeyError, TypeError, OverflowError, RecursionError) as exc:  # a last guard
        raise ScenarioError([("", f"cannot read the YAML: {type(exc).__name__}: {_short(str(exc))}")],
                            source) from None
    finally:
        loader.dispose()


def _too_large(size: int | None) -> str:
    got = f"{size} bytes, more" if size is not None else "more"
    return (f"the file is too large: {got} than the limit of {MAX_FILE_BYTES} bytes ({MAX_FILE_BYTES >> 20} "
            f"MiB; a scenario is a few hundred bytes)")


# -- field types -------------------------------------------------------------------------------
def _finite(**constraints: float) -> Any:
    return Field(strict=True, allow_inf_nan=False, **constraints)


Number = Annotated[float, _finite()]
"""A finite real number (an int is accepted; bools and strings are not)."""
Positive = Annotated[float, _finite(gt=0)]
NonNegative = Annotated[float, _finite(ge=0)]


def _check_angle(value: float) -> float:
    return check_angle(None, value)  # the library's rule


Angle = Annotated[Number, AfterValidator(_check_angle)]


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _mode_number(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value not in MODE_NUMBERS:
        raise ValueError(f"must be one of {', '.join(map(str, MODE_NUMBERS))}, got {_short(value)}")
    return value


def _mode_key(value: Any) -> int:
    if isinstance(value, str) and value.strip() in ("1", "2", "3", "4"):
        return int(value)
    return _mode_number(value)


ModeNumber = Annotated[int, BeforeValidator(_mode_number)]
ModeKey = Annotated[int, BeforeValidator(_mode_key)]


def _sign(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value not in (1, -1):
        raise ValueError(f"must be 1 or -1, got {_short(value)}")
    return value


Sign = Annotated[int, BeforeValidator(_sign)]


def _is_finite(value: float) -> bool:
    """math.isfinite, False for an int too large for a float (rather than OverflowError)."""
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def _check_scalar(value: float, minimum: float, strict: bool, maximum: float | None = None) -> float:
    """A finite number > minimum (strict) or >= minimum, and <= maximum if given, else one
    ValueError (rather than one error per actuator or mode after broadcasting)."""
    if not _is_finite(value):
        if isinstance(value, int):  # an int beyond the floats' range (about 1.8e308)
            bound = f"<= {maximum:g}" if maximum is not None else "a number in the floats' range"
            raise ValueError(f"must be {bound}, got {_short(value)}")
        raise ValueError(f"must be finite, got {_short(value)}")
    if (value <= minimum) if strict else (value < minimum):
        raise ValueError(f"must be {'>' if strict else '>='} {minimum:g}, got {value!r}")
    if maximum is not None and value > maximum:
        raise ValueError(f"must be <= {maximum:g}, got {_short(value)}")
    return float(value)


def _per_actuator(value: Any) -> Any:
    if _is_number(value):
        _check_scalar(value, 0.0, True, MAX_LIMIT)
        return (value, value, value)
    if isinstance(value, (list, tuple)):
        if len(value) != 3:
            raise ValueError(f"expected a number or a list of 3 numbers (one per actuator), "
                             f"got a list of {len(value)}")
        return tuple(value)
    raise ValueError(f"expected a number or a list of 3 numbers (one per actuator), got {_short(value)}")


Limit = Annotated[float, _finite(gt=0, le=MAX_LIMIT)]
PerActuator = Annotated[tuple[Limit, Limit, Limit], BeforeValidator(_per_actuator)]
"""A positive limit (<= MAX_LIMIT) per actuator (3,); a scalar applies to all three."""


def _margin_table(value: Any) -> Any:
    if _is_number(value):
        _check_scalar(value, 0.0, False)
        return {int(m): value for m in Mode}
    if isinstance(value, dict):
        return value
    raise ValueError(f"expected a number (every mode) or a mapping {{mode: margin}}, got {_short(value)}")


MarginTable = Annotated[dict[ModeKey, NonNegative], BeforeValidator(_margin_table)]
"""Margins per mode; a scalar in the file applies to every mode."""


def _raise_at(title: str, errors: list[tuple[tuple[str | int, ...], str, Any]]) -> None:
    """Raise one pydantic error per (loc inside the field, message, input)."""
    raise ValidationError.from_exception_data(title, [
        InitErrorDetails(type=PydanticCustomError("mmpr_value", message), loc=loc, input=value)
        for loc, message, value in errors])


def _pair_problem(value: Any) -> str | None:
    """Why `value` is not a finite [min, max] with min < max (None if it is)."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        return f"expected [min, max], got {_short(value)}"
    if not all(_is_number(v) for v in value):
        return f"min and max must be numbers, got {_short(list(value))}"
    if not all(_is_finite(v) for v in value):
        return f"min and max must be finite, got {_short(list(value))}"
    if not value[0] < value[1]:
        return f"need [min, max] with min < max, got {list(value)}"
    return None


_STROKE_SHAPES = ("expected [min, max] (every actuator) or 3 pairs [[min, max], [min, max], "
                  "[min, max]] (one per actuator)")


def _stroke(value: Any) -> Any:
    """limits.stroke: one [min, max] -> ((min, max),); three pairs -> a 3-tuple of pairs."""
    if value is None:
        return None
    if isinstance(value, (list, tuple)) and len(value) == 2 and not any(
            isinstance(v, (list, tuple)) for v in value):
        problem = _pair_problem(value)
        if problem:
            raise ValueError(problem)
        return ((float(value[0]), float(value[1])),)
    if isinstance(value, (list, tuple)) and len(value) == 3 and all(isinstance(v, (list, tuple)) for v in value):
        errors = [((i,), problem, v) for i, v in enumerate(value) if (problem := _pair_problem(v))]
        if errors:
            _raise_at("stroke", errors)
        return tuple((float(lo), float(hi)) for lo, hi in value)
    raise ValueError(f"{_STROKE_SHAPES}, got {_short(value)}")


Stroke = Annotated[tuple[tuple[float, float], ...] | None, BeforeValidator(_stroke)]
"""Actuator stroke: ((min, max),) for every actuator or one (min, max) per actuator."""


def _bound(value: Any) -> Any:
    problem = _pair_problem(value)
    if problem:
        raise ValueError(problem)
    return (float(value[0]), float(value[1]))


def _angle_bound(value: Any) -> Any:
    return check_angle_bound(None, *_bound(value))  # the library's rule


Bound = Annotated[tuple[float, float] | None, BeforeValidator(lambda v: None if v is None else _bound(v))]
AngleBound = Annotated[tuple[float, float] | None,
                       BeforeValidator(lambda v: None if v is None else _angle_bound(v))]


def _scaling(value: float) -> float:
    if not 0 < value <= 1:
        raise ValueError(f"must be in (0, 1] (a fraction of the limit, as MoveIt's scaling "
                         f"factors), got {value!r}")
    return value


Scaling = Annotated[Number, AfterValidator(_scaling)]

_UNIT = re.compile(r"[^\W\d_]{1,8}")
"""A length unit's name: 1 to 8 letters (it is written into plot labels)."""


def _unit(value: Any) -> Any:
    if not isinstance(value, str) or not _UNIT.fullmatch(value):
        raise ValueError(f"must be the name of a length unit, 1 to 8 letters (e.g. m, mm, u), "
                         f"got {_short(value)}")
    return value


Unit = Annotated[str, BeforeValidator(_unit)]


# -- models -----------------------------------------------------------------------------------
class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _triple(value: Any) -> Any:
    if isinstance(value, (list, tuple)) and len(value) != 3:
        raise ValueError(f"expected a list of 3 numbers, got a list of {len(value)}")
    return value


Triple = Annotated[tuple[Number, Number, Number], BeforeValidator(_triple)]
PositiveTriple = Annotated[tuple[Positive, Positive, Positive], BeforeValidator(_triple)]


class InertiaSpec(_Model):
    """Masses (kg), the platform's principal moments of inertia about P (kg u^2) and gravity
    (u/s^2) for `mmpr-sim` (docs/simulation.md). The planner is kinematic: it reads none of
    these. `platform_inertia` None: a solid sphere of radius max(d3, d4) of platform_mass."""

    platform_mass: Annotated[float, _finite(gt=0, le=1e9)] = 1.0
    leg_mass: Annotated[float, _finite(gt=0, le=1e9)] = 0.1
    slider_mass: Annotated[float, _finite(gt=0, le=1e9)] = 0.5
    platform_inertia: PositiveTriple | None = None
    gravity: Triple = (0.0, 0.0, 0.0)

    @field_validator("gravity")
    @classmethod
    def _gravity_bounded(cls, value: tuple[float, float, float]) -> tuple[float, float, float]:
        if max(abs(g) for g in value) > MAX_LIMIT:
            raise ValueError(f"each component must be within +-{MAX_LIMIT:g} u/s^2, got {list(value)}")
        return value


class RobotSpec(_Model):
    """Robot dimensions in its length unit `unit` (the paper's dimensions by default; the
    paper names no unit, hence 'u'); `inertia`: for mmpr-sim only (None: its defaults)."""

    d1: Positive = 0.5
    d2: Positive = 1.0
    d3: Positive = 0.1
    d4: Positive = 0.1
    l: Positive = 1.0
    unit: Unit = "u"
    inertia: InertiaSpec | None = None


class LimitsSpec(_Model):
    """Actuator limits per actuator (a scalar or 3 values), in unit/s, unit/s^2, unit/s^3;
    stroke [min, max] for every rho_i or one [min, max] per actuator (unit); max_force per
    actuator (kg unit/s^2), checked by mmpr-sim on the simulated forces, ignored by the planner."""

    max_velocity: PerActuator
    max_acceleration: PerActuator
    max_jerk: PerActuator
    stroke: Stroke = None
    max_force: PerActuator | None = None  # kg u/s^2 (N when u is m); mmpr-sim checks it, the planner does not


class LengthWidthsSpec(_Model):
    """Half-widths of the boxes of the robot's lengths (its unit); a length not given: 0."""

    d1: NonNegative = 0.0
    d2: NonNegative = 0.0
    d3: NonNegative = 0.0
    d4: NonNegative = 0.0
    l: NonNegative = 0.0


def _length_widths(value: Any) -> Any:
    """uncertainty.geometry: one number (every length) -> a mapping of all five."""
    if _is_number(value):
        _check_scalar(value, 0.0, False)
        return {name: value for name in ("d1", "d2", "d3", "d4", "l")}
    if isinstance(value, dict):
        return value
    raise ValueError(f"expected a number (every length) or a mapping {{d1, d2, d3, d4, l: half-width}}, "
                     f"got {_short(value)}")


class UncertaintySpec(_Model):
    """What the certificate must hold under (docs/scenarios.md): `geometry` bounds each of d1,
    d2, d3, d4, l by +-delta around its value (one number for all, or per length), `tracking`
    the actuators' deviation from the planned rho(t) by +-e at every instant (the robot's
    unit). Each half-width must be below its length, the tracking below l."""

    geometry: Annotated[LengthWidthsSpec, BeforeValidator(_length_widths)] = Field(default_factory=LengthWidthsSpec)
    tracking: NonNegative = 0.0

    def to_uncertainty(self) -> Uncertainty:
        g = self.geometry
        return Uncertainty((g.d1, g.d2, g.d3, g.d4, g.l), self.tracking)


class PoseBoundsSpec(_Model):
    """Bounds [min, max] on full-pose coordinates, kept by the whole motion in every mode.

    x, y, z in the robot's unit; alpha in rad with -pi <= min < max <= pi: the allowed
    orientations are the arc from min up to max, which never contains +-pi inside it, so a
    bounded motion never turns through +-pi. A stop's alpha is compared modulo 2 pi (alpha =
    -pi is inside a bound [0, pi])."""

    x: Bound = None
    y: Bound = None
    z: Bound = None
    alpha: AngleBound = None

    def as_dict(self) -> dict[str, tuple[float, float]]:
        return {c: b for c in ("x", "y", "z", "alpha") if (b := getattr(self, c)) is not None}


class MarginsSpec(_Model):
    """Singularity margins |det A| >= det_a, |det B| >= det_b; modes not listed keep defaults."""

    det_a: MarginTable = Field(default_factory=dict)
    det_b: MarginTable = Field(default_factory=dict)


class TransitionsSpec(_Model):
    """Mode switches: through the home pose or anywhere on the transition manifold."""

    policy: Literal["home", "manifold"] = "home"
    dwell: Annotated[float, _finite(ge=0, le=MAX_DWELL)] = 0.5


class OutputSpec(_Model):
    """Sampling of the written trajectory."""

    dt: Annotated[float, _finite(ge=MIN_DT, le=MAX_DT)] = 0.001


class _Pose1(_Model):
    x: Number
    y: Number
    z: Number


class _Pose23(_Model):
    x: Number
    y: Number
    alpha: Angle


class _Pose4(_Model):
    y: Number
    z: Number
    alpha: Angle


_POSE_MODELS: dict[int, type[_Model]] = {1: _Pose1, 2: _Pose23, 3: _Pose23, 4: _Pose4}


class ArcViaSpec(_Model):
    """The point an arc passes through: the mode's position coordinates (no alpha)."""

    via: dict[str, Number]


class ArcSpec(_Model):
    arc: ArcViaSpec


class PathToleranceSpec(_Model):
    """How far the pose may be from a stop's path: position (robot unit; default 1e-5 l) and
    angle (rad; default 1e-5)."""

    position: Positive | None = None
    angle: Positive = 1e-5


class StopSpec(_Model):
    """A pose at rest in a mode; `pose` holds exactly the mode's coordinates; `path` (not for the
    start): 'line' or {arc: {via: POSE}}, the path the pose follows from the stop before."""

    mode: ModeNumber
    pose: dict[str, Number]
    path: Any = None

    @field_validator("path", mode="before")
    @classmethod
    def _path_form(cls, value: Any, info: ValidationInfo) -> Any:
        if value is None or value == "line":
            return value
        if not isinstance(value, dict):
            raise ValueError(f"must be 'line' or {{arc: {{via: POSE}}}}, got {_short(value)}")
        arc = ArcSpec.model_validate(value)
        mode = info.data.get("mode")
        if mode is None:
            return arc
        coords = position_coords(Mode(mode))
        via = arc.arc.via
        issues = [InitErrorDetails(type=PydanticCustomError(
            "unknown_pose_key", "unknown key: a mode {mode} arc's via has {coords}",
            {"mode": mode, "coords": ", ".join(coords)}), loc=("arc", "via", k), input=via[k])
            for k in via if k not in coords]
        issues += [InitErrorDetails(type=PydanticCustomError("missing", "field required"), loc=("arc", "via", c),
                                    input=via) for c in coords if c not in via]
        if issues:
            raise ValidationError.from_exception_data("path", issues)
        return arc

    def path_spec(self) -> PathSpec | None:
        """The stop's path as the library's `PathSpec` (None: none)."""
        if self.path is None:
            return None
        if self.path == "line":
            return PathSpec.line()
        return PathSpec.arc([self.path.arc.via[c] for c in position_coords(Mode(self.mode))])

    @field_validator("pose", mode="before")
    @classmethod
    def _mode_coordinates(cls, value: Any, info: ValidationInfo) -> Any:
        mode = info.data.get("mode")
        if mode is None or not isinstance(value, dict):
            return value  # the mode's own error is reported; `pose` is checked as a mapping
        coords = spec(mode).coords
        extra = [k for k in value if k not in coords]
        if extra:
            raise ValidationError.from_exception_data("pose", [
                InitErrorDetails(
                    type=PydanticCustomError(
                        "unknown_pose_key", "unknown key: mode {mode} poses have {coords}",
                        {"mode": mode, "coords": ", ".join(coords)}),
                    loc=(k,), input=value[k])
                for k in extra])
        model = _POSE_MODELS[mode].model_validate(value)
        return {c: getattr(model, c) for c in coords}

    def values(self) -> tuple[float, float, float]:
        """The pose (3,) in the mode's coordinate order."""
        return tuple(self.pose[c] for c in spec(self.mode).coords)  # type: ignore[return-value]

    def waypoint(self) -> Waypoint:
        return Waypoint(Mode(self.mode), self.values())


class WaypointSpec(StopSpec):
    """A waypoint: a stop (`stop: true`, the default) or passed at speed (`stop: false`, in the
    mode of the stops around it)."""

    stop: Annotated[bool, Field(strict=True)] = True

    def waypoint(self) -> Waypoint:
        return Waypoint(Mode(self.mode), self.values(), stop=self.stop)


class StartSpec(StopSpec):
    """The start: a pose at rest, or the actuators' state `rho` (with `velocity` and
    `acceleration`, per actuator, default 0), whose pose is its DK solution in the working mode;
    `pose` is then a hint that picks one of several solutions (the nearest)."""

    pose: dict[str, Number] | None = None
    rho: tuple[Number, Number, Number] | None = None
    velocity: tuple[Number, Number, Number] = (0.0, 0.0, 0.0)
    acceleration: tuple[Number, Number, Number] = (0.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _pose_or_rho(self) -> "StartSpec":
        if self.pose is None and self.rho is None:
            raise ValidationError.from_exception_data("pose", [InitErrorDetails(
                type=PydanticCustomError("missing", "field required (or give rho, the actuators' positions)"),
                loc=("pose",), input=None)])
        given = self.model_fields_set
        if self.rho is None and ({"velocity", "acceleration"} & given):
            raise ValueError("velocity and acceleration need rho (the actuators' positions)")
        return self


class Scenario(_Model):
    """A validated scenario file. Build with `from_yaml`, `from_text` or `from_data`."""

    name: Annotated[str, Field(strict=True, min_length=1)] | None = None
    robot: RobotSpec = Field(default_factory=RobotSpec)
    working_mode: tuple[Sign, Sign, Sign] = (1, 1, 1)
    limits: LimitsSpec
    margins: MarginsSpec = Field(default_factory=MarginsSpec)
    transitions: TransitionsSpec = Field(default_factory=TransitionsSpec)
    objective: Literal["time", "smooth"] = "time"
    start: StartSpec
    goal: StopSpec
    waypoints: tuple[WaypointSpec, ...] = ()
    pose_bounds: PoseBoundsSpec = Field(default_factory=PoseBoundsSpec)
    velocity_scaling: Scaling = 1.0
    acceleration_scaling: Scaling = 1.0
    output: OutputSpec = Field(default_factory=OutputSpec)
    uncertainty: UncertaintySpec | None = None
    path_tolerance: PathToleranceSpec = Field(default_factory=PathToleranceSpec)

    _source: Path | None = PrivateAttr(default=None)

    SUFFIXES: ClassVar[tuple[str, ...]] = (".yaml", ".yml")

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def from_data(cls, data: Any, source: str | Path | None = None) -> "Scenario":
        """Validate parsed YAML data (a mapping); raises ScenarioError naming each field."""
        if data is None:
            raise ScenarioError([("", "the scenario is empty (expected a mapping with at least "
                                      "limits, start and goal)")], source)
        if not isinstance(data, dict):
            raise ScenarioError([("", f"expected a mapping of scenario keys at the top level, "
                                      f"got {type(data).__name__}")], source)
        try:
            scenario = cls.model_validate(data)
        except ValidationError as exc:
            raise ScenarioError(_issues_from_validation(exc), source) from None
        scenario._source = None if source is None else Path(source)
        scenario._check_domain(source)
        return scenario

    @classmethod
    def from_text(cls, text: str, source: str | Path | None = None) -> "Scenario":
        """Parse and validate YAML text."""
        return cls.from_data(load_yaml(text, source), source)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "Scenario":
        """Read, parse and validate a scenario file; raises ScenarioError (never OSError)."""
        path = Path(path)
        try:
            with path.open("rb") as f:
                info = os.fstat(f.fileno())
                if stat.S_ISREG(info.st_mode) and info.st_size > MAX_FILE_BYTES:
                    raise ScenarioError([("", _too_large(info.st_size))], path)
                raw = f.read(MAX_FILE_BYTES + 1)  # bounded: a device or a pipe may never end
        except OSError as exc:
            raise ScenarioError([("", f"cannot read the file: {exc.strerror or exc}")], path) from None
        if len(raw) > MAX_FILE_BYTES:
            raise ScenarioError([("", _too_large(None))], path)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ScenarioError([("", f"not UTF-8 text ({exc.reason} at byte {exc.start})")], path) from None
        return cls.from_text(text, path)

    def _check_domain(self, source: str | Path | None) -> None:
        """Build the request once so every value the planner's types reject is an input error;
        stops outside the pose bounds, or beyond MAX_REACH_FACTOR x the robot's largest
        dimension (1e308 overflowed in the kinematics), are input errors too."""
        issues = [issue for name, stop in self._named_stops() for issue in self._reach_issues(name, stop)]
        if issues:
            raise ScenarioError(issues, source)
        issues = [issue for name, stop in self._named_stops() for issue in self._bound_issues(name, stop)]
        if issues:
            raise ScenarioError(issues, source)
        issues = self._pass_through_issues()
        if issues:
            raise ScenarioError(issues, source)
        self.to_request(source)

    def _pass_through_issues(self) -> list[Issue]:
        """A pass-through waypoint (stop: false) outside the mode of the stops around it
        (`planner.model.problem.check_pass_through`, the library's rule)."""
        marks = [Waypoint(Mode(w.mode), (0.0, 0.0, 0.0), stop=w.stop) for w in self.waypoints]
        try:
            check_pass_through(Waypoint(Mode(self.start.mode), (0.0, 0.0, 0.0)), tuple(marks),
                               Waypoint(Mode(self.goal.mode), (0.0, 0.0, 0.0)))
        except ValueError as exc:
            field, _, message = str(exc).partition(": ")
            return [(field, message)]
        return []

    def _named_stops(self) -> list[tuple[str, "StopSpec"]]:
        return [("start", self.start), *((f"waypoints[{i}]", w) for i, w in enumerate(self.waypoints)),
                ("goal", self.goal)]

    def _reach_issues(self, name: str, stop: "StopSpec") -> list[Issue]:
        if stop.pose is None:
            return []
        r = self.robot
        reach = MAX_REACH_FACTOR * max(r.d1, r.d2, r.d3, r.d4, r.l)
        return [(f"{name}.pose.{c}", f"{v!r} is beyond any reach of this robot: at most {reach:g} {r.unit} "
                                     f"({MAX_REACH_FACTOR:g} x its largest dimension)")
                for c, v in stop.pose.items() if c != "alpha" and abs(v) > reach]

    def _bound_issues(self, name: str, stop: "StopSpec") -> list[Issue]:
        out: list[Issue] = []
        coords = spec(stop.mode).coords
        for c, (lo, hi) in self.pose_bounds.as_dict().items():
            if stop.pose is None:  # a start given by rho: the planner checks its DK pose
                break
            if c not in coords:  # a coordinate the mode locks at 0
                if not lo <= 0.0 <= hi:
                    out.append((f"{name}.mode", f"mode {stop.mode} holds {c} at 0, outside "
                                                f"pose_bounds.{c} {[lo, hi]}"))
                continue
            value = stop.pose[c]
            inside = _in_arc(value, lo, hi) is not None if c == "alpha" else lo <= value <= hi
            if not inside:
                out.append((f"{name}.pose.{c}", f"{value!r} is outside pose_bounds.{c} {[lo, hi]}"))
        return out

    def _waypoint(self, stop: "StopSpec") -> Waypoint:
        """The stop as a Waypoint; with an alpha bound, alpha is taken in the bound's range."""
        bound = self.pose_bounds.alpha
        pose = dict(stop.pose)
        if bound is not None and "alpha" in pose:
            inside = _in_arc(pose["alpha"], *bound)
            if inside is not None:
                pose["alpha"] = inside
        return Waypoint(Mode(stop.mode), [pose[c] for c in spec(stop.mode).coords],
                        stop=getattr(stop, "stop", True), path=stop.path_spec())

    def _start(self, robot: Robot) -> Waypoint:
        """The start: a Waypoint, or an ActuatorStart when rho is given (pose: the hint)."""
        st = self.start
        if st.rho is None:
            return self._waypoint(st)
        if st.path is not None:
            raise ValueError("start.path: the start has no stop before it to follow a path from")
        hint = None if st.pose is None else self._waypoint(st).pose
        return ActuatorStart.from_rho(robot, Mode(st.mode), st.rho, self.working_mode, st.velocity,
                                      st.acceleration, hint=hint, name="start")

    # -- derived values ---------------------------------------------------------------------
    def check_rows(self, duration: float) -> int:
        """The rows of this scenario's trajectory for a motion of `duration` s (Plan.duration)
        at output.dt; raises OutputTooLongError naming output.dt above MAX_ROWS (`check_rows`)."""
        return check_rows(duration, self.output.dt, self._source)

    @property
    def source(self) -> Path | None:
        """The file the scenario was read from, if any."""
        return self._source

    @property
    def stem(self) -> str:
        """Base name for output files: the source file's stem, else the name, else 'scenario'."""
        if self._source is not None:
            return self._source.stem
        return self.name or "scenario"

    @property
    def display_name(self) -> str:
        return self.name or self.stem

    def to_robot(self) -> Robot:
        r = self.robot
        return Robot(r.d1, r.d2, r.d3, r.d4, r.l)

    def to_limits(self) -> Limits:
        """The limits the motion keeps: max_velocity x velocity_scaling, max_acceleration x
        acceleration_scaling (MoveIt's convention), max_jerk and the stroke as given."""
        lim = self.limits
        stroke = None if lim.stroke is None else (lim.stroke[0] if len(lim.stroke) == 1 else lim.stroke)
        return Limits([v * self.velocity_scaling for v in lim.max_velocity],
                      [a * self.acceleration_scaling for a in lim.max_acceleration],
                      lim.max_jerk, stroke)

    def to_margins(self) -> Margins:
        return Margins({Mode(k): v for k, v in self.margins.det_a.items()},
                       {Mode(k): v for k, v in self.margins.det_b.items()}, robot=self.to_robot())

    def to_request(self, source: str | Path | None = None) -> tuple[Robot, PlanRequest]:
        """The robot and the planning problem; a value out of domain raises ScenarioError."""
        source = self._source if source is None else source
        section = "robot"
        try:
            robot = self.to_robot()
            section = "limits"
            limits = self.to_limits()
            section = "margins"
            margins = self.to_margins()
            section = "transitions"
            transitions = Transitions(self.transitions.policy, self.transitions.dwell)
            section = "uncertainty"
            uncertainty = (None if self.uncertainty is None
                           else self.uncertainty.to_uncertainty().check(robot.geometry))
            section = ""
            request = PlanRequest(
                start=self._start(robot), goal=self._waypoint(self.goal), limits=limits,
                waypoints=tuple(self._waypoint(w) for w in self.waypoints),
                working_mode=self.working_mode, margins=margins, transitions=transitions,
                objective=self.objective, pose_bounds=self.pose_bounds.as_dict() or None,
                uncertainty=uncertainty,
                path_tolerance=PathTolerance(self.path_tolerance.position, self.path_tolerance.angle))
        except ValueError as exc:
            raise ScenarioError([_issue_from_value_error(section, str(exc))], source) from None
        except (ArithmeticError, NotImplementedError) as exc:
            # The kinematics models of the robot are first built for the default margins: an
            # overflow (robot.l: 1e308) or a degenerate geometry there is the robot's dimensions'.
            field = "robot" if section in ("robot", "margins") else section
            raise ScenarioError([(field, f"no kinematics model for these values ({type(exc).__name__}: "
                                         f"{str(exc)[:100]})")], source) from None
        return robot, request


def _in_arc(alpha: float, lo: float, hi: float) -> float | None:
    """alpha (rad) moved by a multiple of 2 pi into [lo, hi], or None if it is not in that arc."""
    inside = lo + math.fmod(alpha - lo, 2 * math.pi)
    if inside < lo:
        inside += 2 * math.pi
    return inside if inside <= hi else None


def _issue_from_value_error(section: str, message: str) -> Issue:
    """'d1: must be positive' raised while building `section` -> ('robot.d1', 'must be positive')."""
    field, sep, rest = message.partition(": ")
    if sep and re.fullmatch(r"[A-Za-z_][\w.]*", field):
        if section and not field.startswith(section + "."):
            field = f"{section}.{field}"
        return field, rest
    return section, message

