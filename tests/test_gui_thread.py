"""What the GUI thread no longer does (issue 24): a result's 3-D mesh is packed by the slicing
worker, the 3-D view's imports run in a worker thread, and the window only swaps in what is
ready — showing exactly the result's blocks, and never an older project's after an edit."""

from __future__ import annotations

import io
import threading

from PySide6.QtCore import Qt

from rockslice_gui.app.stalls import StallWatch
from rockslice_gui.core.files.project import run_project
from rockslice_gui.viz.blockmesh import BlockSurfaces

from helpers import SAMPLES, wait_for_result, window_script_output
from lecture_steps import edit_cell

HUDSON = SAMPLES / "hudson-limestone-3d.rockslice.json"


def _packed_in(monkeypatch) -> list[str]:
    """The names of the threads ``BlockSurfaces.prepare`` runs in, from now on."""
    threads: list[str] = []
    prepare = BlockSurfaces.prepare

    def spied(self, *args, **kwargs):
        threads.append(threading.current_thread().name)
        return prepare(self, *args, **kwargs)

    monkeypatch.setattr(BlockSurfaces, "prepare", spied)
    return threads


def _drawn_blocks(window) -> set[int]:
    view = window.block_view
    view.flush()
    return set(view.blocks_mesh.cell_data["block"].tolist())


def test_a_result_s_mesh_is_packed_in_the_worker_and_the_view_shows_exactly_its_blocks(
    open_window, qtbot, monkeypatch
):
    window = open_window("table3-box")
    session, view = window.session, window.block_view
    threads = _packed_in(monkeypatch)
    view.options.set(explode=0.2)  # apart: every block drawn whole, not only the domain's shell
    stream = io.StringIO()
    watch = StallWatch(stream=stream)
    qtbot.mouseClick(window.mode_bar.widgetForAction(window.mode_bar.mode_actions["non-persistent"]),
                     Qt.MouseButton.LeftButton)  # fmt: skip
    wait_for_result(qtbot, window)
    qtbot.wait(200)
    watch.stop()
    assert threads and all(name.startswith("slice-") for name in threads)
    final = session.result.blocks.store.alive_after(session.result.last_step)
    assert view._surfaces is session.outcome.surfaces  # swapped in, not rebuilt
    assert _drawn_blocks(window) == set(final.tolist())
    assert len(final) == len(run_project(session.project).final_blocks())
    packing = [s for s in watch.stalls if "viz/blockmesh.py" in s.where or "slicing/store.py" in s.where]
    assert packing == [], stream.getvalue()  # no pause of the GUI thread is spent packing blocks


def test_an_edit_made_while_the_mesh_is_packed_is_kept_and_the_picture_is_of_the_final_project(
    open_window, qtbot, monkeypatch
):
    window = open_window("hudson-limestone-3d")
    session, sets = window.session, window.sets_panel
    window.block_view.options.set(explode=0.2)
    packing, release = threading.Event(), threading.Event()
    prepare = BlockSurfaces.prepare

    def held(self, *args, **kwargs):
        if not release.is_set():
            packing.set()
            release.wait(30)
        return prepare(self, *args, **kwargs)

    monkeypatch.setattr(BlockSurfaces, "prepare", held)
    dip = sets.model.column("dip")
    edit_cell(qtbot, sets.table, 0, dip, "30")  # slicing starts; its worker stops at the mesh
    qtbot.waitUntil(packing.is_set, timeout=30000)
    edit_cell(qtbot, sets.table, 1, dip, "40")  # while the worker packs the first edit's mesh
    release.set()
    wait_for_result(qtbot, window)
    assert [s.orientation["dip"] for s in session.project.joint_sets[:2]] == [30, 40]
    assert session.outcome.run.project is session.project and not session.stale
    final = session.result.blocks.store.alive_after(session.result.last_step)
    assert _drawn_blocks(window) == set(final.tolist())
    assert len(final) == len(run_project(session.project).final_blocks())


def test_the_3d_view_s_modules_are_imported_in_a_worker_thread_then_the_view_is_built():
    script = f"""
        import importlib, threading
        from rockslice_gui.app import mainwindow
        from rockslice_gui.app.main import application, wait_for_first_paint
        from rockslice_gui.app.session import Session
        from rockslice_gui.core.editing.document import ProjectDocument
        from PySide6.QtCore import QEventLoop

        importers = []
        real = importlib.import_module

        def spied(name, *args):
            if name == "rockslice_gui.ui.views.view3d":
                importers.append((name, threading.current_thread().name))
            return real(name, *args)

        mainwindow.importlib.import_module = spied
        application()
        window = mainwindow.MainWindow(Session(ProjectDocument.open({str(HUDSON)!r})))
        built = QEventLoop()
        window.block_view_ready.connect(built.quit)
        window.show()
        wait_for_first_paint(window)
        built.exec()
        print(importers, window.views.currentWidget() is window.block_view)
        window.close_discarding()
    """
    line = window_script_output(script)
    assert line == "[('rockslice_gui.ui.views.view3d', 'rockslice-import-3d')] True"


def test_the_status_bar_counts_the_final_blocks(open_window):
    window = open_window("hudson-limestone-3d")
    result = window.session.result
    assert result.final_count() == len(result.final_blocks())
    assert window.status.labels["blocks"].text() == f"{result.final_count():,} blocks"
