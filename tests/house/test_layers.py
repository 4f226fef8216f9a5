"""The house: packages and the planner's rooms in layers, no import cycle (imports inside
functions counted), the viewer and the data model free of the optimiser and Ruckig, and the
public API of `planner` loaded lazily."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("kinematics", "planner", "analysis", "viewer", "sim", "mmpr")
LINT = shutil.which("lint-imports", path=str(Path(sys.executable).parent))


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """Module -> the modules of ours it imports anywhere in its text (inside functions too)."""
    files = {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}
    graph = {}
    for name, path in files.items():
        package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = package[:len(package) - node.level + 1] if node.level else []
                module = ".".join(base + ([node.module] if node.module else []))
                found.add(module)
                found |= {f"{module}.{a.name}" for a in node.names if f"{module}.{a.name}" in files}
        graph[name] = {m for m in found if m in files and m != name}
    return graph


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the directed graph, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state and (found := visit(m)):
                return found
        state[n] = 2
        stack.pop()
        return None

    for n in sorted(edges):
        if n not in state and (found := visit(n)):
            return found
    return None


def _collapse(graph: dict[str, set[str]], depth: int, prefix: str = "") -> dict[str, set[str]]:
    def unit(m: str) -> str:
        return ".".join(m.split(".")[:depth])

    out: dict[str, set[str]] = {}
    for a, bs in graph.items():
        if a.startswith(prefix):
            out.setdefault(unit(a), set()).update(unit(b) for b in bs if b.startswith(prefix) and unit(b) != unit(a))
    return out


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_no_import_cycle_between_the_packages():
    graph = import_graph()
    assert {"planner.pipeline", "viewer.scene", "mmpr.plan"} <= set(graph)
    assert "viewer.scene" in graph["mmpr.plan"]  # the graph sees imports inside functions
    assert _cycle(_collapse(graph, 1)) is None


def test_no_import_cycle_between_the_planners_rooms():
    rooms = _collapse(graph := import_graph(), 2, "planner.")
    assert {"planner.model", "planner.checks", "planner.pipeline"} <= set(rooms)
    assert _cycle(rooms) is None, graph


def test_the_planner_is_a_hall_of_rooms():
    top = sorted(p.name for p in (ROOT / "planner").glob("*.py"))
    rooms = sorted(p.parent.name for p in (ROOT / "planner").glob("*/__init__.py"))
    assert len(top) <= 12, top
    assert len(rooms) >= 3, rooms


@pytest.mark.subprocess
@pytest.mark.skipif(LINT is None, reason="import-linter is not installed (pip install -e '.[test]')")
def test_the_import_contracts_hold():
    run = subprocess.run([LINT], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 broken" in run.stdout


@pytest.mark.subprocess
@pytest.mark.skipif(LINT is None, reason="import-linter is not installed (pip install -e '.[test]')")
def test_the_import_linter_sees_a_broken_contract(tmp_path):
    config = tmp_path / "broken.toml"
    config.write_text('[tool.importlinter]\nroot_packages = ["planner"]\n\n'
                      '[[tool.importlinter.contracts]]\nname = "pipeline without the data model"\n'
                      'type = "forbidden"\nsource_modules = ["planner.pipeline"]\n'
                      'forbidden_modules = ["planner.model"]\n')
    run = subprocess.run([LINT, str(config)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode != 0 and "BROKEN" in run.stdout, run.stdout + run.stderr


def _loaded_after(code: str) -> set[str]:
    probe = code + "\nimport sys\nprint('\\n'.join(sorted(sys.modules)))"
    run = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return set(run.stdout.split())


HEAVY = {"ruckig", "planner.optimiser.nlp", "planner.pipeline", "scipy"}


@pytest.mark.subprocess
def test_the_viewer_loads_neither_ruckig_nor_the_nlp():
    modules = sorted(_module_name(p) for p in (ROOT / "viewer").rglob("*.py"))
    loaded = _loaded_after("\n".join(f"import {m}" for m in modules))
    assert set(modules) <= loaded
    assert not loaded & HEAVY, loaded & HEAVY


@pytest.mark.subprocess
def test_the_data_model_loads_neither_ruckig_nor_the_nlp():
    modules = sorted(_module_name(p) for p in (ROOT / "planner" / "model").rglob("*.py"))
    loaded = _loaded_after("\n".join(f"import {m}" for m in modules))
    assert not loaded & HEAVY, loaded & HEAVY


@pytest.mark.subprocess
def test_only_mmpr_sim_loads_mujoco():
    """The other commands and the planner never pay for mujoco; the model's text needs none."""
    assert "mujoco" not in _loaded_after("import mmpr.plan, mmpr.verify, mmpr.view, planner, planner.edge.ros, "
                                         "sim, sim.model, mmpr.sim\nplanner.plan")
    assert "mujoco" in _loaded_after("import sim.playback\nsim.playback.load_model('<mujoco/>')")


