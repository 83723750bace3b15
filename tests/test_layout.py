"""The package's layout promises: the vehicle travels with the work, one controller
registry, one list of run metrics, one validation vocabulary, no import circles."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.design import _registry as registry
from lvctrl.design._controllers import build_controller, design_plant, isolator_stiffness
from lvctrl.design._files import design_to_toml, parse_design
from lvctrl.sim._loops.axial import AxialModel
from lvctrl.sim._metrics.metrics import RUN_METRICS, change_key
from lvctrl.studies._comparison import csv_columns
from lvctrl.studies._runs import Execution, Run

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def heavy():
    # a 3000 kg payload instead of the thesis's 1780 kg (sub-component unchanged)
    veh = lvctrl.load_vehicle()
    return veh.replace(payload=dataclasses.replace(veh.payload, mass_kg=3000.0))


def test_lqg_is_designed_on_the_vehicle_it_flies(heavy):
    d = lvctrl.load_design(ROOT / "designs" / "lqg_32hz.toml", heavy)
    # independent: control.lqr / control.lqe through the builder, on the heavy plant
    plant = design_plant(d, vehicle=heavy)
    ref = registry.lqg_controller(plant, d.controller, d.sensor.output)
    flown = AxialModel(d, heavy).controller
    np.testing.assert_allclose(flown.A, ref.A, rtol=1e-9, atol=1e-9 * np.abs(ref.A).max())
    np.testing.assert_allclose(flown.B, ref.B, rtol=1e-9, atol=1e-12)
    thesis = build_controller(d)
    # and it is not the thesis vehicle's controller (the bug this guards against)
    assert np.max(np.abs(thesis.A - flown.A)) > 1e-3 * np.abs(flown.A).max()


def test_ppf_gain_scales_with_the_vehicle_payload(heavy):
    d = lvctrl.load_design(ROOT / "designs" / "ppf_thesis_32hz.toml", heavy)
    # k_IP = m_P (2 pi f)^2 on the payload component (the 1 kg sub-component left out):
    # 2999 kg here, 1779 kg on the thesis vehicle (Table 1's 1780 kg satellite)
    k_heavy = isolator_stiffness(d, heavy)
    assert k_heavy == pytest.approx(2999.0 * (2 * np.pi * 32.0) ** 2, rel=1e-12)
    flown = AxialModel(d, heavy).controller
    ref = registry.ppf_controller(d.controller, k_heavy, d.sensor.output)
    np.testing.assert_allclose(flown.C, ref.C, rtol=1e-12)
    thesis = AxialModel(d, lvctrl.load_vehicle()).controller
    nz = thesis.C != 0  # the filter rates carry no gain
    np.testing.assert_allclose(flown.C[nz] / thesis.C[nz], 2999.0 / 1779.0, rtol=1e-12)


def test_verify_on_a_vehicle_uses_its_controller(heavy):
    from lvctrl.flight._integrate import fly
    from lvctrl.sim._engine.samples import noise_draws
    from lvctrl.sim._verification.flying import simulate_design

    d = lvctrl.load_design(ROOT / "designs" / "lqg_32hz.toml", heavy)
    res = lvctrl.verify(d, span_s=(26.0, 27.0), vehicle=heavy, lateral=False)
    flight = fly(heavy, t_end=27.1)
    ctrl = registry.lqg_controller(design_plant(d, vehicle=heavy), d.controller, d.sensor.output)
    rec = simulate_design(d, flight, noise_draws(10400, 10800, 0, None), 26.0, controller=ctrl)
    np.testing.assert_allclose(res.records.actuator_n, rec["actuator_n"], rtol=1e-9, atol=1e-9)


def test_every_controller_type_round_trips_through_its_registry_entry():
    # each registered type is read back from the text its writer made
    assert set(registry.CONTROLLER_TYPES) == {"none", "pid", "ppf", "lqr", "lqg", "statespace"}
    for path in sorted((ROOT / "designs").glob("*.toml")):
        d = lvctrl.load_design(path)
        again = parse_design(__import__("tomllib").loads(design_to_toml(d)), "x")
        assert again.controller == d.controller and again.lateral == d.lateral
        entry = registry.controller_type(d.controller_type)
        assert d.sensor.kind in entry.sensors
        assert (d.controller is None) == (entry.spec is None)
    with pytest.raises(ValueError, match="controller type: got 'hinf'; allowed: none, pid, ppf, lqr, lqg, statespace"):
        registry.controller_type("hinf")


def test_run_metrics_make_the_result_the_table_and_the_csv():
    res = lvctrl.verify(ROOT / "designs" / "passive_30hz.toml", span_s=(50.0, 51.0))
    columns = csv_columns()
    for m in RUN_METRICS:
        if m.axis == "axial":
            assert getattr(res, m.name) == res.metrics[m.name], m.name
        assert m.name in columns and f"{m.name}_ci95" in columns
        if m.paired:
            assert change_key(m, "baseline") in columns
    # the lateral summary's numbers come from the same list
    from lvctrl.sim._metrics.metrics import run_metrics

    lat = run_metrics(res.lateral.record, 9.81, "lateral")
    assert lat["peak_payload_top_m"] == res.lateral.peak_payload_top_m
    assert lat["lateral_actuator_rms_n"] == res.lateral.actuator_rms_n == 0.0


@pytest.mark.parametrize("call, message", [
    (lambda: lvctrl.plant_at(27.0, isolator_hz=-1.0), r"^isolator_hz: got -1.0; allowed: "),
    (lambda: lvctrl.plant_at(27.0, damping_ratio=1.5), r"^damping_ratio: got 1.5; allowed: \[0, 1\)"),
    (lambda: lvctrl.plant_at(900.0), r"^t: got 900 s, outside the flight; allowed: "),
    (lambda: lvctrl.fly(t_end=-1.0), r"^t_end: got -1.0; allowed: "),
    (lambda: lvctrl.verify(ROOT / "designs" / "baseline.toml", span_s=(0, 0.001)),
     r"^span_s: got \(0, 0.001\); allowed: times on the 0.0025 s noise sample grid"),
])
def test_one_validation_vocabulary(call, message):
    # every argument error reads "<name>: got <value>; allowed: <what>"
    with pytest.raises(ValueError, match=message):
        call()


def test_no_import_circles_and_no_private_names_across_modules():
    tool = ROOT.parent / "shared" / "tools" / "import-graph.py"
    if not tool.is_file():
        pytest.skip("shared/tools/import-graph.py is not beside this checkout")
    out = subprocess.run([sys.executable, str(tool), str(ROOT / "src")], capture_output=True,
                         text=True, check=True).stdout
    assert "circles: 0" in out
    assert "underscore names taken from another module: 0" in out


#: the wings in the order they may import: each only those before it (or itself); the leaves
#: (validation, outputs, startup, version, blas, external, lazy, kept, provenance, plotting) import none of
#: the wings; __main__, the console script's module, is the top
WING_ORDER = ["errors", "_validation", "_outputs", "_startup", "_version", "_blas", "_external", "_lazy", "_kept",
              "_provenance", "plotting", "model", "flight", "design", "sim", "studies", "_designer_widget",
              "_interactive", "_caches", "_commands", "_cli", "__main__"]
LEAVES = ("errors", "_validation", "_outputs", "_startup", "_version", "_blas", "_external", "_lazy", "_kept",
          "_provenance", "plotting")


def _lvctrl_imports(path: Path, package_root: Path) -> list[tuple[int, str]]:
    """(line, lvctrl module) of every import in ``path``, read from its syntax tree: relative
    imports resolved against the file's package (``from .. import x``, ``from .m import y``,
    inside functions too), absolute ``lvctrl.`` ones as written."""
    import ast

    rel = path.relative_to(package_root)
    package = ["lvctrl", *rel.parts[:-1]]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [f"{mod}.{a.name}" for a in node.names]
            else:
                names = [node.module or ""]
            out += [(node.lineno, n) for n in names if n == "lvctrl" or n.startswith("lvctrl.")]
        elif isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names if a.name.startswith("lvctrl.")]
    return out


def _wing(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def test_the_import_reader_resolves_relative_imports(tmp_path):
    # the cases a regex misses: "from .. import x", a bare "from . import y", imports in functions
    pkg = tmp_path / "lvctrl" / "sim"
    pkg.mkdir(parents=True)
    (pkg / "m.py").write_text("from .. import plotting\nfrom . import engine\n\n\ndef f():\n"
                              "    from ..studies import runs\n")
    got = sorted(m for _, m in _lvctrl_imports(pkg / "m.py", tmp_path / "lvctrl"))
    assert got == ["lvctrl.plotting", "lvctrl.sim.engine", "lvctrl.studies"]


def test_wings_import_only_downwards():
    # model < flight < design < sim < studies < designer < cli; validation, outputs, blas,
    # external, lazy, kept, provenance and plotting are leaves
    src = ROOT / "src" / "lvctrl"
    for path in src.rglob("*.py"):
        rel = path.relative_to(src)
        wing = rel.parts[0].removesuffix(".py")
        if wing in ("__init__", "data"):
            continue
        for line, module in _lvctrl_imports(path, src):
            target = _wing(module)
            if target in (None, "__init__"):
                continue
            if not ((src / target).is_dir() or (src / f"{target}.py").is_file()):
                continue  # "from . import __version__": a name of the package, not a wing
            assert target in WING_ORDER, f"{rel}:{line} imports {module}, a wing the order does not know"
            assert WING_ORDER.index(target) <= WING_ORDER.index(wing), f"{rel}:{line} imports {target}"
            if wing in LEAVES:  # a leaf may keep values for the session (_kept, which imports nothing of lvctrl)
                assert target in (wing, "_outputs", "errors", "_kept"), f"{rel}:{line} is a leaf but imports {target}"
            assert wing != "_kept", f"{rel}:{line}: _kept imports {target}; allowed: nothing of lvctrl"


def test_one_call_clears_every_cache_and_no_number_moves(tmp_path, monkeypatch):
    from lvctrl.flight import _integrate as integrate
    from lvctrl.sim._engine import edges
    from lvctrl.sim._verification import flying

    monkeypatch.setenv("LVCTRL_CACHE_DIR", str(tmp_path))
    design = ROOT / "designs" / "pid_32hz.toml"
    warm = lvctrl.verify(design, span_s=(20.0, 21.0))
    assert edges._EDGE_CACHE and flying._SHARED  # noqa: SLF001 - reading what the call must clear
    integrate.fly(t_end=30.0)  # a flight into the (temporary) disk cache
    assert list(tmp_path.glob("flight-*.npz"))
    n = lvctrl.clear_caches(disk=True)
    assert n > 5 and not edges._EDGE_CACHE and not flying._SHARED  # noqa: SLF001
    assert not list(tmp_path.glob("flight-*.npz"))
    assert integrate.fly.__module__ == "lvctrl.flight._integrate"
    cold = lvctrl.verify(design, span_s=(20.0, 21.0))
    for key in ("payload_rms_g", "sub_rms_g", "actuator_rms_n"):
        assert getattr(cold, key) == getattr(warm, key), key
    assert cold.lateral.peak_payload_top_m == warm.lateral.peak_payload_top_m


FACES = ("lvctrl", "lvctrl.model", "lvctrl.flight", "lvctrl.design", "lvctrl.sim", "lvctrl.studies")


def _numpydoc_sections(doc: str) -> dict:
    """A numpydoc docstring's sections: title -> its lines (a title is a line over dashes)."""
    lines = (doc or "").splitlines()
    out, title = {}, None
    for i, line in enumerate(lines):
        if i + 1 < len(lines) and line.strip() and set(lines[i + 1].strip()) == {"-"} \
                and len(lines[i + 1].strip()) == len(line.strip()):
            title = line.strip()
            out[title] = []
        elif title is not None and not (set(line.strip()) == {"-"} and out[title] == []):
            out[title].append(line)
    return out


