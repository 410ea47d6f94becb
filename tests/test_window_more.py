"""The window's stereonet, files and exports, driven through the real widgets."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import pyvista as pv
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QMessageBox
from test_classroom import _menu_action

from rockslice_gui.bundled import samples
from rockslice_gui.core.editing import edits
from rockslice_gui.core.files.project import load_project, run_project
from rockslice_gui.core.files.statistics import block_statistics
from rockslice_gui.core.rockmass.stereonet import pole_xy

from helpers import SAMPLES, open_an_edited_copy, wait_for_result


def _pole_pixel(net, dip: float, dip_direction: float) -> QPoint:
    return net.net_to_widget(*pole_xy(dip, dip_direction, net.projection())).toPoint()


def _drag(qtbot, widget, start: QPoint, end: QPoint, steps: int = 16) -> None:
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for k in range(1, steps + 1):
        qtbot.mouseMove(widget, start + (end - start) * (k / steps))
        qtbot.wait(15)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=end)


def test_clicking_a_pole_selects_the_set_in_the_table_and_the_reverse(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    net = window.stereonet.net
    table = window.sets_panel.table
    qtbot.mouseClick(net, Qt.MouseButton.LeftButton, pos=_pole_pixel(net, 82, 50))  # set 3's mean
    assert window.session.selection.joint_set == 2
    assert table.selectionModel().currentIndex().row() == 2
    assert window.sets_panel.up.isEnabled() and window.sets_panel.down.isEnabled()
    index = table.model().index(0, 0)
    qtbot.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=table.visualRect(index).center())
    assert window.session.selection.joint_set == 0 and net.selected_set() == 0


def test_dragging_a_mean_pole_changes_the_set_and_the_blocks_follow(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session, net = window.session, window.stereonet.net
    before = len(session.result.final_blocks())
    volumes_before = sorted(
        round(session.shapes.geometry(b.id).volume, 6) for b in session.result.final_blocks()
    )
    _drag(qtbot, net, _pole_pixel(net, 82, 50), _pole_pixel(net, 60, 70))
    dragged = session.project.joint_sets[2].orientation
    assert dragged["dip"] == pytest.approx(60, abs=1.0) and dragged["dip_direction"] == pytest.approx(
        70, abs=1.5
    )
    wait_for_result(qtbot, window)
    after = len(session.result.final_blocks())
    assert after == len(run_project(session.project).final_blocks())
    volumes = sorted(round(session.shapes.geometry(b.id).volume, 6) for b in session.result.final_blocks())
    assert volumes != volumes_before  # set 3's joints now cut other blocks
    assert window.status.labels["blocks"].text() == f"{after} blocks"
    model = window.sets_panel.model
    assert model.data(model.index(2, model.column("dip"))) == f"{dragged['dip']:g}°"
    assert window.undo_action.text() == "Undo drag pole of set 3"
    window.undo_action.trigger()
    assert session.project.joint_sets[2].orientation == {"dip": 82, "dip_direction": 50}
    wait_for_result(qtbot, window)
    assert len(session.result.final_blocks()) == before


def test_a_bad_file_gets_the_loaders_message_in_a_dialog(open_window, qtbot, monkeypatch, tmp_path):
    window = open_window("classroom-2d")
    bad = tmp_path / "bad.rockslice.json"
    tree = json.loads((SAMPLES / "classroom-2d.rockslice.json").read_text())
    tree["joints"][2]["angle"] = 190
    bad.write_text(json.dumps(tree))
    shown: list[str] = []
    monkeypatch.setattr(QMessageBox, "warning", lambda parent, title, text: shown.append(text))
    assert not window.files.open_path(bad)
    assert shown == [f"{bad}: joints[2].angle: 190 is not in [0, 180)"]
    assert window.session.document.source == "classroom-2d.rockslice.json"


def test_the_samples_menu_opens_every_sample_as_a_copy(open_window, qtbot, monkeypatch, tmp_path):
    window = open_window("classroom-2d")
    titles = [action.text() for action in window.files.samples_menu.actions()]
    assert titles == [sample.title for sample in samples()] and len(titles) == len(
        list(SAMPLES.glob("*.json"))
    )
    kim = next(a for a in window.files.samples_menu.actions() if a.text().startswith("Non-persistent joints"))
    kim.trigger()
    wait_for_result(qtbot, window)
    assert window.session.document.source == "kim-2d.rockslice.json"
    target = tmp_path / "mine.rockslice.json"
    from PySide6.QtWidgets import QFileDialog

    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(target), ""))
    assert window.files.save_project()  # a sample asks where to save, never overwrites itself
    assert target.exists() and window.session.document.path == target
    assert json.loads((SAMPLES / "kim-2d.rockslice.json").read_text()) == json.loads(target.read_text())
    assert window.windowTitle().startswith("mine.rockslice.json")  # the title names the new file


def test_a_sample_opened_next_starts_without_the_last_lessons_marks(open_window, qtbot):
    window = open_window("classroom-2d")
    _menu_action(window, "View", "Bounding spheres (Fig. 18)").trigger()
    _menu_action(window, "View", "Redundant faces (Eq. 8), dashed", "Of every block").trigger()
    window.view_bar.colour_by.setCurrentIndex(window.view_bar.colour_by.findData("volume"))
    assert window.options.show_spheres and window.options.redundant_faces == "all"
    kim = next(a for a in window.files.samples_menu.actions() if a.text().startswith("Non-persistent joints"))
    kim.trigger()
    wait_for_result(qtbot, window)
    assert not window.options.show_spheres and window.options.redundant_faces == "selected"
    assert not _menu_action(window, "View", "Bounding spheres (Fig. 18)").isChecked()
    assert _menu_action(window, "View", "Redundant faces (Eq. 8), dashed", "Of the picked block").isChecked()
    assert window.options.colour_by == "volume"  # the lecturer's colours stay


def test_exports_write_files_that_read_back_with_the_blocks_shown(open_window, qtbot, tmp_path):
    window = open_window("vajont-2d")
    result = window.session.result
    final = result.final_blocks()
    window.files.write_blocks_json(tmp_path / "blocks.json")
    statistics = block_statistics(json.loads((tmp_path / "blocks.json").read_text()), "blocks.json")
    assert statistics["blocks"] == len(final) and statistics["clusters"] == result.cluster_count
    window.files.write_blocks_csv(tmp_path / "blocks.csv")
    rows = (tmp_path / "blocks.csv").read_text().splitlines()
    assert rows[0].startswith("id,volume,centroid_x,centroid_y") and len(rows) == len(final) + 1
    window.files.write_vtk_file(tmp_path / "blocks.vtm")
    blocks = pv.read(tmp_path / "blocks.vtm")["blocks"]
    assert blocks.n_cells == len(final)
    assert sorted(blocks.cell_data["id"]) == sorted(b.id for b in final)


def test_a_run_stopped_by_max_blocks_says_why(open_window, qtbot):
    window = open_window("kim-2d")
    session = window.session
    session.edit(edits.set_setting(session.document, "max_blocks", 60))
    wait_for_result(qtbot, window)
    assert session.result.stopped and "max_blocks" in session.result.stopped
    assert window.statusBar().currentMessage() == f"Slicing stopped: {session.result.stopped}"
    assert window.status.labels["blocks"].text() == f"{len(session.result.final_blocks())} blocks"
    session.edit(edits.set_setting(session.document, "max_blocks", 100000))
    wait_for_result(qtbot, window)
    assert not session.result.stopped
    assert not window.statusBar().currentMessage().startswith("Slicing stopped")  # it no longer applies


def _rockslice_gui(*arguments: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "rockslice_gui", *arguments]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


def test_the_screenshot_option_writes_the_window_and_exits(tmp_path):
    picture = tmp_path / "window.png"
    done = _rockslice_gui("--screenshot", str(picture), "--size", "1200x800", "--mode", "persistent")
    assert done.returncode == 0, done.stderr
    image = QImage(str(picture))
    assert (image.width(), image.height()) == (1200, 800)
    colours = {image.pixelColor(x, y).name() for x in range(0, 1200, 7) for y in range(0, 800, 7)}
    assert len(colours) > 30  # a drawn window, not a blank one
    bad = tmp_path / "bad.rockslice.json"
    bad.write_text('{"format": "rockslice-project", "version": 1, "dimension": 4}')
    refused = _rockslice_gui("--screenshot", str(picture), str(bad))
    assert refused.returncode == 2
    assert refused.stderr.strip().splitlines() == [f"rockslice-gui: {bad}: dimension: 4 is not one of 2, 3"]
    assert load_project(SAMPLES / "classroom-3d.rockslice.json").dimension == 3


def test_a_failed_save_keeps_the_old_file_and_says_so(open_window, qtbot, monkeypatch, tmp_path):
    import errno

    import rockslice_gui.core.files.jsonfile as jsonfile

    path = tmp_path / "mine.rockslice.json"
    window, before = open_an_edited_copy(open_window, path)
    session = window.session
    real_replace = jsonfile.os.replace

    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    shown: list[str] = []
    monkeypatch.setattr(jsonfile.os, "replace", disk_full)
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    assert not window.files.save_project()
    assert shown == [f"{path}: cannot write (No space left on device). The file on disk is unchanged."]
    assert path.read_bytes() == before and session.document.modified and window.isWindowModified()
    assert not list(tmp_path.glob(".mine.rockslice.json.*"))  # no temporary file left behind
    monkeypatch.setattr(jsonfile.os, "replace", real_replace)
    assert window.files.save_project() and json.loads(path.read_text())["joints"][0]["angle"] == 7
