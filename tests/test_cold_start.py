"""What a ``rockslice slice`` process loads: only what its command needs, all of it before slicing.

Each test runs a fresh interpreter (``sys.modules`` and numba's loaded machine code are per
process): a process is what the user starts, and what this module checks.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def _in_a_new_process(code: str) -> dict:
    completed = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=300
    )
    assert completed.returncode == 0, completed.stderr
    return json.loads(completed.stdout.splitlines()[-1])


def test_a_slice_that_writes_nothing_loads_neither_the_geometry_nor_scipys_spatial_optimize_or_vtk():
    code = f"""
import contextlib, io, json, sys
from rockslice_gui.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    status = main(["slice", {str(SAMPLES / "hudson-limestone-3d.rockslice.json")!r}, "--quiet"])
heavy = ["scipy.spatial", "scipy.optimize", "rockslice_gui.core.geometry.polytope_kernel", "pyvista", "vtk"]
print(json.dumps({{"status": status, "loaded": [name for name in heavy if name in sys.modules]}}))
"""
    assert _in_a_new_process(code) == {"status": 0, "loaded": []}


def test_every_kernel_signature_a_slice_calls_is_loaded_at_import_not_during_the_slice():
    """numba keeps one machine code per argument types: a type the ``_load`` calls at import did
    not use is loaded (or compiled) during the first slice, inside the time it reports."""
    samples = [
        SAMPLES / name
        for name in (
            "hudson-limestone-3d.rockslice.json",  # non-persistent, held to compartments
            "kim-tunnel-2d.rockslice.json",  # 2-D, min-size, construction joints, excavation
        )
    ]
    code = f"""
import json
from numba.core.registry import CPUDispatcher
from rockslice_gui.core.files.project import load_project, run_project, with_settings
from rockslice_gui.core.lp import culling, filters, kernel

def signatures():
    return {{f"{{m.__name__}}.{{n}}": len(f.signatures) for m in (culling, filters, kernel)
             for n, f in vars(m).items() if isinstance(f, CPUDispatcher) and f.signatures}}

before = signatures()
for path in {[str(s) for s in samples]!r}:
    project = load_project(path)
    for mode in ("persistent", "non-persistent", "min-size"):
        run_project(with_settings(project, {{"mode": mode}}))
print(json.dumps({{"before": before, "after": signatures()}}))
"""
    counts = _in_a_new_process(code)
    assert counts["before"] and counts["after"] == counts["before"]
