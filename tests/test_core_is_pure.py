"""rockslice_gui.core must import numpy, scipy and highspy only: never Qt, pyvista or vtk."""

import pkgutil
import subprocess
import sys

import rockslice_gui.core


def test_core_imports_no_gui_or_vtk():
    modules = [f"rockslice_gui.core.{m.name}" for m in pkgutil.iter_modules(rockslice_gui.core.__path__)]
    assert len(modules) >= 10
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in modules)
        + "gui = {'PySide6', 'pyvista', 'pyvistaqt', 'vtk', 'vtkmodules', 'PyQt5', 'PyQt6', 'qtpy'}\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in gui)\n"
        "print(','.join(bad))\n"
    )
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert output.stdout.strip() == ""


def _core_imports() -> dict[str, set[str]]:
    """Each core module's imports of other core modules, wherever they stand in the file."""
    import ast
    from pathlib import Path

    folder = Path(rockslice_gui.core.__file__).parent
    names = {path.stem for path in folder.glob("*.py")} - {"__init__"}
    graph: dict[str, set[str]] = {}
    for name in names:
        tree = ast.parse((folder / f"{name}.py").read_text(encoding="utf-8"))
        found = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                found |= {node.module} if node.module else {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("rockslice_gui.core."):
                found.add(node.module.split(".")[2])
        graph[name] = found & names
    return graph


def test_core_modules_import_one_way():
    """No circle among core's modules (DESIGN.md section 2): each stands on those below it."""
    graph = _core_imports()
    assert graph["slicer"] >= {"parallel", "subdivision"} and "slicer" not in graph["parallel"]
    state: dict[str, str] = {}

    def visit(name: str, path: list[str]) -> None:
        state[name] = "open"
        for other in sorted(graph[name]):
            assert state.get(other) != "open", " -> ".join([*path, name, other])
            if other not in state:
                visit(other, [*path, name])
        state[name] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [])
