"""How fast the window draws and follows a drag (run by hand under Xvfb, never in the tests).

    xvfb-run -a -s "-screen 0 1920x1200x24" .venv/bin/python benchmarks/window_benchmark.py

Prints a table of medians:

* **frame**: the 3-D view redrawing the Table 3 sample (about 2,500 blocks): the blocks' mesh for
  the step, its colours, and one render (``BlockView3D.refresh``); the render alone; and the 2-D
  view painting Kim's section and the Vajont slope;
* **stepping**: a step forward without animation on Table 3 and on Hudson (the view draws the
  step's blocks and marks: the rough picture, without FXAA on a software renderer), the
  smoothed picture that follows at rest, and how many frames an animated step draws a second
  (and the CPU, all threads, a frame);
  **cancel**: how soon a long slice stops after Cancel;
* **pole drag on Hudson**: a set's mean pole dragged across the stereonet at 60 mouse moves a
  second for a few seconds, as a lecturer would; how many re-sliced pictures reach the screen
  per second, and how long the last one takes to arrive after the mouse stops;
* **longest GUI stall on Table 3**: a 20 ms timer's worst gap while a set's dip is edited in
  the table, while the mode is switched (Ctrl+2, Ctrl+3; Ctrl+1 for its first seconds, then
  cancelled) and when each result arrives: how long the window could not answer the mouse.

Timings on these shared 2-core machines move by tens of percent between runs: read the medians.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from PySide6.QtCore import QCoreApplication, QElapsedTimer, QEventLoop, QPoint, Qt, QTimer
from PySide6.QtTest import QTest

from rockslice_gui.app.main import application, wait_for_slicing
from rockslice_gui.app.mainwindow import MainWindow
from rockslice_gui.app.session import Session
from rockslice_gui.bundled import bundled_folder
from rockslice_gui.core.editing import edits
from rockslice_gui.core.editing.document import ProjectDocument
from rockslice_gui.core.rockmass.stereonet import pole_xy


def _window(sample: str) -> MainWindow:
    document = ProjectDocument.open(bundled_folder("samples") / f"{sample}.rockslice.json", read_only=True)
    window = MainWindow(Session(document))
    window.resize(1600, 1000)
    window.show()
    window.session.reslice()
    wait_for_slicing(window.session)
    for _ in range(3):
        QCoreApplication.processEvents()
    return window


def _median_ms(action, repeats: int) -> float:
    return _medians(action, repeats)[0]


def _medians(action, repeats: int) -> tuple[float, float]:
    """Median wall and CPU milliseconds of ``action`` (CPU: every thread of the process, llvmpipe's
    too; other sessions on the machine disturb it least)."""
    walls, cpus = [], []
    for _ in range(repeats):
        started, cpu = time.perf_counter(), time.process_time()
        action()
        walls.append(time.perf_counter() - started)
        cpus.append(time.process_time() - cpu)
    return 1000.0 * statistics.median(walls), 1000.0 * statistics.median(cpus)


def _load() -> str:
    return f"load {os.getloadavg()[0]:.1f}"


def frames(repeats: int) -> list[tuple[str, str]]:
    rows = []
    window = _window("table3-box")
    view = window.block_view
    blocks = len(window.session.result.final_blocks())

    def redraw() -> None:
        view.refresh()  # only marks the frame stale: the view draws at its next beat
        view.flush()

    redraw()
    rows.append(
        (
            f"3-D view, Table 3 ({blocks:,} blocks): mesh + colours + render",
            f"{_median_ms(redraw, repeats):.1f} ms",
        )
    )
    rows.append(
        (
            f"3-D view, Table 3 ({blocks:,} blocks): render only",
            f"{_median_ms(view.plotter.render, repeats):.1f} ms",
        )
    )
    window.close_discarding()
    for sample in ("kim-2d", "vajont-2d"):
        window = _window(sample)
        section = window.section_view
        count = len(window.session.result.final_blocks())
        rows.append(
            (f"2-D view, {sample} ({count} blocks): paint", f"{_median_ms(section.repaint, repeats):.1f} ms")
        )
        window.close_discarding()
    return rows


def stepping(repeats: int) -> list[tuple[str, str]]:
    """A step forward without animation: the player moves, the view draws the step and its marks
    (the rough picture; the smoothed one follows once the steps stop); then one animated step."""
    rows = []
    for sample in ("table3-box", "hudson-limestone-3d"):
        window = _window(sample)
        player = window.player
        player.set_animate(False)
        steps = window.session.result.last_step
        player.go_to(steps // 3)

        def forward(player=player) -> None:
            player.forward()
            QCoreApplication.processEvents()

        wall, cpu = _medians(forward, repeats)
        rows.append(
            (
                f"step forward, {sample} ({steps:,} steps), no animation",
                f"{wall:.1f} ms ({cpu:.1f} ms CPU, {_load()})",
            )
        )
        if sample == "table3-box":
            view = window.block_view

            def smoothed(view=view) -> None:
                view._smooth.start()
                view.flush()
                QCoreApplication.processEvents()

            wall, cpu = _medians(smoothed, repeats)
            rows.append((f"  its smoothed picture at rest, {sample}", f"{wall:.1f} ms ({cpu:.1f} ms CPU)"))
            rows.append((f"animated step, {sample}: frames drawn", _animated(window)))
        window.close_discarding()
    return rows


def _animated(window) -> str:
    """One animated step forward at 1 step a second: frames drawn per second while it runs."""
    player, view = window.player, window.block_view
    player.set_animate(True)
    player.set_speed(1.0)
    drawn = [0]
    draw = view._draw

    def counted() -> None:
        drawn[0] += 1
        draw()

    view._draw = counted
    began, cpu = time.perf_counter(), time.process_time()
    player.forward()
    while player.transition is not None:
        QCoreApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 5)
    seconds, cpu = time.perf_counter() - began, time.process_time() - cpu
    view._draw = draw
    return (
        f"{drawn[0]} in {seconds:.2f} s ({drawn[0] / seconds:.1f} per second,"
        f" {1000 * cpu / max(1, drawn[0]):.0f} ms CPU a frame, {_load()})"
    )


def cancelling() -> list[tuple[str, str]]:
    """Cancel clicked while Table 3 slices in persistent mode (minutes, 100,000 blocks): how soon
    the worker stops and the window is idle again."""
    window = _window("table3-box")
    session = window.session
    session.edit(edits.set_setting(session.document, "mode", "persistent"))
    while session.last_progress is None or session.last_progress.blocks < 10000:
        QCoreApplication.processEvents()
        time.sleep(0.01)
    clicked = time.perf_counter()
    QTest.mouseClick(window.status.cancel, Qt.MouseButton.LeftButton)
    while session.busy:
        QCoreApplication.processEvents()
    stopped = time.perf_counter()
    window.close_discarding()
    return [("cancel a long slice (Table 3, persistent): until idle", f"{1000 * (stopped - clicked):.0f} ms")]


class _StallWatch:
    """A 20 ms timer on the GUI thread; ``worst`` is its longest gap beyond 20 ms since ``reset``."""

    def __init__(self) -> None:
        self.timer = QTimer(interval=20)
        self.timer.timeout.connect(self._tick)
        self.last = time.perf_counter()
        self.worst = 0.0
        self.timer.start()

    def _tick(self) -> None:
        now = time.perf_counter()
        self.worst = max(self.worst, now - self.last - 0.020)
        self.last = now

    def reset(self) -> None:
        QCoreApplication.processEvents()
        self.last = time.perf_counter()
        self.worst = 0.0

    def run_for(self, seconds: float) -> None:
        ends = time.perf_counter() + seconds
        while time.perf_counter() < ends:
            QCoreApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 10)


def stalls() -> list[tuple[str, str]]:
    """The longest the GUI thread is blocked on Table 3 by an edit, a mode switch and its result."""
    window = _window("table3-box")
    session = window.session
    watch = _StallWatch()
    rows = []

    def until_idle() -> tuple[float, float]:
        """The worst gap until the result is shown, and the worst once it has arrived."""
        while session.busy or session.stale:
            watch.run_for(0.05)
        before = watch.worst
        watch.worst = 0.0
        watch.run_for(0.5)  # the result drawn, the tables and the stereonet following it
        return before, watch.worst

    def measure(name: str, action) -> None:
        watch.reset()
        action()
        during, after = until_idle()
        rows.append((f"longest GUI stall, Table 3: {name}", f"{1000 * during:.0f} ms"))
        rows.append((f"longest GUI stall, Table 3: {name}, result", f"{1000 * after:.0f} ms"))

    table = window.sets_panel.model
    dip = table.index(0, table.column("dip"))
    measure(
        "edit set A's dip in the table",
        lambda: table.setData(dip, table.data(dip, Qt.ItemDataRole.EditRole) + 1),
    )
    measure("mode switch Ctrl+2", window.mode_bar.mode_actions["non-persistent"].trigger)
    measure("mode switch Ctrl+3", window.mode_bar.mode_actions["min-size"].trigger)
    watch.reset()
    window.mode_bar.mode_actions["persistent"].trigger()
    watch.run_for(3.0)
    rows.append(
        ("longest GUI stall, Table 3: mode switch Ctrl+1 (its first 3 s)", f"{1000 * watch.worst:.0f} ms")
    )
    session.cancel()
    while session.busy:
        watch.run_for(0.05)
    watch.timer.stop()
    window.close_discarding()
    return rows


def pole_drag(seconds: float) -> list[tuple[str, str]]:
    """Drag set 3's mean pole on the real stereonet widget (mouse press, moves, release)."""
    window = _window("hudson-limestone-3d")
    session, net = window.session, window.stereonet.net
    arrived: list[float] = []
    session.outcome_changed.connect(lambda: arrived.append(time.perf_counter()))
    dip, direction = (session.project.joint_sets[2].orientation[k] for k in ("dip", "dip_direction"))

    def pixel(fraction: float) -> QPoint:
        return net.net_to_widget(*pole_xy(dip - 30 * fraction, direction + 40 * fraction)).toPoint()

    QTest.mousePress(net, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, pixel(0.0))
    clock = QElapsedTimer()
    clock.start()
    moves = [0]
    loop = QEventLoop()  # the window's own event loop, idle between events, as in the app
    mouse = QTimer(interval=1000 // 60)

    def move() -> None:
        if clock.elapsed() >= seconds * 1000:
            mouse.stop()
            loop.quit()
            return
        QTest.mouseMove(net, pixel(clock.elapsed() / (seconds * 1000)))
        moves[0] += 1

    mouse.timeout.connect(move)
    began, cpu = time.perf_counter(), time.process_time()
    mouse.start()
    loop.exec()
    stopped, cpu = time.perf_counter(), time.process_time() - cpu
    moves = moves[0]
    QTest.mouseRelease(net, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, pixel(1.0))
    wait_for_slicing(session)
    while session.stale:
        QCoreApplication.processEvents()
    during = [t for t in arrived if t <= stopped]
    final = session.project.joint_sets[2].orientation
    rows = [
        (
            "pole drag on Hudson: mouse moves handled",
            f"{moves} in {stopped - began:.1f} s ({moves / (stopped - began):.0f}/s)",
        ),
        (
            "pole drag on Hudson: pictures re-sliced and shown",
            f"{len(during) / (stopped - began):.1f} per second ({_load()})",
        ),
        (
            "pole drag on Hudson: CPU (all threads) a picture",
            f"{1000 * cpu / max(1, len(during)):.0f} ms ({cpu / (stopped - began):.2f} cores busy)",
        ),
        (
            "pole drag on Hudson: last picture after the mouse stopped",
            f"{1000 * (arrived[-1] - stopped):.0f} ms ({_load()})",
        ),
        ("pole drag on Hudson: set 3 ends at", f"{final['dip']:g} / {final['dip_direction']:g}"),
        (
            "pole drag on Hudson: undo steps the drag made",
            f"{1 if session.stack.undo_label.startswith('Undo drag') else 0}",
        ),
    ]
    window.close_discarding()
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="frames timed for each median")
    parser.add_argument("--drag-seconds", type=float, default=5.0, help="how long the drag lasts")
    parser.add_argument("--only", choices=("stalls", "stepping", "drag"), help="only this part")
    args = parser.parse_args()
    application()
    if args.only == "stalls":
        rows = stalls()
    elif args.only == "stepping":
        rows = stepping(args.repeats)
    elif args.only == "drag":
        rows = pole_drag(args.drag_seconds)
    else:
        rows = (
            frames(args.repeats)
            + stepping(args.repeats)
            + cancelling()
            + stalls()
            + pole_drag(args.drag_seconds)
        )
    width = max(len(name) for name, _ in rows)
    print(f"{'measure':<{width}}  median")
    print(f"{'-' * width}  ------")
    for name, value in rows:
        print(f"{name:<{width}}  {value}")


if __name__ == "__main__":
    main()
