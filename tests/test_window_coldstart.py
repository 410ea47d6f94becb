"""The window's cold start (issue 16): it is on screen with its tables filled before the slice runs
and before the 3-D view (pyvista, VTK) or the compiled kernels are loaded; then the view is built
and draws the blocks of the slice."""

from __future__ import annotations

import json
import re

import numpy as np

from rockslice_gui.app.main import application, main
from rockslice_gui.app.mainwindow import MainWindow
from rockslice_gui.app.session import Session
from rockslice_gui.core.editing.document import ProjectDocument

from helpers import SAMPLES, wait_for_result, window_script_output

HUDSON = SAMPLES / "hudson-limestone-3d.rockslice.json"


def test_the_window_paints_its_tables_before_the_slice_and_the_3d_view_then_draws_the_blocks(qtbot):
    application()
    window = MainWindow(Session(ProjectDocument.open(HUDSON)))
    session = window.session
    seen: dict = {}

    def at_first_paint() -> None:
        seen.update(
            view=window.block_view,
            shown=window.views.currentWidget(),
            result=session.result,
            busy=session.busy,
            sets=window.sets_panel.model.rowCount(),
            joints=window.joints_panel.model.rowCount(),
        )

    window.first_painted.connect(at_first_paint)
    window.resize(1400, 900)
    window.show()
    try:
        qtbot.waitUntil(lambda: bool(seen), timeout=20000)
        assert seen["view"] is None and seen["shown"] is window.view_placeholder
        assert seen["result"] is None and not seen["busy"]
        assert seen["sets"] == len(session.project.joint_sets) == 4
        assert seen["joints"] == len(session.project.joints) > 10  # the generated joints, listed

        session.reslice()  # as rockslice-gui does once the window is on screen
        wait_for_result(qtbot, window)
        qtbot.waitUntil(lambda: window.views.currentWidget() is window.block_view, timeout=20000)
        view = window.block_view
        view.flush()
        alive = [block.id for block in session.result.alive_after(session.step)]
        assert len(alive) == 59
        assert view.frame.moment.ids.tolist() == alive
        drawn = set(view.blocks_mesh.cell_data["block"].tolist())
        assert drawn and drawn <= set(alive)
        view.plotter.render()
        picture = np.asarray(view.plotter.screenshot(None, return_img=True))
        coloured = np.any(np.abs(picture.astype(int) - 255) > 30, axis=2)
        assert coloured.mean() > 0.1, "the 3-D view shows no blocks"
    finally:
        window.close_discarding()


_HEAVY = ("numba", "scipy", "highspy", "pyvista", "vtkmodules", "imageio", "matplotlib")


def test_nothing_heavy_is_imported_before_the_first_paint_and_it_all_is_after_the_picture():
    script = f"""
        import json, sys
        from rockslice_gui.app.main import application, wait_for_first_paint, wait_for_slicing
        from rockslice_gui.app.mainwindow import MainWindow
        from rockslice_gui.app.session import Session
        from rockslice_gui.core.editing.document import ProjectDocument

        def loaded():
            kernels = {{"rockslice_gui.core.lp.kernel", "rockslice_gui.core.geometry.polytopes"}}
            heavy = {_HEAVY!r}
            return sorted(m for m in sys.modules if m.split(".")[0] in heavy or m in kernels)

        application()
        window = MainWindow(Session(ProjectDocument.open({str(HUDSON)!r})))
        window.show()
        wait_for_first_paint(window)
        at_paint = loaded()
        window.session.reslice()
        wait_for_slicing(window.session)
        window.ensure_block_view()
        print(json.dumps([at_paint, loaded()]))
        window.close_discarding()
    """
    at_paint, after = json.loads(window_script_output(script))
    assert at_paint == []
    tops = {name.split(".")[0] for name in after}
    assert {"numba", "pyvista", "vtkmodules"} <= tops
    assert {"rockslice_gui.core.lp.kernel", "rockslice_gui.core.geometry.polytopes"} <= set(after)


def test_report_startup_says_when_the_window_painted_and_when_it_showed_the_blocks(tmp_path, capsys):
    out = tmp_path / "hudson.png"
    assert main([str(HUDSON), "--report-startup", "--screenshot", str(out), "--size", "900x700"]) == 0
    lines = capsys.readouterr().err.splitlines()
    figures = {}
    for line in lines:
        match = re.fullmatch(r"startup: (first paint|first picture) (\d+\.\d\d) s after launch", line)
        if match:
            figures[match[1]] = float(match[2])
    assert set(figures) == {"first paint", "first picture"}, lines
    assert 0.0 < figures["first paint"] <= figures["first picture"]
    assert out.stat().st_size > 10000