def _documented_parameters(doc: str, section: str = "Parameters") -> set:
    """The names a numpydoc section (Parameters, or Attributes) documents (``a, b : float``
    documents both)."""
    names = set()
    for line in _numpydoc_sections(doc).get(section, []):
        if line and not line[0].isspace():
            for part in line.split(" : ")[0].split(","):
                names.add(part.strip().lstrip("*"))
    return names


def _face_functions() -> list:
    """(face, name, function) of every public function of the documented API (lvctrl's names
    and each wing's ``__all__``)."""
    import importlib
    import inspect

    out = []
    for face in FACES + ("lvctrl.plotting",):
        mod = importlib.import_module(face)
        out += [(face, name, getattr(mod, name)) for name in mod.__all__ if inspect.isfunction(getattr(mod, name))]
    return out


def test_the_documented_face_documents_every_parameter():
    # issue 23: every public function of the documented API (lvctrl's names and each wing's
    # __all__) has a numpydoc Parameters entry for each of its parameters and a Returns section
    # (unless it returns None); counted here, and the count printed
    import inspect

    functions = {f"{f.__module__}.{f.__qualname__}": f for _, _, f in _face_functions()}
    assert len(functions) >= 70  # the face as it stands: 75 functions
    lacking = []
    for qualname, f in sorted(functions.items()):
        sig = inspect.signature(f)
        wanted = [p.name for p in sig.parameters.values()
                  if p.kind not in (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)]
        doc = inspect.getdoc(f)
        missing = [p for p in wanted if p not in _documented_parameters(doc)]
        if missing:
            lacking.append(f"{qualname}: no Parameters entry for {', '.join(missing)}")
        if sig.return_annotation not in ("None", None) and "Returns" not in _numpydoc_sections(doc):
            lacking.append(f"{qualname}: no Returns section")
    print(f"{len(functions)} public functions, {sum(len(inspect.signature(f).parameters) for f in functions.values())} "
          "parameters")
    assert not lacking, lacking


