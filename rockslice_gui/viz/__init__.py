"""Blocks and joints as pyvista / VTK data sets, and VTK file output (no Qt here).

``meshes`` turns ``BlockGeometry`` (computed after the slicing, section 2.4 of the paper) and
joints into pyvista meshes; ``vtk_export`` writes them as ``.vtu`` / ``.vtm`` for ParaView.

Nothing is re-exported here (so importing ``viz.frame`` does not load pyvista).
"""