@pytest.mark.subprocess
def test_the_public_api_loads_on_first_use():
    import planner

    assert not _loaded_after("import planner") & HEAVY
    loaded = _loaded_after("import planner\nplanner.plan")
    assert {"planner.pipeline", "ruckig"} <= loaded
    for name in planner.__all__:
        assert getattr(planner, name).__name__ == name
    assert set(planner.__all__) <= set(dir(planner))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        planner.nope  # noqa: B018


START_HEAVY = {"numpy", "casadi", "pydantic", "yaml", "kinematics", "planner.edge.scenario", "scipy", "ruckig",
               "concurrent.futures.process", "multiprocessing"}
"""What `mmpr-plan` must not load before it reads a scenario (issue 20, a fast start)."""


@pytest.mark.subprocess
def test_mmpr_plan_loads_the_schema_and_the_planner_only_when_a_scenario_is_read(tmp_path):
    assert not _loaded_after("import mmpr.plan") & START_HEAVY
    helped = _loaded_after("import mmpr.plan, contextlib\nwith contextlib.suppress(SystemExit):\n"
                           "    mmpr.plan.main(['--help'])")
    assert "argparse" in helped and not helped & START_HEAVY, helped & START_HEAVY
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: {l: -1}\n")
    read = _loaded_after(f"import mmpr.plan\nmmpr.plan.main([{str(bad)!r}, '-q'])")
    assert {"pydantic", "planner.edge.scenario"} <= read  # the schema, now that a scenario was read
    # an invalid scenario is refused before anything is planned: no NLP, no Ruckig, no HiGHS (highspy), no SciPy
    assert not read & {"planner.pipeline", "planner.optimiser.nlp", "ruckig", "scipy", "scipy.optimize", "highspy",
                       "concurrent.futures.process"}, read


@pytest.mark.subprocess
def test_a_plan_ruckig_solves_loads_no_nlp():
    """CasADi's NLP (planner.optimiser) is loaded by the first plan that needs it: a cold
    `mmpr-plan` of a scenario Ruckig's shortcut solves pays for none of it."""
    nlp = {"planner.optimiser.nlp", "planner.optimiser.solve", "planner.optimiser.stages"}
    code = ("from planner import plan\nfrom planner.edge.scenario import Scenario\n"
            "robot, req = Scenario.from_yaml({!r}).to_request()\np = plan(robot, req)\n"
            "assert p.status.value == {!r}, p.status\np.trajectory(1e-3)")
    assert not _loaded_after(code.format(str(ROOT / "scenarios" / "four-segments.yaml"), "shortcut")) & nlp
    assert nlp <= _loaded_after(code.format(str(ROOT / "benchmarks" / "problems_hard" / "hard-00.yaml"), "solved"))


def test_the_test_folders_named_after_the_packages_do_not_shadow_them():
    """tests/kinematics, tests/planner, ... are namespace portions on sys.path (the folder of
    tests/conftest.py is): the packages imported are the regular ones of the project."""
    import importlib

    for pkg in PACKAGES:
        assert Path(importlib.import_module(pkg).__file__).resolve() == ROOT / pkg / "__init__.py", pkg


def test_every_test_module_has_a_name_of_its_own():
    """The test folders have no __init__.py: pytest imports each test module by its bare name,
    so two with one name would clash; the helpers of tests/support are imported by bare name too."""
    names = [p.name for p in (ROOT / "tests").rglob("*.py") if ".venv" not in p.parts]
    assert sorted(n for n in set(names) if names.count(n) > 1) == []
    assert not list((ROOT / "tests").rglob("__init__.py"))