#: the most keyword parameters a public entry point takes (issue 23: "about ten"; the engine's,
#: the search's and the shock band's options are grouped in EngineOptions, SearchOptions, ShockBand)
MAX_KEYWORDS = 10


def test_no_public_entry_point_takes_more_than_about_ten_keywords():
    import inspect

    counts = {f"{face}.{name}": sum(p.kind == p.KEYWORD_ONLY or p.default is not p.empty
                                    for p in inspect.signature(f).parameters.values())
              for face, name, f in _face_functions()}
    assert counts["lvctrl.verify"] >= 5 and counts["lvctrl.tune"] >= 5  # the counter counts
    over = {k: n for k, n in counts.items() if n > MAX_KEYWORDS}
    assert not over, over


def test_grouped_options_are_checked_where_they_are_made():
    from lvctrl.sim._engine.options import Controllers, EarlyStop, EngineOptions, engine_options
    from lvctrl.studies._search import SearchOptions

    assert engine_options(None) == EngineOptions()
    assert engine_options(EngineOptions(points_per_hold=8)).points_per_hold == 8
    for make, message in ((lambda: EngineOptions(max_block_s=-1.0), r"max_block_s: got -1.0; allowed: a finite"),
                          (lambda: EngineOptions(points_per_hold=3), r"points_per_hold: got 3; allowed: 1, 2, 4"),
                          (lambda: engine_options({"points_per_hold": 8}), r"engine: got \{'points_per_hold': 8\}; "
                                                                             r"allowed: an EngineOptions or None"),
                          (lambda: engine_options(8), r"engine: got 8; allowed: an EngineOptions"),
                          (lambda: Controllers(computation_delay=1), r"computation_delay: got 1; allowed: True"),
                          (lambda: Execution(workers=0), r"workers: got 0; allowed: an integer >= 1"),
                          (lambda: Controllers(feedback="up"), r"feedback: got 'up'; allowed: 'negative', 'positive'"),
                          (lambda: EarlyStop(saturated_holds=-1), r"saturated_holds: got -1; allowed: None or a count"),
                          (lambda: EarlyStop(abandon=3), r"abandon: got 3; allowed: None or a callable"),
                          (lambda: Run(None, 3, (0.0, 1.0)), r"seeds: got 3; allowed: a non-empty tuple of seed"),
                          (lambda: SearchOptions(rng=-1), r"rng: got -1; allowed: a numpy.random.Generator")):
        with pytest.raises(ValueError, match=message):
            make()
    with pytest.raises(ValueError, match=r"controller: got 'pid'; allowed: a python-control system, a Controllers"):
        lvctrl.verify(ROOT / "designs" / "pid_32hz.toml", controller="pid", span_s=(20.0, 20.5))


