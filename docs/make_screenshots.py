"""Make the window's screenshots in docs/screenshots/ (run under Xvfb on a machine without a screen).

    xvfb-run -a -s "-screen 0 1920x1200x24" .venv/bin/python docs/make_screenshots.py

    xvfb-run -a -s "-screen 0 1920x1200x24" .venv/bin/python docs/make_screenshots.py modes_compared

Each picture is the real window, driven as a lecturer would: a sample opened, a block picked,
a view chosen; one is taken while a long slice runs, with its progress bar and Cancel; the
last two are View ▸ Compare modes on Kim's section (Fig. 23), at the end and at a step. Name
some of the functions below to make only their pictures.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from PySide6.QtCore import QCoreApplication

from rockslice_gui.app.main import application, wait_for_slicing
from rockslice_gui.app.mainwindow import MainWindow
from rockslice_gui.app.session import Session
from rockslice_gui.bundled import bundled_folder
from rockslice_gui.core import edits
from rockslice_gui.core.document import ProjectDocument

OUT = Path(__file__).resolve().parent / "screenshots"
SIZE = (1600, 1000)


def _window(sample: str) -> MainWindow:
    document = ProjectDocument.open(bundled_folder("samples") / f"{sample}.rockslice.json", read_only=True)
    window = MainWindow(Session(document))
    window.resize(*SIZE)
    window.show()
    window.session.reslice()
    wait_for_slicing(window.session)
    return window


def _save(window: MainWindow, name: str) -> None:
    for _ in range(5):
        QCoreApplication.processEvents()
    if window.block_view is not None:
        window.block_view.plotter.render()
    window.grab().save(str(OUT / name))
    print(f"wrote {OUT / name}")


def _pick_largest(window: MainWindow) -> None:
    session = window.session
    final = session.result.final_blocks()
    largest = max(final, key=lambda block: session.shapes.geometry(block.id).volume)
    session.select(block=largest.id)


def hudson() -> None:
    window = _window("hudson-limestone-3d")
    window.session.select(joint_set=1)
    _pick_largest(window)
    window.block_view.view_plan()
    _save(window, "window-hudson-3d.png")
    window.close_discarding()


def vajont() -> None:
    window = _window("vajont-2d")
    window.session.edit(edits.set_setting(window.session.document, "mode", "non-persistent"))
    wait_for_slicing(window.session)
    window.view_bar.colour_by.setCurrentIndex(1)  # by cluster: the concave blocks of Fig. 24c
    window.session.select(joint_set=0)
    _pick_largest(window)
    _save(window, "window-vajont-2d.png")
    window.close_discarding()


def long_slice() -> None:
    window = _window("table3-box")
    window.session.edit(edits.set_setting(window.session.document, "mode", "persistent"))
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        QCoreApplication.processEvents()
        progress = window.session.last_progress
        if progress is not None and progress.blocks > 8000:
            break
        time.sleep(0.02)
    _save(window, "window-long-slice.png")
    window.session.cancel()
    window.session.runner.wait()
    window.close_discarding()


def modes_compared() -> None:
    """Fig. 23 a-c: Kim's section in the three modes, finished, then at a step whose joint cuts
    three blocks persistent, one non-persistent and none (a refusal) with a minimum size."""
    window = _window("kim-2d")
    window.compare_modes()
    comparison = window.comparison
    comparison.resize(1800, 700)
    while comparison.step_bar is None:
        QCoreApplication.processEvents()
        time.sleep(0.02)
    for _ in range(5):
        QCoreApplication.processEvents()
    comparison.grab().save(str(OUT / "compare-modes-kim-2d.png"))
    print(f"wrote {OUT / 'compare-modes-kim-2d.png'}")
    comparison.leader.player.go_to(10)
    for _ in range(5):
        QCoreApplication.processEvents()
    comparison.grab().save(str(OUT / "compare-modes-kim-2d-step10.png"))
    print(f"wrote {OUT / 'compare-modes-kim-2d-step10.png'}")
    window.close_discarding()


PICTURES = (hudson, vajont, long_slice, modes_compared)


def main(names: list[str]) -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    application()
    chosen = [make for make in PICTURES if not names or make.__name__ in names]
    for make in chosen:
        make()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
