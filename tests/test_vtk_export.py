"""Block and joint meshes, and VTK files read back with pyvista (as ParaView would read them)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

from rockslice_gui.core.geometry.block import Faces, box_faces
from rockslice_gui.core.geometry.joint import FaceKind, Joint, joint_2d, joint_3d
from rockslice_gui.core.geometry.vertices import BlockGeometry, block_geometry, geometry_of
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.viz.meshes import block_mesh, blocks_grid, faces_polydata, joint_polydata
from rockslice_gui.viz.vtk_export import write_vtk

TOL = 1e-9
LOWER = np.zeros(3)
UPPER = np.array([1.0, 2.0, 3.0])


def cut(faces: Faces, normal: list[float], offset: float) -> Faces:
    normal_a = np.asarray(normal, dtype=float)
    length = np.linalg.norm(normal_a)
    joint = Joint(normal=normal_a / length, offset=offset / length, centre=np.zeros(len(normal)))
    return faces.with_joint_face(joint, 1.0)


def diagonal_halves() -> list[BlockGeometry]:
    """The unit cube cut by x + y = 1 (prisms of volume 1/2) and a box corner cut off (47/48)."""
    cube = box_faces(np.zeros(3), np.ones(3))
    return [
        block_geometry(cut(cube, [1, 1, 0], 1.0), np.array([0.25, 0.25, 0.5]), TOL),
        block_geometry(cut(cube, [-1, -1, 0], -1.0), np.array([0.75, 0.75, 0.5]), TOL),
        block_geometry(cut(cube, [1, 1, 1], 2.5), np.full(3, 0.4), TOL),
    ]


def polygons_2d() -> list[BlockGeometry]:
    """A 2 x 1 rectangle, and the triangle (0,0), (2,0), (0,1) of area 1."""
    rectangle = box_faces(np.zeros(2), np.array([2.0, 1.0]))
    triangle = cut(box_faces(np.zeros(2), np.ones(2)).subset(np.array([2, 3])), [0.5, 1.0], 1.0)
    return [
        block_geometry(rectangle, np.array([1.0, 0.5]), TOL),
        block_geometry(triangle, np.array([0.5, 0.25]), TOL),
    ]


def block_data(geometries: list[BlockGeometry]) -> list[dict[str, float | int]]:
    return [
        {"id": 10 + i, "volume": g.volume, "cluster": -1 if i else 4, "boundary": i % 2}
        for i, g in enumerate(geometries)
    ]


def test_block_mesh_is_one_polyhedron_with_the_block_volume() -> None:
    for geometry in diagonal_halves():
        mesh = block_mesh(geometry, 3)
        assert mesh.n_cells == 1
        assert mesh.celltypes.tolist() == [pv.CellType.POLYHEDRON]
        assert mesh.compute_cell_sizes()["Volume"][0] == pytest.approx(geometry.volume, rel=1e-9)
        assert len(mesh.get_cell(0).faces) == len(geometry.face_loops)


def test_block_mesh_2d_is_a_polygon_at_z0() -> None:
    for geometry in polygons_2d():
        mesh = block_mesh(geometry, 2)
        assert mesh.celltypes.tolist() == [pv.CellType.POLYGON]
        np.testing.assert_array_equal(mesh.points[:, 2], 0.0)
        assert mesh.compute_cell_sizes()["Area"][0] == pytest.approx(geometry.volume, rel=1e-9)


def test_block_dimension_must_match_the_grid() -> None:
    with pytest.raises(ValueError, match="3-D block in a 2-D grid"):
        block_mesh(diagonal_halves()[0], 2)


def test_cell_data_keys_must_agree() -> None:
    first, second, _ = diagonal_halves()
    with pytest.raises(ValueError, match="block 1 has cell data keys"):
        blocks_grid([(first, {"id": 0}), (second, {"volume": 1.0})], 3)


def test_write_vtu_and_read_back(tmp_path: Path) -> None:
    geometries = diagonal_halves()
    data = block_data(geometries)
    path = tmp_path / "blocks.vtu"
    write_vtk(path, blocks_grid(list(zip(geometries, data, strict=True)), 3), None)
    grid = pv.read(path)
    assert grid.n_cells == 3
    assert set(grid.celltypes.tolist()) == {pv.CellType.POLYHEDRON}
    for key in ("id", "volume", "cluster", "boundary"):
        np.testing.assert_allclose(grid.cell_data[key], [d[key] for d in data])
    np.testing.assert_allclose(grid.compute_cell_sizes()["Volume"], [g.volume for g in geometries], rtol=1e-9)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocks.vtu"]  # no temporary left behind
    plain = tmp_path / "plain.txt"
    plain.write_text("")
    assert path.stat().st_mode == plain.stat().st_mode  # the usual umask mode, not a temp file's 0600


def test_write_vtu_2d_polygons_keep_their_area(tmp_path: Path) -> None:
    geometries = polygons_2d()
    path = tmp_path / "section.vtu"
    write_vtk(path, blocks_grid(list(zip(geometries, block_data(geometries), strict=True)), 2), None)
    grid = pv.read(path)
    assert grid.celltypes.tolist() == [pv.CellType.POLYGON] * 2
    np.testing.assert_allclose(grid.compute_cell_sizes()["Area"], [2.0, 1.0], rtol=1e-9)
    np.testing.assert_allclose(grid.cell_data["id"], [10, 11])


def test_write_vtm_with_joints_and_overwrite(tmp_path: Path) -> None:
    geometries = diagonal_halves()
    joints = [
        joint_3d(0.0, 0.0, [0.5, 1.0, 1.5], index=3),
        joint_3d(40.0, 200.0, [0.5, 1.0, 1.5], extent={"shape": "square", "length": 0.5}, index=5),
    ]
    path = tmp_path / "out.vtm"
    grid = blocks_grid(list(zip(geometries, block_data(geometries), strict=True)), 3)
    stale = tmp_path / "out" / "stale.vtu"  # an earlier write's leftover must not survive
    stale.parent.mkdir()
    stale.write_text("old")
    for _ in range(2):
        write_vtk(path, grid, joint_polydata(joints, LOWER, UPPER))
    multiblock = pv.read(path)
    assert list(multiblock.keys()) == ["blocks", "joints"]
    blocks = multiblock["blocks"]
    assert blocks.n_cells == 3
    np.testing.assert_allclose(blocks.compute_cell_sizes()["Volume"], [g.volume for g in geometries])
    assert multiblock["joints"].cell_data["joint"].tolist() == [3, 5]
    assert multiblock["joints"].cell_data["kind"].tolist() == [FaceKind.JOINT] * 2
    assert multiblock["joints"].cell_data["kind_name"].tolist() == ["joint"] * 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "out.vtm"]
    assert not stale.exists()


def test_write_vtm_without_joints(tmp_path: Path) -> None:
    geometries = polygons_2d()
    path = tmp_path / "section.vtm"
    write_vtk(path, blocks_grid(list(zip(geometries, block_data(geometries), strict=True)), 2), None)
    multiblock = pv.read(path)
    assert list(multiblock.keys()) == ["blocks"]
    np.testing.assert_allclose(multiblock["blocks"].compute_cell_sizes()["Area"], [2.0, 1.0])


def test_write_rejects_other_extensions(tmp_path: Path) -> None:
    path = tmp_path / "blocks.vtk"
    with pytest.raises(ValueError, match=r"blocks\.vtk.*use \.vtu or \.vtm"):
        write_vtk(path, block_mesh(diagonal_halves()[0], 3), None)
    assert list(tmp_path.iterdir()) == []


def test_persistent_joints_are_clipped_to_the_domain_3d() -> None:
    joints = [
        joint_3d(0.0, 0.0, [0.5, 1.0, 1.5], index=0),  # horizontal: the 1 x 2 section
        joint_3d(30.0, 120.0, [0.5, 1.0, 1.5], index=1),  # crosses the 4 vertical edges only
        joint_3d(90.0, 90.0, [0.5, 1.0, 1.5], index=2),  # vertical, normal along y: 1 x 3
        joint_3d(0.0, 0.0, [0.5, 1.0, 9.0], index=3),  # below the domain: not drawn
    ]
    mesh = joint_polydata(joints, LOWER, UPPER)
    assert mesh.cell_data["joint"].tolist() == [0, 1, 2]
    areas = mesh.compute_cell_sizes()["Area"]
    np.testing.assert_allclose(areas, [2.0, 2.0 / np.cos(np.radians(30.0)), 3.0], rtol=1e-9)
    assert mesh.n_lines == 0


def test_joint_through_box_corners_is_a_triangle() -> None:
    """x + y + z = 1 in the unit cube passes through three corners: each is found on 3 edges."""
    normal = np.ones(3) / np.sqrt(3.0)
    joint = Joint(normal=normal, offset=1.0 / np.sqrt(3.0), centre=np.full(3, 1.0 / 3.0), index=7)
    mesh = joint_polydata([joint], np.zeros(3), np.ones(3))
    assert mesh.n_points == 3
    assert mesh.compute_cell_sizes()["Area"][0] == pytest.approx(np.sqrt(3.0) / 2.0)


def test_non_persistent_joints_use_their_extent() -> None:
    joints = [
        joint_3d(60.0, 10.0, [0.5, 1.0, 1.5], extent={"shape": "rectangle", "length": 0.4, "width": 0.3}),
        joint_3d(20.0, 300.0, [0.5, 1.0, 1.5], extent={"shape": "polygon", "sides": 6, "radius": 0.2}),
    ]
    mesh = joint_polydata(joints, LOWER, UPPER)
    hexagon = 6 * 0.2**2 * np.tan(np.pi / 6)
    np.testing.assert_allclose(mesh.compute_cell_sizes()["Area"], [0.12, hexagon], rtol=1e-9)


def test_joints_2d_are_segments_at_z0() -> None:
    lower, upper = np.zeros(2), np.array([4.0, 2.0])
    joints = [
        joint_2d(0.0, [1.0, 1.0], index=0),  # persistent, horizontal: the full width
        joint_2d(90.0, [1.0, 1.0], index=1),  # persistent, vertical: the full height
        joint_2d(45.0, [2.0, 1.0], length=1.5, index=2, kind=FaceKind.CONSTRUCTION),
    ]
    mesh = joint_polydata(joints, lower, upper)
    assert mesh.n_lines == 3
    assert mesh.faces.size == 0  # no polygons
    np.testing.assert_array_equal(mesh.points[:, 2], 0.0)
    np.testing.assert_allclose(mesh.compute_cell_sizes()["Length"], [4.0, 2.0, 1.5], rtol=1e-9)
    assert mesh.cell_data["kind"].tolist() == [FaceKind.JOINT, FaceKind.JOINT, FaceKind.CONSTRUCTION]


def test_non_persistent_joints_are_clipped_to_the_domain() -> None:
    # a 2 m square in the plane x = 0.5 centred on (0.5, 1, 0.2): its half below z = 0 is cut off
    joint = joint_3d(90.0, 0.0, [0.5, 1.0, 0.2], extent={"shape": "square", "length": 2.0})
    mesh = joint_polydata([joint], LOWER, UPPER)
    assert mesh.compute_cell_sizes()["Area"][0] == pytest.approx(2.0 * 1.2)
    np.testing.assert_allclose(mesh.bounds, [0.5, 0.5, 0.0, 2.0, 0.0, 1.2], atol=1e-12)
    segment = joint_2d(0.0, [3.5, 1.0], length=2.0)  # from x = 2.5 to 4.5 in a box 4 wide
    lines = joint_polydata([segment], np.zeros(2), np.array([4.0, 2.0]))
    assert lines.compute_cell_sizes()["Length"][0] == pytest.approx(1.5)


def test_joints_carry_their_set_and_kind_as_text() -> None:
    joints = [
        joint_3d(0.0, 0.0, [0.5, 1.0, 1.5], index=0, joint_set=1),
        joint_3d(0.0, 0.0, [0.5, 1.0, 2.5], index=1, kind=FaceKind.CONSTRUCTION),
        joint_3d(0.0, 0.0, [0.5, 1.0, 0.5], index=2, kind=FaceKind.BOUNDARY, joint_set=4),
    ]
    mesh = joint_polydata(joints, LOWER, UPPER, {1: "bedding"})
    assert mesh.cell_data["set"].tolist() == [1, -1, 4]
    assert mesh.cell_data["set_name"].tolist() == ["bedding", "", "4"]
    assert mesh.cell_data["kind_name"].tolist() == ["joint", "construction", "boundary"]


def test_faces_of_a_cut_block_name_their_block_joint_and_set() -> None:
    cube = box_faces(np.zeros(3), np.ones(3))
    joint = joint_3d(0.0, 0.0, [0.5, 0.5, 0.25], index=7, joint_set=0)
    result = slice_blocks(cube, [joint], SliceSettings(mode="persistent"))
    blocks = [(block, geometry_of(block, result.tolerances)) for block in result.final_blocks()]
    mesh = faces_polydata(blocks, [joint], {0: "bedding"})
    assert mesh.cell_data["block"].tolist() == [1, 2]  # the domain's faces are left out
    assert mesh.cell_data["joint"].tolist() == [7, 7]
    assert mesh.cell_data["set_name"].tolist() == ["bedding", "bedding"]
    np.testing.assert_allclose(mesh.compute_cell_sizes()["Area"], [1.0, 1.0])
    np.testing.assert_allclose(mesh.points[:, 2], 0.25)