def test_the_sections_reader_finds_what_it_should():
    # the reader above, on a docstring whose answer is known (so that the face test can fail)
    doc = "Text.\n\nParameters\n----------\na, b : float\n    Two.\nc\n    One.\n\nReturns\n-------\nint\n"
    assert _documented_parameters(doc) == {"a", "b", "c"}
    assert "Returns" in _numpydoc_sections(doc) and _documented_parameters("No sections.") == set()


def test_each_wing_offers_its_vocabulary_and_no_name_shadows_a_module():
    # issue 23: ``from lvctrl.design import Design`` and the like; a wing's name is never one of
    # its modules (``lvctrl.studies._compare`` is the module, the function is lvctrl.compare)
    import importlib
    import pkgutil

    for face in FACES[1:]:
        mod = importlib.import_module(face)
        modules = {m.name for m in pkgutil.iter_modules(mod.__path__)}
        assert mod.__all__ and not set(mod.__all__) & modules, face
        for name in mod.__all__:
            assert getattr(mod, name) is not None, f"{face}.{name}"
    import types

    import lvctrl.studies._compare as comparison

    assert isinstance(comparison, types.ModuleType) and lvctrl.compare is comparison.compare


def test_no_documented_parameter_goes_unused():
    # read from the syntax tree: a parameter a function's numpydoc "Parameters" section
    # documents is read somewhere in its body (a parameter that does nothing is a lie to its
    # caller); bodies that only raise or pass (an interface) are skipped
    import ast
    import re

    unused = []
    for path in sorted((ROOT / "src" / "lvctrl").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            m = re.search(r"^Parameters\n-{3,}\n(.*?)(?:\n\n[A-Z][a-z]+\n-{3,}|\Z)", ast.get_docstring(node) or "",
                          re.S | re.M)
            body = [b for b in node.body if not (isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant))]
            if not m or all(isinstance(b, (ast.Raise, ast.Pass)) for b in body):
                continue
            documented = {n.strip().lstrip("*") for line in m.group(1).splitlines() if not line.startswith(" ")
                          for n in line.partition(":")[0].split(",")}
            a = node.args
            params = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs + [p for p in (a.vararg, a.kwarg) if p]]
            read = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
            unused += [f"{path.relative_to(ROOT)}:{node.lineno} {node.name}({p})" for p in params
                       if p in documented and p not in ("self", "cls") and p not in read]
    assert not unused, unused


