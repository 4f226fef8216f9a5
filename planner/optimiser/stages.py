"""The chain NLP in stage order, for CasADi's fatrop (a structure-exploiting interior point).

fatrop solves optimal-control-shaped NLPs: variables [x_0, u_0, x_1, u_1, ..., x_M] and, stage
by stage, first the gap-closing rows x_{k+1} - f(x_k, u_k) (coefficient exactly +1 on x_{k+1}),
then the stage's own rows, which depend on x_k and u_k only. Its linear algebra is then a
Riccati recursion, linear in the number of stages. `nlpsol('fatrop', structure_detection='auto')`
reads the stages off the Jacobian's sparsity.

The chain NLP (`planner.optimiser.nlp`) becomes such a problem without changing its optimum:

- per knot k of segment s the state is x = (rho, v/vmax, a/amax, T_k, p_k) and the control
  u = (j/jmax, X_k): the duration T couples every interval, so each stage carries a copy with
  T_{k+1} = T_k; p_{k+1} = alpha_k carries the angle to the next stage, where the alpha step
  alpha_{k+1} - alpha_k is a row. With the pose a control, F(X_k, rho_k) = 0 and the margins
  are rows on the stage's controls, which the Riccati recursion eliminates cheaply (as state
  rows they cost about twice as much per iteration);
- the last knot of a segment that is not the last one takes the next segment's first state
  as controls (rho as an increment, so that the first gap-closing row depends on a state) and
  the switch node's free coordinates q; the next stage carries q as a state, so each of the
  node's two rows sits on one stage; a pass-through node's continuity rows (v, a of the next
  segment's first knot = this one's last) sit on this stage, the next state read as these
  controls;
- every row that is not a gap-closing row is the chain's own row (the same SX expression),
  with T replaced by the stage's copy and the previous alpha or q by their carried states, so
  margins, signs and stops are the same constraints; the gap-closing rows for rho, v and a are
  the chain's dynamics rows divided by 1, vmax and amax.

Solutions map both ways (`to_stage`, `to_chain`), multipliers included, so that an IPOPT warm
start can follow a fatrop solve.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from planner.model.motion import NodeKind
from planner.optimiser.nlp import ChainProblem, LazyCache, locked_call

FATROP_OPTIONS = {
    "print_time": False,
    "record_time": True,
    "structure_detection": "auto",
    "expand": True,
    "fatrop": {"print_level": 0, "mu_init": 1e-3, "max_iter": 75, "tol": 1e-9,
               "constr_viol_tol": 1e-10},
}
"""nlpsol options; fatrop's own under 'fatrop'. The iteration cap is about twice what fatrop
needs where it converges (15-40 iterations at 40-80 knots); where it stagnates (one benchmark
problem at 160 knots, not converged after 500), IPOPT takes over after that many."""


MAX_SOLVERS = 8
"""fatrop instances kept per stage problem (one per iteration cap and bound pattern in use)."""


def bound_pattern(args: dict) -> bytes:
    """Which bounds of the nlpsol inputs `args` (lbx, ubx, lbg, ubg) are infinite and which
    variables and rows are fixed (lb == ub), as bytes.

    A fatrop instance keeps data between solves that a later solve reads where its bounds are
    finite and the earlier one's were not: the same problem took 33 iterations on a fresh
    instance and 37, ending 4e-7 s elsewhere, after another problem of the same structure with
    other bounds finite. A solve on
    an instance that only ever saw this pattern is the fresh solve, so that a plan's result does
    not depend on what the process (or another thread) solved before."""
    parts = []
    for lo, hi in (("lbx", "ubx"), ("lbg", "ubg")):
        lb = np.asarray(args.get(lo, -np.inf), float).ravel()
        ub = np.asarray(args.get(hi, np.inf), float).ravel()
        parts += [np.isinf(lb), np.isinf(ub), lb == ub]
    return b"".join(np.packbits(q).tobytes() + len(q).to_bytes(4, "little") for q in parts)


@dataclass(frozen=True, eq=False)
class StageProblem:
    """A `ChainProblem` in stage order (module docstring), one variant per stroke / no stroke.

    Maps: x_stage = x_chain[plus] - x_chain[minus] (minus < 0: nothing subtracted);
    x_chain = x_stage[home]; row r of g is the chain's row src[r] / (p[scale[r]] if
    scale[r] >= 0 else 1), or a new row (src[r] < 0); owner[n]: the chain variable that stage
    variable n is (itself, or a copy of T or q; -1 for p, increments and next-state copies)."""

    chain: ChainProblem
    stroke: bool
    x: ca.SX
    g: ca.SX
    f: ca.SX
    equality: list[bool]
    plus: np.ndarray
    minus: np.ndarray
    home: np.ndarray
    owner: np.ndarray
    bounded: np.ndarray  # stage variables that take the chain variable's bounds
    src: np.ndarray
    scale: np.ndarray
    # (iteration cap, bound pattern) -> (nlpsol, the lock of its calls), built lazily
    # (immutable otherwise); at most MAX_SOLVERS of them, the oldest dropped first
    cache: LazyCache = field(default_factory=lambda: LazyCache(MAX_SOLVERS), init=False, repr=False,
                             compare=False)

    def _entry(self, max_iter: int | None, pattern: bytes = b"") -> tuple[ca.Function, threading.Lock]:
        def make():
            opts = dict(FATROP_OPTIONS, equality=self.equality)
            if max_iter is not None:
                opts["fatrop"] = dict(opts["fatrop"], max_iter=int(max_iter))
            nlp = {"x": self.x, "p": self.chain.p.vector(), "f": self.f, "g": self.g}
            name = f"mmpr_fatrop_{'_'.join(str(int(m)) for m in self.chain.signature.modes)}"
            return ca.nlpsol(name, "fatrop", nlp, opts), threading.Lock()

        return self.cache.get((max_iter, pattern), make)

    def solver(self, max_iter: int | None = None, pattern: bytes = b"") -> ca.Function:
        """fatrop for this problem (FATROP_OPTIONS; `max_iter` replaces their iteration cap),
        built once per cap and bound pattern (`bound_pattern`); call it through `call`."""
        return self._entry(max_iter, pattern)[0]

    def call(self, max_iter: int | None = None, **args) -> tuple[dict, dict]:
        """(outputs, stats) of fatrop on the nlpsol inputs `args`: the solver of `max_iter` and
        of the bounds' pattern (`bound_pattern`), under that solver's lock
        (`planner.optimiser.nlp.locked_call`): one fatrop instance is not safe from several
        threads at once; different instances are."""
        function, lock = self._entry(max_iter, bound_pattern(args))
        return locked_call(function, lock, **args)

    def to_stage(self, x_chain: np.ndarray) -> np.ndarray:
        x = x_chain[self.plus]
        sub = self.minus >= 0
        x[sub] -= x_chain[self.minus[sub]]
        return x

    def to_chain(self, x_stage: np.ndarray) -> np.ndarray:
        return x_stage[self.home]

    def bounds(self, lbx: np.ndarray, ubx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo = np.full(len(self.plus), -np.inf)
        hi = np.full(len(self.plus), np.inf)
        lo[self.bounded], hi[self.bounded] = lbx[self.plus[self.bounded]], ubx[self.plus[self.bounded]]
        return lo, hi

    def row_scale(self, p: np.ndarray) -> np.ndarray:
        return np.where(self.scale >= 0, p[np.maximum(self.scale, 0)], 1.0)

    def g_bounds(self, lbg: np.ndarray, ubg: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the stage rows from the chain's (new rows are equalities = 0)."""
        lo, hi = np.zeros(len(self.src)), np.zeros(len(self.src))
        mapped = self.src >= 0
        c = self.row_scale(p)[mapped]  # positive: limits
        lo[mapped], hi[mapped] = lbg[self.src[mapped]] / c, ubg[self.src[mapped]] / c
        return lo, hi

    def duals_to_chain(self, lam_g: np.ndarray, lam_x: np.ndarray, p: np.ndarray,
                       n_g: int, n_x: int) -> tuple[np.ndarray, np.ndarray]:
        """The chain's multipliers (rows n_g, variables n_x) from the stage problem's: a row
        divided by c has its multiplier times c; the T copies' bound multipliers add up."""
        out_g = np.zeros(n_g)
        mapped = self.src >= 0
        out_g[self.src[mapped]] = lam_g[mapped] / self.row_scale(p)[mapped]
        out_x = np.zeros(n_x)
        own = self.owner >= 0
        np.add.at(out_x, self.owner[own], lam_x[own])
        return out_g, out_x


