"""Disk cache of the derived kinematic models (`symbolic.ModeModel`): one file per robot
geometry, mode and version of this code, so that a new process reads a mode's model instead
of deriving it (the SX graphs, the closed-form DK and their numpy translations: 15-40 ms a
mode; a cached one loads in about a millisecond).

Where: `$MMPR_CACHE_DIR/kinematics` if MMPR_CACHE_DIR is set, else
`$XDG_CACHE_HOME/mmpr/kinematics`, else `~/.cache/mmpr/kinematics`. MMPR_NO_CACHE=1 (any
value but "" and "0") turns the cache off: every model is derived and nothing is written.
The cache is an optimisation only: a directory that cannot be created or written, or an
entry that cannot be read, means the model is derived as without it; the files are safe to
delete at any time.

Key (`entry_key`): SHA-256 of the entry format, the geometry's lengths (`float.hex`: exact),
the mode, and the code's version (`code_version`: the SHA-256 of every source file of the
`kinematics` package, the installed CasADi (its files' paths, sizes and times, read without
importing it: `casadi_version`), and the versions of numpy and the Python implementation).
Another geometry, mode, a changed source file or another CasADi gets another entry; an
entry is never updated in place.

An entry is a generated Python module `m<mode>-<key[:32]>.py`: the CasADi Functions as
`Function.serialize()` strings (read with `Function.deserialize`; nothing is unpickled) and
their names and shapes (a loaded model's Functions are `CachedFunction`s, deserialized at
their first use: the numpy evaluators and the compiled kernels need only the shapes, so a
process whose models are all cached never imports CasADi, ~25 ms),
the numpy evaluators' chunk functions as the source `numpy_eval.chunk_source` generated (the
very code `numpy_eval.to_numpy` compiles, so a cached model gives bit for bit the results of
a derived one), the plans of their compiled point kernels (`point_c.PointPlan.data`: the
digest that finds the kernel and the constants it reads, so that a cached model does not
regenerate its kernels' source to find them), and the model's few integers. Its bytecode is
in `__pycache__/` beside it, as for any module (that is what makes the load fast), written
with the entry (`_store`), so that already the next run loads it without compiling. An entry is
trusted only when (`_load`): the file and the directory are owned by this user and writable
by nobody else, its header names the expected key, and the SHA-256 its header records
matches the rest of the file (a truncated or altered entry fails it); anything else, or
any error while loading it, means the entry is ignored, the model derived and the entry
written anew. Writes go to a temporary file in the same directory, then `os.replace`:
concurrent processes (mmpr-plan --jobs workers) each see a whole entry or none, and two
that derive the same model write the same bytes. When an entry is written, the entries not
written for `MAX_AGE_S` and all but the `MAX_ENTRIES` newest are removed (`_prune`).

Beside the models, one parametric entry per mode, `p<mode>-<key[:32]>.py` (`parametric`): the
interval programs of the mode's parametric Functions (`interval.Program`: the steps
`interval.interval_program` makes, with the Functions' names and shapes) and the digests of
the C source `kinematics.interval_c` generates for the mode's compiled kernels, and the point
programs of F and jacobians (the numpy Newton steps where the kernels are not used), as
Python literals. With it a process neither derives the parametric models (`symbolic.parametric_model`)
nor translates them, nor generates the C source to check that the compiled kernels are not
stale (`kinematics.kernels`). Its key (`parametric_key`) is that of a model's without the
geometry (the lengths are an input of those Functions): the format, the mode and
`code_version`, which covers every input of the programs and of the generated source (the
kinematics sources, interval_c.py among them, and CasADi's and numpy's versions). It is
trusted, written and pruned as a model's entry.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import os
import sys
import tempfile
import time
from contextlib import suppress
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import interval as iv
from .geometry import Geometry
from .modes import Mode, spec
from ._deferred import casadi as ca
from .numpy_eval import from_chunk
from .symbolic import ModeModel, derive_mode_model

FORMAT = 3
"""Version of the entry layout written here (part of the key). 3: the parametric entries."""

MAGIC = "# mmpr kinematic model cache (kinematics.model_cache): generated; safe to delete"
MAX_AGE_S = 30 * 24 * 3600.0
"""Entries not written for this long (s) are removed when a new entry is written."""
MAX_ENTRIES = 128
"""At most this many entries are kept (32 robots' four modes, about 30 MB with their bytecode):
a sweep over many geometries does not fill the disk; the oldest written go first."""

_META = ("n_det_a_factors", "angle_free_legs", "angle_leg", "translation_index")
"""The ModeModel fields besides its Functions, stored in an entry."""


def cache_dir() -> Path | None:
    """The cache directory (module doc), or None when MMPR_NO_CACHE turns the cache off."""
    if os.environ.get("MMPR_NO_CACHE", "") not in ("", "0"):
        return None
    root = os.environ.get("MMPR_CACHE_DIR")
    if root:
        return Path(root) / "kinematics"
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and os.path.isabs(xdg) else Path.home() / ".cache"  # XDG: relative is invalid
    return base / "mmpr" / "kinematics"


@lru_cache(maxsize=1)
def code_version() -> str:
    """SHA-256 (hex) of every source file of the `kinematics` package (name and bytes) and of
    the installed CasADi (`casadi_version`) and the versions of numpy and the Python implementation."""
    h = hashlib.sha256()
    for path in sorted(Path(__file__).resolve().parent.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(f"casadi {casadi_version()}; numpy {np.__version__}; {sys.implementation.cache_tag}".encode())
    return h.hexdigest()


def casadi_version() -> str:
    """Which CasADi is installed, without importing it (a process whose models are all cached
    never loads CasADi, ~25 ms), nor reading its distribution's metadata (importlib.metadata's
    parser, ~5 ms): the path, size and modification time (ns) of the files of the package
    that hold its code (casadi.py, __init__.py, the compiled _casadi* and libcasadi*), so
    another version, or the same one rebuilt or reinstalled, gets other entries. Where the
    package is not a directory of files, its `__version__` (importing it)."""
    spec = importlib.util.find_spec("casadi")
    locations = list(spec.submodule_search_locations or ()) if spec is not None else []
    parts = []
    if locations:
        root = Path(locations[0])
        files = [root / "__init__.py", root / "casadi.py", *sorted(root.glob("_casadi*")),
                 *sorted(root.glob("libcasadi.*"))]
        for path in files:
            with suppress(OSError):
                st = path.stat()
                parts.append(f"{path} {st.st_size} {st.st_mtime_ns}")
    if len(parts) < 3:  # not the layout of a CasADi wheel: ask the module itself
        import casadi  # noqa: PLC0415

        return f"casadi {casadi.__version__} at {getattr(casadi, '__file__', None)}"
    return "; ".join(parts)


def entry_key(geometry: Geometry, mode: Mode) -> str:
    """The key (hex SHA-256) of the entry of `mode` for `geometry` and this code."""
    lengths = ",".join(f"{f.name}={float(getattr(geometry, f.name)).hex()}" for f in dataclasses.fields(geometry))
    text = f"format {FORMAT}; geometry {lengths}; mode {int(mode)}; code {code_version()}"
    return hashlib.sha256(text.encode()).hexdigest()


def entry_path(directory: Path, geometry: Geometry, mode: Mode) -> Path:
    """Where the entry of `mode` for `geometry` is (or would be) in `directory`."""
    return directory / f"m{int(mode)}-{entry_key(geometry, mode)[:32]}.py"


def load_or_derive(geometry: Geometry, mode: Mode) -> ModeModel:
    """The model of `mode` for `geometry`: the cache's entry if it holds a trusted one, else
    derived and (if the cache is on) written to it. Only a `Geometry` itself is cached: a
    subclass may change the points with code outside kinematics/ (analysis.variants does),
    which the key, made of the lengths and this package's code, would not see."""
    directory = cache_dir()
    if directory is None or type(geometry) is not Geometry:
        return derive_mode_model(geometry, mode)
    key = entry_key(geometry, mode)
    path = directory / f"m{int(mode)}-{key[:32]}.py"
    try:
        shared = not _private(os.stat(directory))  # others may write there: neither read nor write
    except OSError:
        shared = False  # not there yet: _store creates it, private
    model = None if shared else _load(path, key, geometry, mode)
    if model is None:
        model = derive_mode_model(geometry, mode)
        if not shared:
            try:
                _store(path, entry_text(model, key))
            except OSError:  # read-only or full: the model is still good, the next run derives it again
                pass
    return model