#: the public modules: the top level, the wings' faces, the errors; everything else is behind an
#: underscore (issue 36: each public name importable one way, so a module can be renamed)
PUBLIC_MODULES = ("lvctrl", "lvctrl.model", "lvctrl.flight", "lvctrl.design", "lvctrl.sim", "lvctrl.studies",
                  "lvctrl.plotting", "lvctrl.errors")


def test_every_module_but_the_faces_is_private():
    import pkgutil

    modules = [m.name for m in pkgutil.walk_packages(lvctrl.__path__, "lvctrl.")]
    public = [m for m in modules if not any(part.startswith("_") for part in m.split("."))]
    assert len(modules) > 80 and sorted(public) == sorted(PUBLIC_MODULES[1:]), public


def test_each_public_name_is_importable_one_way():
    # every lvctrl function, class and table a public module offers (dir(), which is what
    # "from lvctrl.x import name" reaches), counted over all public modules: each object is
    # reached by one dotted path (the verbs at the top, the nouns in their wing)
    import importlib
    import types

    def ours(value):
        if isinstance(value, types.ModuleType):
            return False
        module = getattr(value, "__module__", None) or ""
        return module.startswith("lvctrl") or isinstance(value, (tuple, dict, list, frozenset))

    paths: dict[int, list[str]] = {}
    for name in PUBLIC_MODULES:
        mod = importlib.import_module(name)
        for attr in dir(mod):
            value = getattr(mod, attr)
            if not attr.startswith("_") and ours(value):
                paths.setdefault(id(value), []).append(f"{name}.{attr}")
    twice = sorted(p for p in paths.values() if len(p) > 1)
    assert len(paths) > 150 and not twice, twice
    # the counter can fail: the same function offered twice is found
    assert "lvctrl.verify" in {p for ps in paths.values() for p in ps}


#: the simulation wing's rooms in the order they may import (issue 36: the engine and its
#: kernels; the records' metrics; the loops a model offers; verification and its results)
SIM_ROOMS = ["_engine", "_metrics", "_loops", "_verification"]


