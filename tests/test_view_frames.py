"""The 3-D view's fast paths draw what the step log says: the one merged mesh is a selection of the
packed per-block arrays (``viz.blockmesh``), a pole drag's layered stereonet is the full picture,
and the picture left after a drag is the last move's."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from rockslice_gui.core.files.project import run_project
from rockslice_gui.core.geometry.joint import FaceKind
from rockslice_gui.core.rockmass.stereonet import pole_xy
from rockslice_gui.core.slicing.block_shapes import BlockShapes

from helpers import drag_pole, wait_for_result


def _drawn(qtbot, window) -> None:
    view = window.block_view
    qtbot.waitUntil(lambda: not view._beat.isActive())
    view.flush()


def _faces_per_block(window, ids) -> list[int]:
    shapes = window.session.shapes
    return [len(shapes.geometry(b).face_loops) for b in ids]


def test_the_merged_mesh_holds_exactly_the_steps_blocks_after_key_presses(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session, view, player = window.session, window.block_view, window.player
    player.set_animate(False)
    view.options.set(explode=0.2)  # apart: every face of every block is drawn, not only the shell
    player.go_to(0)
    window.activateWindow()  # shortcuts fire in the active window
    qtbot.waitUntil(window.isActiveWindow)
    view.setFocus()
    presses = [Qt.Key.Key_Right] * 12 + [Qt.Key.Key_Left] * 5 + [Qt.Key.Key_Right] * 2
    for step, key in enumerate(presses):
        qtbot.keyClick(view, key)
        _drawn(qtbot, window)
        alive = session.result.blocks.store.alive_after(session.step)
        cells = view.blocks_mesh.cell_data["block"]
        # each block alive after the step (the step log's filter), once per face, in id order
        assert cells.tolist() == np.repeat(alive, _faces_per_block(window, alive)).tolist(), step
    assert session.step == 12 - 5 + 2
    view.options.set(explode=0.0)  # filling the domain: only the faces on its boundary
    _drawn(qtbot, window)
    mesh = view.blocks_mesh
    assert set(mesh.cell_data["block"].tolist()) <= set(session.result.blocks.store.alive_after(session.step))
    assert np.all(mesh.cell_data["kind"] == FaceKind.DOMAIN)
    assert view.plotter.renderer.GetUseFXAA() == view._smoothed  # every render but the rough one smooths


def test_the_stereonet_drawn_in_layers_while_dragging_is_the_whole_picture(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    net = window.stereonet.net
    orientation = window.session.project.joint_sets[1].orientation

    def pixel(fraction: float) -> QPoint:
        dip, direction = orientation["dip"] - 20 * fraction, orientation["dip_direction"] + 30 * fraction
        return net.net_to_widget(*pole_xy(dip, direction, net.projection())).toPoint()

    def picture() -> np.ndarray:
        image = net.grab().toImage()
        image = image.convertToFormat(image.Format.Format_RGB32)
        rows = np.frombuffer(bytes(image.constBits()), dtype=np.uint8)
        return rows.reshape(image.height(), -1)[:, : 4 * image.width()].reshape(image.height(), -1, 4)

    net.set_dragged.disconnect()  # the picture only: no re-slicing under the comparison
    qtbot.mousePress(net, Qt.MouseButton.LeftButton, pos=pixel(0.0))
    for k in range(1, 6):
        qtbot.mouseMove(net, pixel(k / 5))
    assert net._drag is not None and net._drag.moved
    layered = picture().astype(int)  # grab() paints even where the window is not exposed
    assert net._layers is not None, (net._selected, net._drag.index)  # painted from its pictures
    drag, net._drag = net._drag, None  # the same state, painted in full
    whole = picture().astype(int)
    net._drag = drag
    difference = np.abs(layered - whole)[..., :3].sum(axis=2)
    assert difference.max() <= 24  # antialiased edges rounded twice, nothing moved or re-stacked
    assert np.count_nonzero(difference) < 0.005 * difference.size
    qtbot.mouseRelease(net, Qt.MouseButton.LeftButton, pos=pixel(1.0))


def test_after_a_drag_the_views_show_the_last_moves_blocks(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session, net, view = window.session, window.stereonet.net, window.block_view
    drag_pole(qtbot, net, (82, 50), (62, 74), moves=40, pause=3)
    wait_for_result(qtbot, window)
    _drawn(qtbot, window)
    final = session.project.joint_sets[2].orientation
    assert (final["dip"], final["dip_direction"]) == pytest.approx((62, 74), abs=1.5)  # the last move
    fresh = run_project(session.project)
    ids = fresh.blocks.store.alive_after(fresh.last_step)
    expected = np.sort(BlockShapes(fresh).volumes(ids))
    shown = view.frame.moment
    assert shown.step == session.result.last_step
    np.testing.assert_allclose(np.sort(shown.volumes), expected, rtol=1e-9)
    drawn = set(view.blocks_mesh.cell_data["block"].tolist())
    assert drawn <= set(shown.ids.tolist()) and drawn
