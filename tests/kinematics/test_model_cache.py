"""The disk cache of the kinematic models (kinematics.model_cache): a cached model is the
derived one bit for bit; a corrupted, foreign, stale or unsafe entry is ignored and
rebuilt; another geometry gets another entry; the writes are atomic under concurrent readers.

Every test uses its own cache directory (MMPR_CACHE_DIR in a tmp_path).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from kinematics import Geometry, Mode, interval_function, model_cache
from kinematics.symbolic import derive_mode_model

GEOMETRY = Geometry()
INTERVAL_NAMES = ("F", "jacobians", "det_a", "det_b", "det_a_factors", "det_b_factors", "points")
"""The Functions the interval evaluators translate (Robot.interval)."""


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache directory of this test (what `cache_dir()` returns)."""
    monkeypatch.setenv("MMPR_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("MMPR_NO_CACHE", raising=False)
    return tmp_path / "kinematics"


def _inputs(fun: ca.Function, rng) -> list[np.ndarray]:
    """Random inputs (20, n_i) of a mode Function (poses, rho or sigma around the workspace)."""
    return [rng.uniform(-1.2, 1.2, (20, fun.sparsity_in(i).numel())) for i in range(fun.n_in())]


def _same_model(a, b) -> None:
    """a and b have the same fields, Functions (instruction for instruction, outputs bit for
    bit) and numpy evaluators (outputs bit for bit)."""
    assert [getattr(a, k) for k in model_cache._META] == [getattr(b, k) for k in model_cache._META]
    assert a.geometry == b.geometry and a.spec == b.spec
    assert list(a.functions) == list(b.functions) == list(a.numpy) == list(b.numpy)
    rng = np.random.default_rng(3)
    for name, fa in a.functions.items():
        fb = b.functions[name]
        assert fb.is_a("SXFunction") and fb.name() == fa.name()
        assert fa.n_instructions() == fb.n_instructions()
        for k in range(fa.n_instructions()):
            assert fa.instruction_id(k) == fb.instruction_id(k), (name, k)
            assert fa.instruction_input(k) == fb.instruction_input(k), (name, k)
            assert fa.instruction_output(k) == fb.instruction_output(k), (name, k)
            if fa.instruction_id(k) == ca.OP_CONST:
                assert fa.instruction_constant(k) == fb.instruction_constant(k)
        x = _inputs(fa, rng)
        for oa, ob in zip(a.numpy[name](*x), b.numpy[name](*x)):
            assert oa.shape == ob.shape and oa.tobytes() == ob.tobytes(), name
        row = [xi[0] for xi in x]
        for oa, ob in zip(fa.call(row), fb.call(row)):
            assert np.array_equal(np.asarray(oa), np.asarray(ob), equal_nan=True), name
        if name in INTERVAL_NAMES:
            assert interval_function(fa).source == interval_function(fb).source, name


@pytest.mark.parametrize("mode", [Mode(1), Mode(2)])
def test_a_cached_model_is_the_derived_one_bit_for_bit(cache, mode):
    fresh = derive_mode_model(GEOMETRY, mode)
    written = model_cache.load_or_derive(GEOMETRY, mode)  # derives and writes the entry
    path = model_cache.entry_path(cache, GEOMETRY, mode)
    assert path.is_file() and oct(path.stat().st_mode & 0o777) == oct(0o600)
    loaded = model_cache._load(path, model_cache.entry_key(GEOMETRY, mode), GEOMETRY, mode)
    assert loaded is not None
    _same_model(fresh, written)
    _same_model(fresh, loaded)
    assert model_cache.load_or_derive(GEOMETRY, mode).functions["F"].serialize() == \
        fresh.functions["F"].serialize()


def _entry(cache, mode=Mode(1)):
    model_cache.load_or_derive(GEOMETRY, mode)
    path = model_cache.entry_path(cache, GEOMETRY, mode)
    return path, model_cache.entry_key(GEOMETRY, mode), path.read_bytes()


@pytest.mark.parametrize("damage", ["truncated", "flipped", "empty", "valid digest, bad body"])
def test_a_corrupted_entry_is_ignored_and_rebuilt(cache, damage):
    path, key, good = _entry(cache)
    if damage == "truncated":
        bad = good[: len(good) // 2]
    elif damage == "flipped":  # one digit of a constant in the numpy code
        i = good.rindex(b"np.multiply(") - 3
        bad = good[:i] + (b"7" if good[i:i + 1] != b"7" else b"8") + good[i + 1:]
    elif damage == "empty":
        bad = b""
    else:  # header and digest consistent, the body raises when run
        body = b"import numpy as np\nKEY = " + repr(key).encode() + b"\nraise RuntimeError('damaged')\n"
        digest = model_cache.hashlib.sha256(body).hexdigest()
        bad = f"{model_cache.MAGIC}\n# key: {key}\n# sha256: {digest}\n".encode() + body
    path.write_bytes(bad)
    assert model_cache._load(path, key, GEOMETRY, Mode(1)) is None
    model = model_cache.load_or_derive(GEOMETRY, Mode(1))
    assert path.read_bytes() == good  # rewritten whole
    _same_model(derive_mode_model(GEOMETRY, Mode(1)), model)


def test_a_foreign_or_unsafe_entry_is_not_trusted(cache):
    path, key, good = _entry(cache, Mode(1))
    other = model_cache.entry_path(cache, GEOMETRY, Mode(2))
    other.write_bytes(good)  # mode 1's entry where mode 2's belongs: its key is not mode 2's
    os.chmod(other, 0o600)
    assert model_cache._load(other, model_cache.entry_key(GEOMETRY, Mode(2)), GEOMETRY, Mode(2)) is None
    assert model_cache.load_or_derive(GEOMETRY, Mode(2)).spec.mode == Mode(2)
    assert other.read_bytes() != good
    if hasattr(os, "getuid"):
        os.chmod(path, 0o664)  # writable by the group: someone else could have written it
        assert model_cache._load(path, key, GEOMETRY, Mode(1)) is None
        os.chmod(path, 0o600)
        assert model_cache._load(path, key, GEOMETRY, Mode(1)) is not None
        os.chmod(cache, 0o777)  # a directory anyone can write to: not read, not written
        path.unlink()
        _same_model(derive_mode_model(GEOMETRY, Mode(1)), model_cache.load_or_derive(GEOMETRY, Mode(1)))
        assert not path.exists()
        os.chmod(cache, 0o700)


def test_the_key_follows_the_geometry_the_mode_and_the_code(cache, monkeypatch):
    other = Geometry(l=1.0 + 2.0 ** -52)  # one ulp: another robot
    keys = {model_cache.entry_key(g, m) for g in (GEOMETRY, other) for m in Mode}
    assert len(keys) == 8
    a = model_cache.load_or_derive(GEOMETRY, Mode(1))
    b = model_cache.load_or_derive(Geometry(d1=0.6), Mode(1))
    assert len(list(cache.glob("m1-*.py"))) == 2
    pose, rho = np.array([0.1, 0.05, 0.3]), np.array([0.9, 1.0, 0.7])
    assert a.numpy["F"](pose, rho)[0].tolist() != b.numpy["F"](pose, rho)[0].tolist()
    before = model_cache.entry_key(GEOMETRY, Mode(1))
    monkeypatch.setattr(model_cache, "code_version", lambda: "another version of the code")
    assert model_cache.entry_key(GEOMETRY, Mode(1)) != before


def test_no_cache_turns_it_off(cache, monkeypatch):
    monkeypatch.setenv("MMPR_NO_CACHE", "1")
    assert model_cache.cache_dir() is None
    model_cache.load_or_derive(GEOMETRY, Mode(1))
    assert not cache.exists()
    monkeypatch.setenv("MMPR_NO_CACHE", "0")
    monkeypatch.delenv("MMPR_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", "/somewhere/else")
    assert model_cache.cache_dir() == model_cache.Path("/somewhere/else/mmpr/kinematics")


def test_an_unwritable_cache_still_gives_the_model(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("MMPR_CACHE_DIR", str(blocker))
    _same_model(derive_mode_model(GEOMETRY, Mode(1)), model_cache.load_or_derive(GEOMETRY, Mode(1)))


def test_readers_see_a_whole_entry_while_others_rewrite_it(cache):
    path, key, good = _entry(cache)
    text = good.decode()
    stop, failures = threading.Event(), []

    def write():
        while not stop.is_set():
            model_cache._store(path, text)

    def read():
        for _ in range(15):
            if model_cache._load(path, key, GEOMETRY, Mode(1)) is None:
                failures.append("a partial or missing entry")
    writers = [threading.Thread(target=write) for _ in range(2)]
    for w in writers:
        w.start()
    try:
        read()
    finally:
        stop.set()
        for w in writers:
            w.join()
    assert failures == []
    assert not list(cache.glob(".tmp-*"))  # no temporary file left behind


CROSS_PROCESS = """
import sys
from kinematics import Robot, model_cache
derived = []
original = model_cache.derive_mode_model
model_cache.derive_mode_model = lambda g, m: derived.append(int(m)) or original(g, m)
robot = Robot()
values = [float(robot.det_a(m, robot.home_pose(m), robot.ik(m, robot.home_pose(m)))).hex() for m in (1, 2, 3, 4)]
import json
print(json.dumps([derived, values]))
"""


@pytest.mark.subprocess
def test_a_second_process_reads_the_models_the_first_derived(cache):
    root = Path(__file__).resolve().parents[2]
    runs = [subprocess.run([sys.executable, "-c", CROSS_PROCESS], cwd=root, capture_output=True, text=True,
                           timeout=120, env={**os.environ, "MMPR_CACHE_DIR": str(cache.parent)}) for _ in range(2)]
    assert all(r.returncode == 0 for r in runs), [r.stderr for r in runs]
    (first, first_values), (second, second_values) = (json.loads(r.stdout) for r in runs)
    assert first == [1, 2, 3, 4] and second == []  # the key is the same in another process
    assert first_values == second_values
    assert len(list(cache.glob("m*.py"))) == 4


def test_the_cache_keeps_the_newest_entries_only(cache, monkeypatch):
    monkeypatch.setattr(model_cache, "MAX_ENTRIES", 3)
    now = time.time()
    paths = []
    for k in range(5):  # five robots, written in this order
        g = Geometry(d1=0.5 + 0.01 * k)
        model_cache.load_or_derive(g, Mode(1))
        paths.append(model_cache.entry_path(cache, g, Mode(1)))
        os.utime(paths[-1], (now - 100 + k, now - 100 + k))  # distinct times (the clock's resolution)
        (cache / "__pycache__").mkdir(exist_ok=True)
        (cache / "__pycache__" / f"{paths[-1].stem}.cpython-311.pyc").write_bytes(b"")
    assert sorted(cache.glob("m*.py")) == sorted(paths[2:])  # the newest three
    pycs = (cache / "__pycache__").glob("*.pyc")
    assert sorted(p.name.split(".")[0] for p in pycs) == sorted(p.stem for p in paths[2:])  # the gone ones' go
    monkeypatch.setattr(model_cache, "MAX_ENTRIES", 10)
    os.utime(paths[2], (now - 40 * 24 * 3600, now - 40 * 24 * 3600))  # not written for 40 days
    model_cache.load_or_derive(Geometry(d1=0.7), Mode(1))
    assert not paths[2].exists() and paths[3].exists() and paths[4].exists()


def test_a_geometry_subclass_is_derived_never_cached(cache):
    """A subclass can change the points with code the key does not see (analysis.variants'
    printed mode-4 geometry moves the guides): it is derived every time and never written."""
    from analysis.variants import PrintedMode4Geometry

    printed = PrintedMode4Geometry()
    model = model_cache.load_or_derive(printed, Mode(4))
    assert not cache.exists() or not list(cache.iterdir())
    _same_model(model, derive_mode_model(printed, Mode(4)))
    plain = model_cache.load_or_derive(GEOMETRY, Mode(4))  # the same lengths: another model
    assert not np.array_equal(plain.numpy["F"](np.zeros(3), np.zeros(3))[0],
                              model.numpy["F"](np.zeros(3), np.zeros(3))[0])


# -- the parametric entries (interval programs and kernel digests) ------------------------------
def _parametric_fresh(mode: Mode) -> "model_cache.Parametric":
    """`model_cache.parametric(mode)` from this process's cache directory, not its memo."""
    model_cache.parametric.cache_clear()
    try:
        return model_cache.parametric(mode)
    finally:
        model_cache.parametric.cache_clear()


def _boxes(prog, rng, n: int = 40) -> list[np.ndarray]:
    """Random (lo, hi) per input (n, size) of a parametric program, widths 0 to 0.05."""
    out = []
    for size in prog.sizes_in:
        lo = rng.uniform(-1.2, 1.2, (n, size)) if size == 3 else rng.uniform(0.1, 1.2, (n, size))
        out += [lo, lo + rng.uniform(0.0, 0.05, (n, size)) * (rng.random((n, 1)) < 0.7)]
    return out


@pytest.mark.parametrize("mode", list(Mode))
def test_a_cached_parametric_program_is_the_derived_one(cache, mode):
    """Written, then read back by a fresh lookup: every program equals the one derived from
    the parametric Function step for step (constants exactly), and its numpy and compiled
    interval evaluators give the derived ones' bounds bit for bit; the entry's kernel digests
    are those of the C source generated now."""
    from kinematics import interval as iv
    from kinematics import interval_c, kernels
    from kinematics.symbolic import PARAMETRIC_FUNCTIONS, parametric_model

    written = _parametric_fresh(mode)
    assert len(list(cache.glob(f"p{int(mode)}-*.py"))) == 1
    read = _parametric_fresh(mode)
    assert read is not written
    rng = np.random.default_rng(int(mode))
    for name in PARAMETRIC_FUNCTIONS:
        fun = parametric_model(mode)[name]
        fresh = iv.program_of(fun)
        assert read.programs[name] == fresh == written.programs[name], name
        assert repr(read.programs[name].steps) == repr(fresh.steps)  # -0.0 and inf kept as such
        boxes = _boxes(fresh, rng)
        runs = [(None, "numpy")]
        compiled = kernels._compiled(mode, name)[0]
        if compiled is not None:
            runs.append((compiled, "c"))
        for run, what in runs:
            want = interval_function(fun, compiled=run)(*boxes)
            got = interval_function(read.programs[name], compiled=run)(*boxes)
            assert len(got) == len(want)
            for (gl, gh), (wl, wh) in zip(got, want):
                assert gl.shape == wl.shape, (name, what)
                assert gl.tobytes() == wl.tobytes() and gh.tobytes() == wh.tobytes(), (name, what)
        sym = f"{interval_c.symbol(mode, name)}_digest"
        assert read.digests[sym] == interval_c.kernel(mode, name)[1]
    for kind, source_of in (("krawczyk", interval_c.krawczyk_kernel), ("newton", interval_c.newton_kernel),
                            ("pose", interval_c.pose_kernel)):
        assert read.digests[f"{interval_c.symbol(mode, kind)}_digest"] == source_of(mode)[1]
    from kinematics.numpy_eval import point_function, point_program_of

    for name in model_cache.POINT_FUNCTIONS:  # the numpy Newton steps' point programs
        fun = parametric_model(mode)[name]
        fresh = point_program_of(fun)
        assert read.points[name] == fresh == written.points[name], name
        boxes = _boxes(fresh, rng)
        x = [boxes[0], boxes[2], boxes[4]]  # points: the boxes' lower corners
        for got, want in zip(point_function(read.points[name])(*x), point_function(fun)(*x)):
            assert got.tobytes() == want.tobytes(), name


def test_a_damaged_or_foreign_parametric_entry_is_rebuilt(cache):
    _parametric_fresh(Mode(2))
    (path,) = cache.glob("p2-*.py")
    good = path.read_bytes()
    i = good.rindex(b"'op'")  # a step of the last program, renamed: the digest no longer matches
    path.write_bytes(good[:i] + b"'po'" + good[i + 4:])
    key = model_cache.parametric_key(Mode(2))
    assert model_cache._load_parametric(path, key, Mode(2)) is None
    assert model_cache._load_parametric(path, model_cache.parametric_key(Mode(3)), Mode(2)) is None
    _parametric_fresh(Mode(2))
    assert path.read_bytes() == good  # rewritten whole
    assert model_cache._load_parametric(path, key, Mode(2)) is not None
    assert model_cache._load_parametric(path, model_cache.parametric_key(Mode(3)), Mode(2)) is None  # another key


def test_the_parametric_key_follows_the_mode_and_the_code(cache, monkeypatch):
    keys = {model_cache.parametric_key(m) for m in Mode}
    assert len(keys) == 4 and not keys & {model_cache.entry_key(GEOMETRY, m) for m in Mode}
    before = model_cache.parametric_key(Mode(1))
    monkeypatch.setattr(model_cache, "code_version", lambda: "another version of the code")
    assert model_cache.parametric_key(Mode(1)) != before


def test_no_cache_derives_the_programs_and_leaves_the_digests_to_the_check(cache, monkeypatch):
    monkeypatch.setenv("MMPR_NO_CACHE", "1")
    entry = _parametric_fresh(Mode(1))
    assert entry.digests == {} and not cache.exists()
    from kinematics import interval as iv
    from kinematics.numpy_eval import point_program_of
    from kinematics.symbolic import parametric_model

    assert entry.programs["det_a"] == iv.program_of(parametric_model(Mode(1))["det_a"])  # made when asked for
    assert set(entry.programs) == {"det_a"}
    assert entry.points["F"] == point_program_of(parametric_model(Mode(1))["F"])


CACHED_RUN = """
import sys
from kinematics import Robot, symbolic, interval_c
calls = []
for module, name in ((symbolic, "parametric_model"), (interval_c, "kernel"), (interval_c, "krawczyk_kernel")):
    real = getattr(module, name)
    setattr(module, name, lambda *a, real=real, name=name: calls.append(name) or real(*a))
robot = Robot()
X = robot.home_pose(2)
lo, hi = robot.interval(2, "det_a")(X - 1e-3, X + 1e-3, robot.ik(2, X) - 1e-3, robot.ik(2, X) + 1e-3)[0]
import json
print(json.dumps([sorted(set(calls)), float(lo).hex(), float(hi).hex()]))
"""


@pytest.mark.subprocess
def test_a_second_process_neither_derives_nor_generates_the_parametric_programs(cache):
    root = Path(__file__).resolve().parents[2]
    runs = [subprocess.run([sys.executable, "-c", CACHED_RUN], cwd=root, capture_output=True, text=True,
                           timeout=120, env={**os.environ, "MMPR_CACHE_DIR": str(cache.parent)}) for _ in range(2)]
    assert all(r.returncode == 0 for r in runs), [r.stderr for r in runs]
    first, second = (json.loads(r.stdout) for r in runs)
    assert "parametric_model" in first[0] and "kernel" in first[0]
    assert second[0] == []  # the programs and the digests came from the entry
    assert first[1:] == second[1:]  # the same bounds, bit for bit


@pytest.mark.subprocess
def test_the_key_names_the_installed_casadi_without_importing_it():
    """`casadi_version` (part of `code_version`) names the files of the CasADi that `import
    casadi` loads, with their sizes and times (another build gets another key), and does not
    import it."""
    code = ("import sys, json\nfrom kinematics import model_cache\nv = model_cache.casadi_version()\n"
            "print(json.dumps([v, 'casadi' in sys.modules]))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    version, imported = json.loads(run.stdout)
    assert not imported
    assert version == model_cache.casadi_version()
    package = Path(ca.__file__).parent
    binary = next(package.glob("_casadi*"))
    assert f"{package / 'casadi.py'} {(package / 'casadi.py').stat().st_size} " in version
    assert f"{binary} {binary.stat().st_size} {binary.stat().st_mtime_ns}" in version


def test_a_cached_function_answers_shapes_without_casadi_and_delegates_the_rest(cache):
    import pickle

    model_cache.load_or_derive(GEOMETRY, Mode(2))
    path = model_cache.entry_path(cache, GEOMETRY, Mode(2))
    model = model_cache._load(path, model_cache.entry_key(GEOMETRY, Mode(2)), GEOMETRY, Mode(2))
    derived = derive_mode_model(GEOMETRY, Mode(2))
    for name, fun in model.functions.items():
        real = derived.functions[name]
        assert isinstance(fun, model_cache.CachedFunction) and fun._fun is None
        assert fun.name() == real.name() and (fun.n_in(), fun.n_out()) == (real.n_in(), real.n_out())
        for i in range(real.n_in()):
            a, b = fun.sparsity_in(i), real.sparsity_in(i)
            assert (a.size1(), a.size2(), a.numel(), a.nnz()) == (b.size1(), b.size2(), b.numel(), b.nnz())
        for j in range(real.n_out()):
            a, b = fun.sparsity_out(j), real.sparsity_out(j)
            assert (a.size1(), a.size2(), a.numel(), a.nnz()) == (b.size1(), b.size2(), b.numel(), b.nnz())
        assert fun._fun is None  # none of that deserialized it
    fun = model.functions["F"]
    assert fun.sparsity_out(0).find() == derived.functions["F"].sparsity_out(0).find()  # the real pattern
    x, rho = np.array([0.1, 0.05, 0.3]), np.array([0.9, 1.0, 0.7])
    assert np.array_equal(np.asarray(fun(x, rho)), np.asarray(derived.functions["F"](x, rho)))  # a call
    assert np.array_equal(np.asarray(fun.map(2)(np.c_[x, x], np.c_[rho, rho])),
                          np.asarray(derived.functions["F"].map(2)(np.c_[x, x], np.c_[rho, rho])))
    again = pickle.loads(pickle.dumps(model.functions["det_a"]))
    assert again._fun is None and np.array_equal(np.asarray(again(x, rho)),
                                                 np.asarray(derived.functions["det_a"](x, rho)))


@pytest.mark.subprocess
def test_an_entry_is_written_with_its_bytecode(cache):
    """The next process loads the entry's bytecode instead of compiling the entry (unless
    Python writes no bytecode)."""
    import importlib.util

    root = Path(__file__).resolve().parents[2]
    code = "from kinematics import Robot; Robot().model(2)"
    for dont_write, mode in (("1", Mode(2)), ("", Mode(2))):
        env = {**os.environ, "MMPR_CACHE_DIR": str(cache.parent), "PYTHONDONTWRITEBYTECODE": dont_write}
        run = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=120, env=env)
        assert run.returncode == 0, run.stderr
        entry = model_cache.entry_path(cache, GEOMETRY, mode)
        pyc = Path(importlib.util.cache_from_source(str(entry)))
        if dont_write:
            assert entry.exists() and not pyc.exists()
            entry.unlink()  # written again by the next run, with its bytecode
        else:
            assert pyc.exists() and pyc.stat().st_mode & 0o077 == 0
            data = pyc.read_bytes()  # the loader's check: the source's mtime and size in the header
            assert int.from_bytes(data[8:12], "little") == int(entry.stat().st_mtime)
            assert int.from_bytes(data[12:16], "little") == entry.stat().st_size