def test_the_simulation_rooms_import_only_downwards():
    src = ROOT / "src" / "lvctrl"
    seen = set()
    for path in (src / "sim").rglob("*.py"):
        rel = path.relative_to(src / "sim")
        if len(rel.parts) == 1:
            continue  # the face
        room = rel.parts[0]
        assert room in SIM_ROOMS, f"sim/{rel} is in no room the order knows"
        seen.add(room)
        for line, module in _lvctrl_imports(path, src):
            parts = module.split(".")
            if parts[:2] == ["lvctrl", "sim"] and len(parts) > 2:
                assert SIM_ROOMS.index(parts[2]) <= SIM_ROOMS.index(room), f"sim/{rel}:{line} imports {module}"
    assert seen == set(SIM_ROOMS)


def _documented_fields(cls) -> tuple[list, list]:
    """(fields, undocumented) of a face dataclass: a field is documented by its class's
    numpydoc Attributes (or Parameters) section, or by a ``#:`` comment just above it in the
    class body (fields a subclass inherits are its base's)."""
    import dataclasses
    import inspect

    doc = inspect.getdoc(cls) or ""
    named = _documented_parameters(doc, "Attributes") | _documented_parameters(doc)
    import textwrap

    lines = textwrap.dedent(inspect.getsource(cls)).splitlines()
    own, missing = [], []
    for f in dataclasses.fields(cls):
        at = [i for i, line in enumerate(lines) if line.startswith(f"    {f.name}:")]
        if not at:
            continue  # inherited
        own.append(f.name)
        if f.name not in named and not lines[at[0] - 1].lstrip().startswith("#:"):
            missing.append(f.name)
    return own, missing


def test_every_face_class_documents_its_fields_and_methods():
    # issue 36: every public class of the faces documents each field (with its unit) and each
    # public method its parameters and what it returns; counted here, and the counts printed
    import dataclasses
    import importlib
    import inspect

    classes = {}
    for face in FACES + ("lvctrl.plotting",):
        mod = importlib.import_module(face)
        for name in mod.__all__:
            value = getattr(mod, name)
            if inspect.isclass(value) and value.__module__.startswith("lvctrl"):
                classes[f"{value.__module__}.{value.__qualname__}"] = value
    lacking, n_fields, n_methods = [], 0, 0
    for qualname, cls in sorted(classes.items()):
        if not inspect.getdoc(cls):
            lacking.append(f"{qualname}: no docstring")
        if dataclasses.is_dataclass(cls):
            own, missing = _documented_fields(cls)
            n_fields += len(own)
            lacking += [f"{qualname}.{f}: undocumented field" for f in missing]
        for mname, method in vars(cls).items():
            if mname.startswith("_") or not inspect.isfunction(method):
                continue
            n_methods += 1
            sig = inspect.signature(method)
            doc = method.__doc__ and inspect.cleandoc(method.__doc__)  # its own, not a base's
            if not doc:
                lacking.append(f"{qualname}.{mname}: no docstring")
                continue
            wanted = [p.name for p in list(sig.parameters.values())[1:]
                      if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
            missing = [p for p in wanted if p not in _documented_parameters(doc)]
            if missing:
                lacking.append(f"{qualname}.{mname}: no Parameters entry for {', '.join(missing)}")
            if sig.return_annotation not in ("None", None, sig.empty) and "Returns" not in _numpydoc_sections(doc):
                lacking.append(f"{qualname}.{mname}: no Returns section")
    print(f"{len(classes)} public classes, {n_fields} fields, {n_methods} public methods")
    assert len(classes) >= 50 and n_fields >= 300 and n_methods >= 130  # the face as it stands: 57, 408, 140
    assert not lacking, lacking


def test_the_fields_reader_finds_what_it_should():
    # the reader above, on a class whose answer is known (so that the face test can fail)
    import dataclasses

    @dataclasses.dataclass
    class Known:
        """Text.

        Attributes
        ----------
        a, b : float
            Two.
        """

        a: float
        b: float
        #: documented here
        c: float
        d: float

    assert _documented_fields(Known) == (["a", "b", "c", "d"], ["d"])
