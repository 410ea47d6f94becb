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