def entry_text(model: ModeModel, key: str) -> str:
    """The text of the entry of `model` under `key` (module doc): a header of three comment
    lines (MAGIC, the key, the SHA-256 of the body), then the body, a Python module."""
    from .point_c import plan_or_none  # noqa: PLC0415 (only where an entry is written)

    names = list(model.functions)
    plans = {name: (p.data() if (p := plan_or_none(model.functions[name])) is not None else None) for name in names}
    body = ["import numpy as np", "", f"KEY = {key!r}",
            "META = {" + ", ".join(f"{k!r}: {getattr(model, k)!r}" for k in _META) + "}",
            "CASADI = {"]
    body += [f"    {name!r}: {model.functions[name].serialize()!r}," for name in names]
    body += ["}", "SOURCES = {"]
    body += [f"    {name!r}: {model.numpy[name].source!r}," for name in names]
    body += ["}", "PLANS = {"]  # the point kernels' plans (point_c.PointPlan.data), None: numpy only
    body += [f"    {name!r}: {plans[name]!r}," for name in names]
    body += ["}", "SHAPES = {"]  # what is asked of a Function without deserializing it (CachedFunction)
    body += [f"    {name!r}: {CachedFunction.shapes_of(model.functions[name])!r}," for name in names]
    body += ["}", ""]
    for name in names:  # the chunk source under a name of its own (the same code, compiled once)
        body += [model.numpy[name].source.replace("def _chunk(", f"def _chunk_{name}(", 1), ""]
    body += ["CHUNKS = {" + ", ".join(f"{name!r}: _chunk_{name}" for name in names) + "}", ""]
    text = "\n".join(body)
    return f"{MAGIC}\n# key: {key}\n# sha256: {hashlib.sha256(text.encode()).hexdigest()}\n{text}"


