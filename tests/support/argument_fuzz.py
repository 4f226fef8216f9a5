"""A seeded fuzz of the public API's arguments (tests/planner/model/test_problem_inputs.py).

Each target is a callable with valid arguments; every argument is replaced in turn by each value
of JUNK (and by random variants of its valid value: a NaN, an inf, a huge or a negative entry,
one entry too many or too few), then by random pairs of replacements. A call may succeed or
raise ValueError or a PlanningError; any other exception is a leak. A value the argument's rules
reject (`Target.invalid`) that the call accepts is a leak too. In the style of Ruckig's
randomized tests: a seed, a count, and every failing call printed so it can be replayed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from planner.errors import PlanningError


class _Opaque:
    def __repr__(self) -> str:
        return "object()"


JUNK: dict[str, Any] = {
    "None": None, "str": "x", "numeric str": "0.5", "empty dict": {}, "dict": {"x": 1}, "empty list": [],
    "list of 2": [0.1, 0.2], "list of 4": [0.1, 0.2, 0.3, 0.4], "nan": math.nan, "inf": math.inf,
    "-inf": -math.inf, "negative": -1.0, "zero": 0, "zero float": 0.0, "huge": 1e300,
    "huge int": 10 ** 400, "true": True, "false": False, "object": _Opaque(), "list of str": ["a", "b", "c"],
    "nested": [[1.0, 2.0, 3.0]] * 3, "complex": 1 + 2j,
}
"""Values tried for every argument, by name."""


@dataclass
class Target:
    """`call(**kwargs)`; `valid`: argument -> a valid value; `accepts`: argument -> names of
    JUNK that are valid for it (everything else in JUNK must be rejected); `extra_invalid`:
    argument -> further values its rules reject."""

    name: str
    call: Callable[..., Any]
    valid: dict[str, Any]
    accepts: dict[str, set[str]] = field(default_factory=dict)
    extra_invalid: dict[str, list[Any]] = field(default_factory=dict)
    lenient: set[str] = field(default_factory=set)
    """Arguments whose JUNK values are only checked for the exception type (any truthy value is
    fine for a flag, say), not for rejection."""


@dataclass
class Outcome:
    calls: int = 0
    leaks: list[str] = field(default_factory=list)


def _variants(value: Any, rng: np.random.Generator) -> list[Any]:
    """Random corruptions of a valid numeric value (scalar or array)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return []
    if arr.size == 0 or arr.dtype == object:
        return []
    out = []
    for bad in (math.nan, math.inf, -math.inf):
        a = arr.copy().reshape(-1)
        a[rng.integers(a.size)] = bad
        out.append(a.reshape(arr.shape).tolist() if arr.ndim else float(a[0]))
    if arr.ndim == 1:
        out.append(arr.tolist() + [float(rng.normal())])
        out.append(arr.tolist()[:-1])
    return out


def _describe(target: Target, kwargs: dict[str, Any]) -> str:
    args = ", ".join(f"{k}={_short(v)}" for k, v in kwargs.items())
    return f"{target.name}({args})"


def _short(v: Any) -> str:
    text = repr(v) if not isinstance(v, int) or abs(v) < 10 ** 30 else "10**400"
    return text if len(text) <= 60 else text[:57] + "..."


def _one(target: Target, kwargs: dict[str, Any], must_reject: bool, out: Outcome) -> None:
    out.calls += 1
    try:
        target.call(**kwargs)
    except (ValueError, PlanningError):
        return
    except Exception as exc:  # noqa: BLE001 - a leak is what we are looking for
        out.leaks.append(f"{_describe(target, kwargs)} -> {type(exc).__name__}: {str(exc)[:120]}")
        return
    if must_reject:
        out.leaks.append(f"{_describe(target, kwargs)} -> accepted")


def fuzz(targets: list[Target], seed: int = 24, pairs: int = 10) -> Outcome:
    """Every argument of every target with every JUNK value and the random variants of its valid
    value, then `pairs` random pairs of replacements per target."""
    rng = np.random.default_rng(seed)
    out = Outcome()
    for target in targets:
        choices: list[tuple[str, Any, bool]] = []
        for arg, valid in target.valid.items():
            ok = target.accepts.get(arg, set())
            lenient = arg in target.lenient
            for name, value in JUNK.items():
                choices.append((arg, value, name not in ok and not lenient))
            for value in _variants(valid, rng):
                choices.append((arg, value, not lenient))
            for value in target.extra_invalid.get(arg, []):
                choices.append((arg, value, True))
        for arg, value, reject in choices:
            _one(target, {**target.valid, arg: value}, reject, out)
        for _ in range(pairs):
            i, j = rng.choice(len(choices), size=2, replace=False)
            (a1, v1, r1), (a2, v2, r2) = choices[i], choices[j]
            if a1 == a2:
                continue
            _one(target, {**target.valid, a1: v1, a2: v2}, r1 or r2, out)
    return out
