"""Blocks and joints as pyvista / VTK data sets, and VTK file output (no Qt here).

``meshes`` turns ``BlockGeometry`` (computed after the slicing, section 2.4 of the paper) and
joints into pyvista meshes; ``vtk_export`` writes them as ``.vtu`` / ``.vtm`` for ParaView.
"""

from .meshes import block_mesh, blocks_grid, drawn_joints, faces_polydata, joint_polydata
from .vtk_export import write_result_vtk, write_vtk

__all__ = [
    "block_mesh",
    "blocks_grid",
    "drawn_joints",
    "faces_polydata",
    "joint_polydata",
    "write_result_vtk",
    "write_vtk",
]