def _private(st: os.stat_result) -> bool:
    """Owned by this user and writable by nobody else (where the platform has owners)."""
    getuid = getattr(os, "getuid", None)
    return getuid is None or (st.st_uid == getuid() and not st.st_mode & 0o022)


def _trusted_module(path: Path, key: str, name: str):
    """The module of the entry at `path` if it is trusted (module doc: private file and
    directory, MAGIC, the key, the body's SHA-256), executed under `name`; else None."""
    try:
        if not (_private(os.stat(path.parent)) and _private(os.stat(path))):
            return None
        data = path.read_bytes()
    except OSError:  # no entry yet (the usual miss), or unreadable
        return None
    head = data.split(b"\n", 3)
    if (len(head) != 4 or head[0] != MAGIC.encode() or head[1] != f"# key: {key}".encode()
            or head[2] != f"# sha256: {hashlib.sha256(head[3]).hexdigest()}".encode()):
        return None
    # importlib's loader: its bytecode cache in __pycache__/ spares compiling the body
    module_spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    return module if module.KEY == key else None


class CachedFunction:
    """A model's CasADi Function read from an entry: its name and shapes, which the numpy
    evaluators (`numpy_eval.from_chunk`) and the point kernels (`kernels.point_kernel`) ask,
    are answered without CasADi; any other use (a call, `.map`, `instruction_id`, the
    sparsity's pattern, ...) deserializes the Function once (`function`: CasADi's
    `Function.deserialize` of the stored `serialize()` text; nothing is unpickled) and is
    delegated to it. So a process that only evaluates cached models never imports CasADi."""

    __slots__ = ("_text", "_name", "_ins", "_outs", "_fun")

    def __init__(self, text: str, name: str, ins: tuple[tuple[int, int, int], ...],
                 outs: tuple[tuple[int, int, int], ...]):
        self._text = text
        self._name = name
        self._ins = tuple(tuple(int(n) for n in shape) for shape in ins)  # (size1, size2, nnz) per input
        self._outs = tuple(tuple(int(n) for n in shape) for shape in outs)  # and per output
        self._fun = None

    @staticmethod
    def shapes_of(fun) -> tuple:
        """(name, ins, outs) of a Function, (size1, size2, nnz) of each input and output, as an
        entry stores them for the constructor."""
        def shape(sp) -> tuple[int, int, int]:
            return (sp.size1(), sp.size2(), sp.nnz())

        return (fun.name(), tuple(shape(fun.sparsity_in(i)) for i in range(fun.n_in())),
                tuple(shape(fun.sparsity_out(j)) for j in range(fun.n_out())))

    @property
    def function(self):
        """The CasADi Function (deserialized at the first call; RuntimeError if the text is
        not an SX Function's)."""
        if self._fun is None:
            fun = ca.Function.deserialize(self._text)
            if not fun.is_a("SXFunction"):
                raise RuntimeError(f"kinematics.model_cache: the entry's {self._name} is not an SX Function")
            self._fun = fun
        return self._fun

    def name(self) -> str:
        return self._name

    def n_in(self) -> int:
        return len(self._ins)

    def n_out(self) -> int:
        return len(self._outs)

    def sparsity_in(self, i: int):
        return _Sparsity(self, True, i, self._ins[i])

    def sparsity_out(self, j: int):
        return _Sparsity(self, False, j, self._outs[j])

    def __getattr__(self, attr: str):  # anything else: the Function's
        if attr.startswith("__"):
            raise AttributeError(attr)
        return getattr(self.function, attr)

    def __call__(self, *args, **kwargs):
        return self.function(*args, **kwargs)

    def __reduce__(self):
        return (CachedFunction, (self._text, self._name, self._ins, self._outs))

    def __repr__(self) -> str:
        return f"CachedFunction({self._name!r})"


