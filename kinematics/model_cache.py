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
`kinematics` package, and the versions of CasADi, numpy and the Python implementation).
Another geometry, mode, a changed source file or another CasADi gets another entry; an
entry is never updated in place.

An entry is a generated Python module `m<mode>-<key[:32]>.py`: the CasADi Functions as
`Function.serialize()` strings (read with `Function.deserialize`; nothing is unpickled),
the numpy evaluators' chunk functions as the source `numpy_eval.chunk_source` generated (the
very code `numpy_eval.to_numpy` compiles, so a cached model gives bit for bit the results of
a derived one), the plans of their compiled point kernels (`point_c.PointPlan.data`: the
digest that finds the kernel and the constants it reads, so that a cached model does not
regenerate its kernels' source to find them), and the model's few integers. Python keeps its bytecode in
`__pycache__/` beside it, as for any module (that is what makes the load fast). An entry is
trusted only when (`_load`): the file and the directory are owned by this user and writable
by nobody else, its header names the expected key, and the SHA-256 its header records
matches the rest of the file (a truncated or altered entry fails it); anything else, or
any error while loading it, means the entry is ignored, the model derived and the entry
written anew. Writes go to a temporary file in the same directory, then `os.replace`:
concurrent processes (mmpr-plan --jobs workers) each see a whole entry or none, and two
that derive the same model write the same bytes. When an entry is written, the entries not
written for `MAX_AGE_S` and all but the `MAX_ENTRIES` newest are removed (`_prune`).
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

import casadi as ca
import numpy as np

from .geometry import Geometry
from .modes import Mode, spec
from .numpy_eval import from_chunk
from .symbolic import ModeModel, derive_mode_model

FORMAT = 2
"""Version of the entry layout written here (part of the key)."""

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
    the versions of CasADi, numpy and the Python implementation."""
    h = hashlib.sha256()
    for path in sorted(Path(__file__).resolve().parent.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(f"casadi {ca.__version__}; numpy {np.__version__}; {sys.implementation.cache_tag}".encode())
    return h.hexdigest()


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


def _load(path: Path, key: str, geometry: Geometry, mode: Mode) -> ModeModel | None:
    """The model in the entry at `path` if it is trusted (module doc), else None."""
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
    try:
        # importlib's loader: its bytecode cache in __pycache__/ spares compiling the chunks
        module_spec = importlib.util.spec_from_file_location(f"_mmpr_model_cache_m{int(mode)}", path)
        module = importlib.util.module_from_spec(module_spec)
        module_spec.loader.exec_module(module)
        if module.KEY != key or not set(module.CASADI) == set(module.CHUNKS) == set(module.SOURCES) == set(module.PLANS):
            return None
        model = ModeModel(geometry=geometry, spec=spec(mode), **module.META)
        for name, text in module.CASADI.items():
            fun = ca.Function.deserialize(text)
            if not fun.is_a("SXFunction"):
                return None
            model.functions[name] = fun
            plan = module.PLANS[name]  # PointPlan.data(), read by kernels.point_kernel as it is
            model.numpy[name] = from_chunk(fun, module.CHUNKS[name], module.SOURCES[name],
                                           plan if plan is not None else False)
        return model
    except Exception:  # noqa: BLE001 - a damaged entry (valid digest, bad content) is rebuilt, not fatal
        return None


def _store(path: Path, text: str) -> None:
    """Write `text` to `path` atomically (a temporary file in the same directory, then
    os.replace), then remove the directory's entries older than MAX_AGE_S."""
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

    entries = sorted(((t, e) for e in directory.glob("m*.py") if (t := mtime(e)) is not None), reverse=True)
    doomed = [e for k, (t, e) in enumerate(entries) if e != keep and (k >= MAX_ENTRIES or now - t > MAX_AGE_S)]
    doomed += [f for f in directory.glob(".tmp-*") if (t := mtime(f)) is not None and now - t > MAX_AGE_S]
    alive = {e.stem for _, e in entries} - {e.stem for e in doomed}
    doomed += [pyc for pyc in directory.glob("__pycache__/m*.pyc") if pyc.name.split(".")[0] not in alive]
    for path in doomed:
        with suppress(OSError):
            path.unlink()
