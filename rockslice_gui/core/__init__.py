"""The slicing engine, in rooms named for the parts of the method (docs/architecture.md).

From the top down, each room imports only the rooms below it (an import-linter contract in
pyproject.toml, checked by tests/test_core_is_pure.py):

1. ``editing``    — the open document, its undoable edits, re-slicing after an edit, the step story
2. ``files``      — everything read from or written to disk: project, blocks and joints files
3. ``rockmass``   — joint sets and their joints, distributions, intensity, stereonet math
4. ``stability``  — contacts, removability, failure modes and factors of safety of the final blocks
5. ``slicing``    — sequential subdivision and its record: store, batch, slicer, step log, result
6. ``lp``         — every LP of the method: written out, HiGHS, the compiled kernel, culling
7. ``geometry``   — orientation, joints, blocks as faces, clipping, tolerances, vertices
8. ``validation`` — the one input error, the limits, the field readers

Pure numpy / scipy / highspy / numba: nothing here imports Qt, pyvista or vtk. The rooms re-export
nothing: a name is imported from the module that defines it.
"""