class _Sparsity:
    """The shape of an input or output of a `CachedFunction` (numel, size1, size2, nnz); any
    other question goes to the Function's own Sparsity."""

    __slots__ = ("_owner", "_input", "_index", "_shape")

    def __init__(self, owner: CachedFunction, is_input: bool, index: int, shape: tuple[int, int, int]):
        self._owner, self._input, self._index, self._shape = owner, is_input, index, shape

    def size1(self) -> int:
        return self._shape[0]

    def size2(self) -> int:
        return self._shape[1]

    def numel(self) -> int:
        return self._shape[0] * self._shape[1]

    def nnz(self) -> int:
        return self._shape[2]

    def __getattr__(self, attr: str):
        if attr.startswith("__"):
            raise AttributeError(attr)
        fun = self._owner.function
        real = fun.sparsity_in(self._index) if self._input else fun.sparsity_out(self._index)
        return getattr(real, attr)


def _load(path: Path, key: str, geometry: Geometry, mode: Mode) -> ModeModel | None:
    """The model in the entry at `path` if it is trusted (module doc), else None."""
    try:
        module = _trusted_module(path, key, f"_mmpr_model_cache_m{int(mode)}")
        if module is None or not (set(module.CASADI) == set(module.CHUNKS) == set(module.SOURCES)
                                  == set(module.PLANS) == set(module.SHAPES)):
            return None
        model = ModeModel(geometry=geometry, spec=spec(mode), **module.META)
        for name, text in module.CASADI.items():
            fun = CachedFunction(text, *module.SHAPES[name])  # deserialized at its first use, if any
            model.functions[name] = fun
            plan = module.PLANS[name]  # PointPlan.data(), read by kernels.point_kernel as it is
            model.numpy[name] = from_chunk(fun, module.CHUNKS[name], module.SOURCES[name],
                                           plan if plan is not None else False)
        return model
    except Exception:  # noqa: BLE001 - a damaged entry (valid digest, bad content) is rebuilt, not fatal
        return None


# -- the parametric entries -------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Parametric:
    """What the interval evaluators (`kinematics.kernels`) need of a mode's parametric model
    (`symbolic.parametric_model`, the same for every geometry): the interval program of each of
    its Functions (`interval.Program`, by PARAMETRIC_FUNCTIONS name), and `digests`: the digest
    of the C source `kinematics.interval_c` generates now for each of the mode's compiled
    kernels, by the name of the digest's C string (``mmpr_m2_F_digest``), which the stale-build
    check compares with the library's. Empty when the cache is off: the check then generates
    the source itself."""

    programs: dict[str, iv.Program]
    digests: dict[str, str]
    points: dict[str, iv.Program] = dataclasses.field(default_factory=dict)
    """The point programs (`numpy_eval.point_program_of`) of POINT_FUNCTIONS: the numpy form of
    the Newton steps (`kernels.point_functions`, where the compiled kernels are not used)."""