def build_stages(chain: ChainProblem, *, stroke: bool) -> StageProblem:
    """The stage-ordered form of a built chain problem (without user constraints or costs);
    `stroke`: keep the rho_mid rows (else they are dropped, as their bounds are infinite)."""
    if chain.customised:
        raise ValueError("a chain problem with added constraints or costs has no stage form")
    b = _Builder(chain, stroke)
    for s in range(len(chain.segments)):
        b.segment(s)
    return b.result()


class _Builder:
    """Accumulates stage variables and rows in order (see `build_stages`)."""

    def __init__(self, chain: ChainProblem, stroke: bool):
        self.chain, self.stroke = chain, stroke
        self.xs, self.ps = chain.x.slices, chain.p.slices
        self.xv, self.pv = chain.x.vector(), chain.p.vector()
        self.xl = ca.vertsplit(self.xv)  # scalar symbols: list indexing is much cheaper than SX's
        self.G = ca.vertcat(*chain.g)
        self.G_rows = ca.vertsplit(self.G)
        self.pending: list[int] = []
        self.gs = chain.g_slices
        self.mid_rows = np.zeros(len(self.G_rows), bool)
        for name, sl in self.gs.items():
            if name.endswith("rho_mid"):
                self.mid_rows[sl] = True
        self.syms: list[ca.SX] = []
        self.plus: list[int] = []
        self.minus: list[int] = []
        self.owner: list[int] = []
        self.bounded: list[bool] = []
        self.home = np.full(chain.x.size, -1)
        self.rows: list[ca.SX] = []
        self.src: list[int] = []
        self.scale: list[int] = []
        self.equality: list[bool] = []
        self.f = ca.SX(0.0)
        self.q = _switch_slices(chain)
        self._q_next: list[tuple[int, ca.SX, ca.SX]] = []

    # -- variables -------------------------------------------------------------------------
    def idx(self, name: str, k: int = 0, i: int = 0) -> int:
        """Chain index of element i of knot k of a segment variable (vec of (3, N+1) or (3, N))."""
        return self.xs[name].start + 3 * k + i

    def sym(self, name: str, k: int = 0) -> list[ca.SX]:
        return [self.xl[self.idx(name, k, i)] for i in range(3)]

    def var(self, sym: ca.SX, plus: int, minus: int = -1, own: bool = False, home: bool = False) -> None:
        """A stage variable equal to x_chain[plus] - x_chain[minus]; `own`: it is that chain
        variable (or a copy of it) and takes its bounds; `home`: the chain variable is read here."""
        self.syms.append(sym)
        self.plus.append(plus)
        self.minus.append(minus)
        self.owner.append(plus if own else -1)
        self.bounded.append(own)
        if home:
            self.home[plus] = len(self.syms) - 1

    def chain_vars(self, name: str, k: int) -> list[ca.SX]:
        for i in range(3):
            self.var(self.xl[self.idx(name, k, i)], self.idx(name, k, i), own=True, home=True)
        return self.sym(name, k)

    # -- rows ------------------------------------------------------------------------------
    def gap(self, expr: ca.SX, src: int = -1, scale: int = -1) -> None:
        self.rows.append(expr)
        self.src.append(src)
        self.scale.append(scale)
        self.equality.append(True)

    def path(self, name: str, k: int, width: int) -> None:
        """Queue the chain's rows of knot (or interval) k of block `name` (vec of a (width, n)
        matrix) for this stage (see `flush`)."""
        if name not in self.gs:
            return
        start = self.gs[name].start + width * k
        self.pending += [r for r in range(start, start + width) if self.stroke or not self.mid_rows[r]]

    def flush(self, subs: list[tuple[ca.SX, ca.SX]]) -> None:
        """Append the queued rows with the stage's substitutions (old symbol, new expression),
        in one call: a symbol replaced here appears in no other row of the stage."""
        if not self.pending:
            return
        exprs = ca.vertcat(*[self.G_rows[r] for r in self.pending])
        if subs:
            exprs = ca.substitute([exprs], [ca.vertcat(*[o for o, _ in subs])],
                                  [ca.vertcat(*[n for _, n in subs])])[0]
        self.rows += ca.vertsplit(exprs)
        self.src += self.pending
        self.scale += [-1] * len(self.pending)
        # Only gap-closing rows are flagged: the flag guides the structure detection alone
        # (fatrop reads equalities off lbg == ubg), and an equality on the last stage's
        # controls would be taken for the start of another stage.
        self.equality += [False] * len(self.pending)
        self.pending = []

    # -- stages ----------------------------------------------------------------------------
    def segment(self, s: int) -> None:
        chain = self.chain
        seg = chain.segments[s]
        key, N = seg.key, seg.N
        model = chain.robot.model(seg.mode)
        ai = model.spec.angle_index
        t_idx = self.xs[key + "T"].start
        T_chain = self.xl[t_idx]
        T = [T_chain] + [ca.SX.sym(f"{key}T_{k}") for k in range(1, N + 1)]
        # p_k: alpha of the knot before (a state), so that the alpha step is a row of stage k.
        p = [None] + [ca.SX.sym(f"{key}p_{k}") for k in range(1, N + 1)] if ai is not None else None
        vmax, amax, jmax = (self.pv[self.ps[n]] for n in ("vmax", "amax", "jmax"))
        weight = self.pv[self.ps["weight"]][0]
        self.f = self.f + T_chain
        last_seg = s + 1 == len(chain.segments)
        # The gap-closing rows of rho, v, a: the chain's dynamics rows divided by 1, vmax, amax
        # (so that the next state has coefficient 1), with T_k; built for all k at once.
        mat = {n: ca.reshape(self.xv[self.xs[key + n]], 3, -1) for n in ("rho", "v", "a", "j")}
        H = ca.repmat(ca.horzcat(*T[:-1]) / N, 3, 1)
        V = mat["v"][:, :-1] * ca.repmat(vmax, 1, N)
        A = mat["a"][:, :-1] * ca.repmat(amax, 1, N)
        J = mat["j"] * ca.repmat(jmax, 1, N)
        rows = {"rho_dyn": mat["rho"][:, 1:] - (mat["rho"][:, :-1] + H * V + H**2 / 2 * A + H**3 / 6 * J),
                "v_dyn": mat["v"][:, 1:] - (mat["v"][:, :-1] + (H * A + H**2 / 2 * J) / ca.repmat(vmax, 1, N)),
                "a_dyn": mat["a"][:, 1:] - (mat["a"][:, :-1] + H * J / ca.repmat(amax, 1, N))}
        dyn = {n: [ca.vertsplit(c) for c in ca.horzsplit(r)] for n, r in rows.items()}
        self.f = self.f + weight * ca.dot(H[0, :], ca.sum1(mat["j"] ** 2)) / 3.0
        for k in range(N + 1):
            # State: rho, v, a, T_k, then p_k (k >= 1) or the switch's free coordinates (k = 0).
            rho = self.chain_vars(key + "rho", k)
            self.chain_vars(key + "v", k)
            self.chain_vars(key + "a", k)
            self.var(T[k], t_idx, own=True, home=(k == 0))
            subs = [(T_chain, T[k])] if k > 0 else []
            if p is not None and k > 0:
                self.var(p[k], self.idx(key + "X", k - 1, ai))
            q_subs = self.switch_state(s) if k == 0 and s > 0 else []
            # Controls: jerk (k < N), pose X_k, and at a segment's end the next one's first state.
            if k < N:
                self.chain_vars(key + "j", k)
            X = self.chain_vars(key + "X", k)
            if k < N:
                for name, par in (("rho_dyn", None), ("v_dyn", "vmax"), ("a_dyn", "amax")):
                    start = self.gs[key + name].start + 3 * k
                    for i in range(3):
                        self.gap(dyn[name][k][i], start + i, -1 if par is None else self.ps[par].start + i)
                self.gap(T[k + 1] - T[k])
                if p is not None:
                    self.gap(p[k + 1] - X[ai])
            elif not last_seg:
                subs += self.boundary(s, rho)
            if k < N:
                self.path(key + "rho_mid", k, 3)
            if p is not None and k > 0:
                prev = self.xl[self.idx(key + "X", k - 1, ai)]
                self.path(key + "angle_step", k - 1, 1)
                subs.append((prev, p[k]))
            for name, width in (("F", 3), ("det_a", 1), ("det_a_factors", model.n_det_a_factors),
                                ("det_b_factors", 3), ("det_b", 1)):
                self.path(key + name, k, width)
            if k == 0:
                self.path(f"node{s}_after", 0, 3)
                subs += q_subs
            if k == N:
                self.path(f"node{s + 1}_before", 0, 3)
                self.path(f"node{s + 1}_pass", 0, 6)  # a pass-through node: v, a continuous
            self.flush(subs)

    def boundary(self, s: int, rho: list[ca.SX]) -> list[tuple[ca.SX, ca.SX]]:
        """Controls and gap-closing rows from the last knot of segment s to the first of s+1:
        u = (..., rho increment, next v, a, T, the switch's free coordinates q). Returns the
        substitutions of the next segment's first v and a by their controls here, for the rows
        of this stage that read them (a pass-through node's continuity, `node{n}_pass`)."""
        key, nkey = self.chain.segments[s].key, self.chain.segments[s + 1].key
        N = self.chain.segments[s].N
        u = {n: ca.SX.sym(f"{key}u{n}", 3) for n in ("rho", "v", "a")}
        for i in range(3):
            self.var(u["rho"][i], self.idx(nkey + "rho", 0, i), self.idx(key + "rho", N, i))
        for n in ("v", "a"):
            for i in range(3):
                self.var(u[n][i], self.idx(nkey + n, 0, i))
        uT = ca.SX.sym(f"{key}uT")
        self.var(uT, self.xs[nkey + "T"].start)
        q = []
        if s + 1 in self.q:
            for i in range(self.q[s + 1].start, self.q[s + 1].stop):
                self.var(self.xl[i], i, own=True, home=True)
                q.append(self.xl[i])
        nxt = {n: self.sym(nkey + n, 0) for n in ("rho", "v", "a")}
        for i in range(3):
            self.gap(nxt["rho"][i] - (rho[i] + u["rho"][i]))
        for n in ("v", "a"):
            for i in range(3):
                self.gap(nxt[n][i] - u[n][i])
        self.gap(self.xl[self.xs[nkey + "T"].start] - uT)
        self._q_next = [(i, self.xl[i], ca.SX.sym(f"{nkey}q_{n}")) for n, i in
                        enumerate(range(self.q[s + 1].start, self.q[s + 1].stop))] if q else []
        for _, qi, copy in self._q_next:
            self.gap(copy - qi)
        return [(nxt[n][i], u[n][i]) for n in ("v", "a") for i in range(3)]

    def switch_state(self, s: int) -> list[tuple[ca.SX, ca.SX]]:
        """At the first knot of segment s > 0: the copies of the switch's free coordinates
        (states, set by `boundary`), as substitutions for the node's row on this side."""
        out = []
        for i, qi, copy in self._q_next:
            self.var(copy, i, own=True)
            out.append((qi, copy))
        self._q_next = []
        return out

    def result(self) -> StageProblem:
        assert (self.home >= 0).all(), "every chain variable has a place in the stage problem"
        return StageProblem(self.chain, self.stroke, ca.vertcat(*self.syms), ca.vertcat(*self.rows),
                            self.f, self.equality, np.array(self.plus), np.array(self.minus),
                            self.home, np.array(self.owner), np.array(self.bounded),
                            np.array(self.src), np.array(self.scale))


def _switch_slices(chain: ChainProblem) -> dict[int, slice]:
    """Chain slices of the switch nodes' free coordinates, by node index (1 .. segments - 1)."""
    out, n_switch = {}, 0
    for n, kind in enumerate(chain.signature.nodes, start=1):
        if kind is NodeKind.SWITCH:
            out[n] = chain.x.slices[f"switch{n_switch}"]
            n_switch += 1
    return out
