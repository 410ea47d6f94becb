"""A window that never loses work: bugs caught and shown, unsaved changes recovered after a kill,
rapid input that leaves the views, the tables and the step log in step with each other."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import replace

import pytest
from PySide6.QtCore import QPoint, Qt, QTimer
from PySide6.QtWidgets import QApplication, QMessageBox

from rockslice_gui.app.crashguard import LOG_NAME, CrashGuard
from rockslice_gui.app.recovery import leftovers, offer_leftovers
from rockslice_gui.core.editing import edits
from rockslice_gui.core.editing.replay import StepStory
from rockslice_gui.core.files.project import run_project
from rockslice_gui.core.rockmass.stereonet import pole_xy
from rockslice_gui.core.slicing.steplog import JointStep, Refusal
from rockslice_gui.userdirs import data_folder

from helpers import SAMPLES, drag_pole, open_an_edited_copy, wait_for_result


def _python(script: str, timeout: float = 120) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "QT_QPA_PLATFORM": os.environ.get("QT_QPA_PLATFORM", "xcb")},
    )


@pytest.mark.qt_no_exception_capture
def test_an_exception_in_a_slot_is_logged_and_shown_and_the_window_goes_on(open_window, qtbot):
    window = open_window("classroom-2d")
    guard = CrashGuard(window).install()
    try:

        def faulty() -> None:
            raise ZeroDivisionError("a bug in a slot")

        QTimer.singleShot(0, faulty)
        qtbot.waitUntil(lambda: guard.shown == 1)
        log = (data_folder() / LOG_NAME).read_text()
        assert "uncaught ZeroDivisionError: a bug in a slot" in log and "Traceback" in log
        dialog = guard.dialog
        assert dialog is not None and "ZeroDivisionError: a bug in a slot" in dialog.text()
        copy = next(b for b in dialog.buttons() if b.text() == "Copy details")
        qtbot.mouseClick(copy, Qt.MouseButton.LeftButton)
        assert "ZeroDivisionError" in QApplication.clipboard().text()
        assert window.session.edit(edits.set_joint_field(window.session.document, 0, "angle", 12))
        wait_for_result(qtbot, window)  # the window still slices
    finally:
        guard.uninstall()


def test_a_real_window_survives_exceptions_in_slots_and_paint_events(tmp_path):
    """PySide6 can abort on an exception in some callbacks: the guard keeps the process alive."""
    script = """
        import sys
        from PySide6.QtCore import QTimer
        from PySide6.QtWidgets import QWidget
        from rockslice_gui.app.main import application
        from rockslice_gui.app.crashguard import install
        app = application()
        guard = install()

        class Broken(QWidget):
            def paintEvent(self, event):
                raise RuntimeError("a bug in paintEvent")

        broken = Broken()
        broken.show()
        QTimer.singleShot(50, lambda: 1 / 0)
        QTimer.singleShot(1500, lambda: (print("alive", guard.shown), app.quit()))
        sys.exit(app.exec())
    """
    process = _python(script)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert out.split()[0] == "alive" and int(out.split()[1]) >= 2
    log = (data_folder() / LOG_NAME).read_text()
    assert "RuntimeError: a bug in paintEvent" in log and "ZeroDivisionError" in log


def test_unsaved_changes_come_back_after_the_window_is_killed(open_window, qtbot, monkeypatch, tmp_path):
    project = tmp_path / "mine.rockslice.json"
    project.write_text((SAMPLES / "classroom-2d.rockslice.json").read_text())
    script = f"""
        import time
        from PySide6.QtCore import QCoreApplication
        from rockslice_gui.app.main import application, wait_for_slicing
        from rockslice_gui.app.mainwindow import MainWindow
        from rockslice_gui.app.session import Session
        from rockslice_gui.core.editing import edits
        from rockslice_gui.core.editing.document import ProjectDocument
        app = application()
        window = MainWindow(Session(ProjectDocument.open({str(project)!r})))
        window.show()
        window.session.reslice()
        wait_for_slicing(window.session)
        window.session.edit(edits.set_joint_field(window.session.document, 2, "angle", 33))
        print("edited", flush=True)
        while True:  # until killed, like a window in use
            QCoreApplication.processEvents()
            time.sleep(0.01)
    """
    process = _python(script)
    assert process.stdout.readline().strip() == "edited"
    deadline = time.monotonic() + 60
    while not list(data_folder().glob("recovery-*.json")) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert list(data_folder().glob("recovery-*.json")), "no recovery copy after a few idle seconds"
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=30)
    found = leftovers()
    assert len(found) == 1 and found[0].path == str(project)
    window = open_window("classroom-3d")
    asked = []
    monkeypatch.setattr(
        QMessageBox,
        "question",
        lambda parent, title, text, *rest: asked.append(text) or QMessageBox.StandardButton.Yes,
    )
    assert offer_leftovers(window)
    assert "unsaved changes to mine.rockslice.json" in asked[0]
    wait_for_result(qtbot, window)
    document = window.session.document
    assert document.path == project and document.modified
    assert (
        document.tree["joints"][2]["angle"] == 33
        and json.loads(project.read_text())["joints"][2]["angle"] != 33
    )
    assert window.session.project.joints[2].orientation["angle"] == 33
    assert leftovers() == []  # the dead window's copy is gone; this window keeps its own


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_hostile_recovery_files_are_dropped_at_start_not_a_crash(tmp_path):
    finished = subprocess.Popen([sys.executable, "-c", "pass"])
    finished.wait()
    for number, text in enumerate(["[" * 100_000 + "]" * 100_000, "[1, 2]", "", '{"format": 1'], 1):
        (tmp_path / f"recovery-{finished.pid}-{number}.json").write_text(text, encoding="utf-8")
    os.mkfifo(tmp_path / f"recovery-{finished.pid}-fifo.json")
    assert leftovers(tmp_path) == []
    assert list(tmp_path.iterdir()) == []


def test_stepping_500_times_a_second_leaves_everything_in_step(open_window, qtbot):
    """Steps asked for far faster than frames can be drawn: each is honoured, the skipped pictures
    are only those no one could have seen, and what is shown at the end is the step asked for."""
    window = open_window("classroom-3d")
    player, session = window.player, window.session
    for move in range(500):
        if move % 7 == 3:
            player.back()
        elif session.step < session.result.last_step:
            player.forward()
        else:
            player.first()
        if move % 25 == 0:
            qtbot.wait(1)  # the event loop turns, as it does between a clicker's presses
    asked = session.step
    player.finish_transition()

    def on_the_step_asked_for() -> None:  # the last picture is drawn on a later turn of the event loop
        frame = window.block_view.frame
        assert frame.moment.step == session.step == asked == window.step_bar.timeline.value()
        assert frame.moment.ids.tolist() == [b.id for b in session.result.alive_after(session.step)]
        assert window.step_bar.caption.text().startswith(f"Step {session.step} /")
        shown = window.block_view.blocks_mesh
        assert set(shown.cell_data["block"].tolist()) <= set(frame.moment.ids.tolist())  # the picture too

    qtbot.waitUntil(on_the_step_asked_for)


def test_a_continuous_pole_drag_ends_with_views_tables_and_blocks_in_step(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session, net = window.session, window.stereonet.net
    drag_pole(qtbot, net, (82, 50), (52, 86), moves=120, pause=2)
    wait_for_result(qtbot, window)
    final = session.project.joint_sets[2].orientation
    assert final["dip"] < 60
    assert session.result.joints == tuple(session.outcome.run.result.joints)
    assert len(session.result.final_blocks()) == len(run_project(session.project).final_blocks())
    model = window.sets_panel.model
    assert model.data(model.index(2, model.column("dip"))) == f"{final['dip']:g}°"
    assert net.content().sets[2].orientation == (final["dip"], final["dip_direction"])
    assert window.undo_action.text() == "Undo drag pole of set 3"


def test_a_drag_edits_only_the_positions_a_slice_can_show(open_window, qtbot):
    """Mouse moves while a slice runs are not each an edit: the latest becomes one when it ends."""
    window = open_window("hudson-limestone-3d")
    session, net = window.session, window.stereonet.net
    edited: list[dict] = []
    session.project_changed.connect(lambda: edited.append(dict(session.project.joint_sets[2].orientation)))
    sliced: list[int] = []
    session.outcome_changed.connect(lambda: sliced.append(1))

    def pixel(dip: float, direction: float) -> QPoint:
        return net.net_to_widget(*pole_xy(dip, direction, net.projection())).toPoint()

    qtbot.mousePress(net, Qt.MouseButton.LeftButton, pos=pixel(82, 50))
    qtbot.mouseMove(net, pixel(80, 52))
    assert session.busy and len(edited) == 1  # the first move is an edit at once
    for k in range(1, 11):
        qtbot.mouseMove(net, pixel(80 - k, 52 + k))
    assert len(edited) <= len(sliced) + 1  # one edit for each slice that ended, not one a move
    qtbot.waitUntil(lambda: not session.busy, timeout=10_000)
    assert (edited[-1]["dip"], edited[-1]["dip_direction"]) == pytest.approx((70, 62), abs=0.3)
    qtbot.mouseRelease(net, Qt.MouseButton.LeftButton, pos=pixel(70, 62))
    wait_for_result(qtbot, window)
    assert len(session.result.final_blocks()) == len(run_project(session.project).final_blocks())
    assert window.undo_action.text() == "Undo drag pole of set 3"


def _dense(session, sized: bool) -> None:
    size = {"distribution": "fixed", "value": 0.6} if sized else None
    for name, dip, direction in (("flat", 0, 0), ("north", 90, 0), ("east", 90, 90)):
        entry = {
            "name": name,
            "dip": dip,
            "dip_direction": direction,
            "placement": {"method": "spacing", "spacing": 0.2},
        }
        if size:
            entry["size"] = size
        session.edit(edits.add_joint_set(session.document, entry))


def test_switching_modes_while_a_slice_runs_ends_on_the_last_mode(open_window, qtbot):
    window = open_window("classroom-3d")
    session, modes = window.session, window.mode_bar.mode_actions
    _dense(session, sized=True)  # persistent: 100,000 blocks, slow; non-persistent: quick
    modes["persistent"].trigger()
    qtbot.waitUntil(lambda: session.busy and session.last_progress is not None, timeout=30000)
    for mode in ("non-persistent", "persistent", "min-size", "persistent", "non-persistent"):
        modes[mode].trigger()
    wait_for_result(qtbot, window, timeout=120000)
    assert session.project.settings.mode == session.result.settings.mode == "non-persistent"
    assert modes["non-persistent"].isChecked()
    assert len(session.result.final_blocks()) == len(run_project(session.project).final_blocks())
    assert window.status.labels["blocks"].text() == f"{len(session.result.final_blocks()):,} blocks"


def test_closing_the_window_mid_slice_stops_the_slice_cleanly(open_window, qtbot):
    window = open_window("classroom-3d")
    session = window.session
    _dense(session, sized=False)
    session.edit(edits.set_setting(session.document, "mode", "persistent"))
    qtbot.waitUntil(lambda: session.busy and session.last_progress is not None, timeout=30000)
    window.close_discarding()
    assert not window.isVisible() and not session.busy  # the fixture checks the thread has ended


def test_an_lp_that_did_not_end_optimal_is_seen_in_the_window(open_window, qtbot):
    window = open_window("kim-2d")
    session, player = window.session, window.player
    result = session.result

    def missed_at(k: int) -> list[int]:
        story = StepStory.of(result, k)
        return [b for b in story.tested if b not in {c.parent for c in story.cuts}]

    step = next(k for k in range(1, result.joint_steps + 1) if missed_at(k))
    record = result.steps[step - 1]
    missed = missed_at(step)[0]
    failed = Refusal(missed, "lp-not-optimal", "Eq. 7/16 ended 'time-limit'")
    result.steps[step - 1] = replace(record, refusals=(*record.refusals, failed))  # as the engine records it
    assert isinstance(result.steps[step - 1], JointStep)
    session.outcome_changed.emit()
    player.set_animate(False)
    player.go_to(step)
    badge = window.step_bar.badge
    assert badge.isVisible() and badge.text() == "⚠ 1 LP not optimal"
    assert f"block {missed}: Eq. 7/16 ended 'time-limit'" in badge.toolTip()
    assert step in window.step_bar.timeline.warned
    assert window.section_view.frame.roles[missed] == "refused"
    assert "1 warnings" in window.status.warnings.text() or "⚠ 1" in window.status.warnings.text()
    player.go_to(step + 1 if step < result.last_step else step - 1)
    assert not badge.isVisible()


def test_a_hostile_file_opened_in_the_window_gets_a_dialog_and_the_project_stays(
    open_window, qtbot, monkeypatch, tmp_path
):
    from hostile import HOSTILE

    window = open_window("classroom-2d")
    before, title = window.session.document, window.windowTitle()
    shown: list[tuple[str, str]] = []
    monkeypatch.setattr(QMessageBox, "warning", lambda parent, title, text: shown.append((title, text)))
    for number, (case, (write, problem)) in enumerate(HOSTILE.items()):
        if case == "a FIFO" and not hasattr(os, "mkfifo"):
            continue
        path = tmp_path / f"{number}.rockslice.json"
        write(path)
        assert not window.files.open_path(path), case
        assert shown.pop() == ("Cannot open the project", f"{path}: {problem}"), case
        assert window.session.document is before and window.windowTitle() == title, case
    assert not shown


def test_a_save_into_a_read_only_folder_says_so_and_keeps_the_old_file(open_window, monkeypatch, tmp_path):
    import rockslice_gui.core.files.jsonfile as jsonfile

    folder = tmp_path / "locked"
    folder.mkdir()
    path = folder / "mine.rockslice.json"
    window, before = open_an_edited_copy(open_window, path)
    session = window.session
    if (
        not hasattr(os, "geteuid") or os.geteuid() == 0
    ):  # root writes anywhere: refuse where the writer meets it

        def refused(*args, **kwargs):
            raise PermissionError(13, "Permission denied")

        monkeypatch.setattr(jsonfile.tempfile, "mkstemp", refused)
    else:
        folder.chmod(0o555)
    shown: list[str] = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    try:
        assert not window.files.save_project()
    finally:
        folder.chmod(0o755)
    assert shown == [f"{path}: cannot write (Permission denied). The file on disk is unchanged."]
    assert path.read_bytes() == before and session.document.modified
    assert [p.name for p in folder.iterdir()] == ["mine.rockslice.json"]
