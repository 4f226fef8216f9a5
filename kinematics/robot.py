"""`Robot`: the public face of the kinematics package.

Poses and joint vectors are numpy arrays of shape (..., 3): a mode pose in the mode's own
coordinate order (mode 1: x, y, z; modes 2, 3: x, y, alpha; mode 4: y, z, alpha; lengths in
the robot's unit, alpha in rad) and rho = (rho1, rho2, rho3). Leading dimensions are batches.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ._deferred import casadi as ca  # only for an annotation: imported where a Function is built
from . import dk as _dk
from . import kernels as _kernels
from . import transitions as _tr
from .errors import UnreachableError
from .geometry import Geometry
from .modes import FULL_COORDS, Mode, as_mode, as_working_mode, spec
from .symbolic import ModeModel, build_mode_model


_FULL_INDEX: dict[int, list[int]] = {m: list(spec(m).index) for m in Mode}
"""Per mode, where its pose coordinates sit in the full pose (`Robot.to_full`)."""


def _batch(name: str, value, allow_nan: bool = False) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name}: expected an array of shape (..., 3), got shape {arr.shape}")
    if not allow_nan and not np.isfinite(arr).all():
        raise ValueError(f"{name}: contains NaN or infinite values")
    return arr


class Robot:
    """The 3-PRPiR robot of given dimensions (the paper's by default)."""

    def __init__(self, d1: float = 0.5, d2: float = 1.0, d3: float = 0.1, d4: float = 0.1,
                 l: float = 1.0, *, geometry: Geometry | None = None):
        self.geometry = geometry if geometry is not None else Geometry(d1, d2, d3, d4, l)
        self._models: dict[int, ModeModel] = {}  # `model`'s, by mode number (a lookup per evaluation)

    def __getstate__(self) -> dict:
        return {"geometry": self.geometry}  # the models are derived (or read from the cache) again

    def __setstate__(self, state: dict) -> None:
        self.geometry = state["geometry"]
        self._models = {}

    def __repr__(self) -> str:
        g = self.geometry
        return f"Robot(d1={g.d1}, d2={g.d2}, d3={g.d3}, d4={g.d4}, l={g.l})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Robot) and other.geometry == self.geometry

    def __hash__(self) -> int:
        return hash(self.geometry)

    # -- symbolic access --------------------------------------------------------------------
    def model(self, mode: int | Mode) -> ModeModel:
        """The derived model of a mode (CasADi Functions in `.functions`, numpy in `.numpy`)."""
        if type(mode) is int or type(mode) is Mode:  # noqa: E721 (bool, 2.0 and the like: as_mode's rules)
            found = self._models.get(mode)
            if found is None:
                found = self._models[mode] = build_mode_model(self.geometry, as_mode(mode))
            return found
        return build_mode_model(self.geometry, as_mode(mode))

    def casadi(self, mode: int | Mode) -> dict[str, ca.Function]:
        """CasADi Functions of a mode: F(X, rho), jacobians(X, rho) -> (A, B), det_a, det_b,
        det_a_factors, det_b_factors, points, ik(X, sigma), ik_discriminant(X), dk_circles,
        dk_trig. They accept SX or MX arguments, for use inside other optimisation problems."""
        return dict(self.model(mode).functions)

    def _eval(self, mode, name: str, pose, rho) -> tuple[np.ndarray, ...]:
        return self.model(mode).numpy[name](_batch("pose", pose), _batch("rho", rho))

    # -- constraints, Jacobians, singularities ----------------------------------------------
    def constraints(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """F_i = ||B_i - C_i||^2 - l^2, shape (..., 3); zero on the robot's configurations."""
        return self._eval(mode, "F", pose, rho)[0]

    def jacobians(self, mode: int | Mode, pose, rho) -> tuple[np.ndarray, np.ndarray]:
        """A = dF/dX and B = dF/drho, each (..., 3, 3)."""
        A, B = self._eval(mode, "jacobians", pose, rho)
        return A, B

    def det_a(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """det A (parallel singularity where 0), shape (...)."""
        return self._eval(mode, "det_a", pose, rho)[0]

    def det_b(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """det B (serial singularity where 0), shape (...)."""
        return self._eval(mode, "det_b", pose, rho)[0]

    def det_a_factors(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """Factors of det A, shape (..., k): k = 1 in mode 1, 2 in modes 2-4. Their product is
        det A; their signs label the aspect."""
        out = self._eval(mode, "det_a_factors", pose, rho)[0]
        # A single factor comes back without its trailing axis: restore (..., 1).
        return out[..., None] if self.model(mode).n_det_a_factors == 1 else out

    def det_b_factors(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """Factors B_ii = 2 (rho_i - C_i,y) of det B, shape (..., 3)."""
        return self._eval(mode, "det_b_factors", pose, rho)[0]

    def aspect_signs(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """Signs (+1/-1, 0 on a singularity) of each det A factor, shape (..., k)."""
        return np.sign(self.det_a_factors(mode, pose, rho)).astype(int)

    def working_mode(self, mode: int | Mode, pose, rho) -> np.ndarray:
        """sigma_i = sign(rho_i - C_i,y) = sign(B_ii), shape (..., 3); 0 on a serial singularity."""
        return np.sign(self.det_b_factors(mode, pose, rho)).astype(int)

    def margins(self, mode: int | Mode, pose, rho) -> tuple[np.ndarray, np.ndarray]:
        """(|det A|, |det B|), each shape (...): the planner keeps them above its margins."""
        return np.abs(self.det_a(mode, pose, rho)), np.abs(self.det_b(mode, pose, rho))

    def points(self, mode: int | Mode, pose, rho) -> tuple[np.ndarray, np.ndarray]:
        """Base points B_i and platform points C_i, each (..., 3, 3) (rows are legs)."""
        B, C = self._eval(mode, "points", pose, rho)
        return B, C

    # -- interval enclosures ------------------------------------------------------------------
    def interval(self, mode: int | Mode, name: str):
        """Interval evaluator of the Function `name` (F, jacobians, det_a, det_b, det_a_factors,
        det_b_factors, points) of a mode: a callable (X_lo, X_hi, rho_lo, rho_hi) -> list of
        (lo, hi), one per output, shaped like the point evaluation (A and B (..., 3, 3);
        det_a_factors always (..., k)). Inputs are boxes, arrays (..., 3); every output interval
        encloses the exact value over the box (outward rounding: kinematics.interval)."""
        model = self.model(mode)
        fun = _kernels.model_interval(model, name)
        single = name == "det_a_factors" and model.n_det_a_factors == 1

        def evaluate(X_lo, X_hi, rho_lo, rho_hi) -> list[tuple[np.ndarray, np.ndarray]]:
            out = fun(_batch("X_lo", X_lo), _batch("X_hi", X_hi),
                      _batch("rho_lo", rho_lo), _batch("rho_hi", rho_hi))
            return [(lo[..., None], hi[..., None]) for lo, hi in out] if single else out

        return evaluate

    def interval_at(self, mode: int | Mode, name: str, pose, rho) -> list[tuple[np.ndarray, np.ndarray]]:
        """Rigorous enclosures of `name` at points pose, rho (..., 3): the exact real value of
        the Function at these doubles lies in each (lo, hi) (unlike the rounded point value)."""
        pose = _batch("pose", pose)
        rho = _batch("rho", rho)
        return self.interval(mode, name)(pose, pose, rho, rho)

    # -- inverse kinematics -------------------------------------------------------------------
    def ik(self, mode: int | Mode, pose, working_mode: Sequence[int] = (1, 1, 1), *,
           strict: bool = False) -> np.ndarray:
        """Actuator positions rho (..., 3) of poses (..., 3) in a working mode (three +-1).

        Unreachable poses give NaN rows; with strict=True they raise UnreachableError naming
        the first leg that cannot reach (and the batch index)."""
        model = self.model(mode)
        sigma = as_working_mode(working_mode)
        pose = _batch("pose", pose)
        with np.errstate(invalid="ignore"):
            rho = model.numpy["ik"](pose, sigma)[0]
        bad = ~np.isfinite(rho)
        if strict and bad.any():
            disc = model.numpy["ik_discriminant"](pose)[0]
            where = np.argwhere(bad)[0]
            leg = int(where[-1]) + 1
            at = f" at batch index {tuple(int(i) for i in where[:-1])}" if pose.ndim > 1 else ""
            raise UnreachableError(
                f"pose {np.round(pose[tuple(where[:-1])], 6).tolist()} is out of reach of leg "
                f"{leg} in mode {int(as_mode(mode))}{at} (IK discriminant "
                f"{float(disc[tuple(where)]):.3g} < 0)",
                leg=leg,
                discriminant=float(disc[tuple(where)]),
            )
        rho[bad.any(axis=-1)] = np.nan
        return rho

    # -- direct kinematics --------------------------------------------------------------------
    def dk(self, mode: int | Mode, rho) -> np.ndarray:
        """Every real DK solution: (..., K, 3) with K = 2 (mode 1) or 4 (modes 2-4); rows
        beyond the number of solutions are NaN. alpha in [-pi, pi).

        Double roots are returned twice: where two solutions merge (a tangency of the legs'
        spheres or circles, or of the angle equation; the robot is then in a parallel
        singularity, det A = 0), both rows hold the same pose (up to ~1e-8 l, the square root
        of rounding), and `dk_count` counts it with multiplicity (2 for the merged pair)."""
        return _dk.solve_all(self.model(mode), _batch("rho", rho))

    def dk_count(self, mode: int | Mode, rho) -> np.ndarray:
        """Number of real DK solutions (0, 2 or 4), shape (...), double roots counted twice."""
        return np.isfinite(self.dk(mode, rho)).all(axis=-1).sum(axis=-1)

    def dk_nearest(self, mode: int | Mode, rho, working_mode: Sequence[int], reference) -> np.ndarray:
        """The DK solution in `working_mode` nearest to `reference` (..., 3); alpha is given
        unwrapped next to the reference's alpha. NaN rows where no solution is in that mode."""
        model = self.model(mode)
        rho = _batch("rho", rho)
        sols = _dk.solve_all(model, rho)
        return _dk.select_nearest(model, sols, rho, as_working_mode(working_mode),
                                  _batch("reference", reference))

    # -- poses and transitions -------------------------------------------------------------------
    @staticmethod
    def to_full(mode: int | Mode, pose) -> np.ndarray:
        """Full pose (..., 4) = (x, y, z, alpha) of a mode pose; locked coordinates are 0."""
        pose = _batch("pose", pose)
        index = _FULL_INDEX.get(mode) if type(mode) is int or type(mode) is Mode else None  # noqa: E721
        if index is None:  # as_mode's checks (and its error) on anything else
            return _tr.to_full(mode, pose)
        full = np.zeros(pose.shape[:-1] + (len(FULL_COORDS),))
        full[..., index] = pose  # what transitions.to_full does, without deriving the index each time
        return full

    @staticmethod
    def from_full(mode: int | Mode, full_pose, tol: float = 1e-9) -> np.ndarray:
        """Mode pose of a full pose; raises if a coordinate the mode locks is not 0."""
        return _tr.from_full(mode, full_pose, tol)

    @staticmethod
    def home_pose(mode: int | Mode, y: float = 0.0) -> np.ndarray:
        """The home pose (x = z = alpha = 0) at height y, in `mode`'s coordinates."""
        return _tr.home_pose(mode, y)

    @staticmethod
    def switch_pose(from_mode: int | Mode, to_mode: int | Mode, pose, tol: float = 1e-9) -> np.ndarray:
        """`pose` of `from_mode` in `to_mode`'s coordinates (must be on their manifold)."""
        return _tr.switch_pose(from_mode, to_mode, _batch("pose", pose), tol)