POINT_FUNCTIONS = ("F", "jacobians")
"""The parametric Functions whose point programs a parametric entry holds (`Parametric.points`)."""


def parametric_key(mode: Mode) -> str:
    """The key (hex SHA-256) of the parametric entry of `mode` for this code: no geometry (the
    lengths are an input of the parametric model), the rest as `entry_key`."""
    return hashlib.sha256(f"format {FORMAT}; parametric; mode {int(mode)}; code {code_version()}".encode()).hexdigest()


@lru_cache(maxsize=None)
def parametric(mode: Mode) -> Parametric:
    """The parametric programs and kernel digests of `mode`: the cache's entry
    ``p<mode>-<key[:32]>.py`` if it holds a trusted one (as `load_or_derive`'s), else derived
    (the parametric model, its programs, the kernels' C source) and, if the cache is on,
    written to it. A cached Program equals the derived one, step for step."""
    mode = Mode(int(mode))
    directory = cache_dir()
    if directory is None:  # each program derived when first asked for: a run needs some of them
        return Parametric(_Derived(mode, iv.program_of), {}, _Derived(mode, _point_program_of))
    key = parametric_key(mode)
    path = directory / f"p{int(mode)}-{key[:32]}.py"
    try:
        shared = not _private(os.stat(directory))
    except OSError:
        shared = False
    found = None if shared else _load_parametric(path, key, mode)
    if found is not None:
        return found
    found = Parametric(_derived_programs(mode), {}, _derived_points(mode))
    if shared:
        return found
    try:
        found = Parametric(found.programs, _kernel_digests(mode), found.points)
        _store(path, parametric_text(found, key))
    except OSError:  # read-only or full: derived again by the next run
        pass
    except Exception:  # noqa: BLE001 - no C source for a program: the check generates it itself
        found = Parametric(found.programs, {}, found.points)
    return found


class _Derived(dict):
    """name -> the Program `make(Function)` of the parametric Function `name` of `mode`, made
    at the first lookup (MMPR_NO_CACHE: nothing is written, so nothing needs them all)."""

    def __init__(self, mode: Mode, make):
        super().__init__()
        self.mode, self.make = mode, make

    def __missing__(self, name: str) -> iv.Program:
        from .symbolic import parametric_model  # noqa: PLC0415

        self[name] = program = self.make(parametric_model(self.mode)[name])
        return program


def _point_program_of(fun) -> iv.Program:
    from .numpy_eval import point_program_of  # noqa: PLC0415

    return point_program_of(fun)


def _derived_programs(mode: Mode) -> dict[str, iv.Program]:
    from .symbolic import PARAMETRIC_FUNCTIONS, parametric_model  # noqa: PLC0415

    functions = parametric_model(mode)
    return {name: iv.program_of(functions[name]) for name in PARAMETRIC_FUNCTIONS}


def _derived_points(mode: Mode) -> dict[str, iv.Program]:
    from .numpy_eval import point_program_of  # noqa: PLC0415
    from .symbolic import parametric_model  # noqa: PLC0415

    functions = parametric_model(mode)
    return {name: point_program_of(functions[name]) for name in POINT_FUNCTIONS}


def _kernel_digests(mode: Mode) -> dict[str, str]:
    """The digests of the C source of `mode`'s compiled kernels (`Parametric.digests`)."""
    from . import interval_c  # noqa: PLC0415 (only where an entry is written)
    from .symbolic import PARAMETRIC_FUNCTIONS  # noqa: PLC0415

    digests = {f"{interval_c.symbol(mode, name)}_digest": interval_c.kernel(mode, name)[1]
               for name in PARAMETRIC_FUNCTIONS}
    for kind, source_of in (("krawczyk", interval_c.krawczyk_kernel), ("newton", interval_c.newton_kernel),
                            ("pose", interval_c.pose_kernel)):
        digests[f"{interval_c.symbol(mode, kind)}_digest"] = source_of(mode)[1]
    return digests


