"""The layout of docs/architecture.md, held against the code's imports (every arrow points down).

Reference: the table "what each package may import" of docs/architecture.md; the imports are read
from the source (``ast``), including those inside functions, so a lazy import counts too.
"""

import ast
from pathlib import Path

import smartrotor

PACKAGE = Path(smartrotor.__file__).parent
GROUND = {"errors", "units", "fileio", "yamlload", "_version"}
#: package (or module) -> the smartrotor packages/modules it may import
ALLOWED = {
    "errors": set(),
    "fileio": set(),
    "yamlload": set(),
    "_version": set(),
    "units": {"errors"},
    "config": GROUND,
    "records": GROUND | {"records"},
    "signal": GROUND | {"signal"},
    "physics": GROUND | {"config", "physics"},
    "rig": GROUND | {"config", "physics", "records", "rig"},
    "pipeline": GROUND | {"config", "physics", "records", "signal", "pipeline"},
    "report": GROUND | {"config", "physics", "records", "signal", "pipeline", "report"},
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "smartrotor" and len(parts) > 1:
                out.add(parts[1])
    return out


def _room(path: Path) -> str:
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def test_every_import_points_down():
    problems = []
    for path in sorted(PACKAGE.rglob("*.py")):
        room = _room(path)
        if room not in ALLOWED:         # cli/ and the package face may import anything
            continue
        for target in sorted(_imports(path) - ALLOWED[room] - {room}):
            problems.append(f"{path.relative_to(PACKAGE.parent)} imports smartrotor.{target}")
    assert not problems, "\n".join(problems)


def test_the_solvers_know_no_rotor():
    """physics/solve imports only itself and the ground floor (no rotor, no hinge)."""
    for path in sorted((PACKAGE / "physics" / "solve").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf8"))
        modules = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                   and n.module and n.module.startswith("smartrotor")}
        for module in modules:
            assert (module.startswith("smartrotor.physics.solve")
                    or module.split(".")[1] in GROUND), (path, module)


def test_the_check_can_fail(tmp_path):
    bad = tmp_path / "x.py"
    bad.write_text("def f():\n    from smartrotor.physics.model import predict\n")
    assert _imports(bad) == {"physics"}
    assert "physics" not in ALLOWED["records"]
