"""The slicing engine: geometry, linear programs, sequential subdivision, project files.

Pure numpy / scipy / highspy: nothing here imports Qt, pyvista or vtk.
"""