def parametric_text(entry: Parametric, key: str) -> str:
    """The text of the parametric entry `entry` under `key`: the header of `entry_text`, then a
    module of literals (the programs' `Program.data()`, the digests); `inf` and `nan` are
    names bound in it (repr writes the folded constants' infinities so)."""
    body = ["inf = float('inf')", "nan = float('nan')", "", f"KEY = {key!r}", "PROGRAMS = {"]
    body += [f"    {name!r}: {prog.data()!r}," for name, prog in entry.programs.items()]
    body += ["}", "DIGESTS = {"]
    body += [f"    {sym!r}: {dig!r}," for sym, dig in entry.digests.items()]
    body += ["}", "POINTS = {"]
    body += [f"    {name!r}: {prog.data()!r}," for name, prog in entry.points.items()]
    body += ["}", ""]
    text = "\n".join(body)
    return f"{MAGIC}\n# key: {key}\n# sha256: {hashlib.sha256(text.encode()).hexdigest()}\n{text}"


def _load_parametric(path: Path, key: str, mode: Mode) -> Parametric | None:
    """The parametric entry at `path` if it is trusted and whole, else None."""
    from .symbolic import PARAMETRIC_FUNCTIONS  # noqa: PLC0415

    try:
        module = _trusted_module(path, key, f"_mmpr_model_cache_p{int(mode)}")
        if (module is None or set(module.PROGRAMS) != set(PARAMETRIC_FUNCTIONS)
                or set(module.POINTS) != set(POINT_FUNCTIONS)):
            return None
        programs = {name: iv.Program.from_data(module.PROGRAMS[name]) for name in PARAMETRIC_FUNCTIONS}
        digests = {str(k): str(v) for k, v in module.DIGESTS.items()}
        points = {name: iv.Program.from_data(module.POINTS[name]) for name in POINT_FUNCTIONS}
        return Parametric(programs, digests, points)
    except Exception:  # noqa: BLE001 - a damaged entry is rebuilt, not fatal
        return None


def _store(path: Path, text: str) -> None:
    """Write `text` to `path` atomically (a temporary file in the same directory, then
    os.replace), remove the directory's entries older than MAX_AGE_S, and write the entry's
    bytecode (`py_compile`, as the import system would at its first load; not where Python
    writes none, PYTHONDONTWRITEBYTECODE): the next run loads the entry at once instead of
    compiling it (about 0.1 s for a robot's entries, which the second run paid)."""
    directory = path.parent
    directory.mkdir(mode=0o700, parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".part")  # mode 0600
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with suppress(OSError):
            os.unlink(tmp)
        raise
    _prune(directory, keep=path)
    if not sys.dont_write_bytecode:
        with suppress(Exception):  # only an optimisation: the first load compiles it otherwise
            import py_compile  # noqa: PLC0415 (only where an entry is written)

            py_compile.compile(str(path), doraise=True)  # atomic, the source's mode (0600)


def _prune(directory: Path, keep: Path) -> None:
    """Remove from `directory` the entries older than MAX_AGE_S and, beyond the MAX_ENTRIES
    newest, the oldest (by when they were written; never `keep`), the bytecode of entries that
    are gone, and temporary files older than MAX_AGE_S (a writer that died)."""
    now = time.time()

    def mtime(path: Path) -> float | None:
        try:
            return path.stat().st_mtime
        except OSError:  # removed meanwhile by another process
            return None

    entries = sorted(((t, e) for pattern in ("m*.py", "p*.py") for e in directory.glob(pattern)
                      if (t := mtime(e)) is not None), reverse=True)
    doomed = [e for k, (t, e) in enumerate(entries) if e != keep and (k >= MAX_ENTRIES or now - t > MAX_AGE_S)]
    doomed += [f for f in directory.glob(".tmp-*") if (t := mtime(f)) is not None and now - t > MAX_AGE_S]
    alive = {e.stem for _, e in entries} - {e.stem for e in doomed}
    doomed += [pyc for pattern in ("__pycache__/m*.pyc", "__pycache__/p*.pyc") for pyc in directory.glob(pattern)
               if pyc.name.split(".")[0] not in alive]
    for path in doomed:
        with suppress(OSError):
            path.unlink()
