"""Exports for the classroom: a picture of the view (PNG) and an animation of the steps (GIF, MP4),
from the window's File ▸ Export, read back and compared with what the view shows."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio_v2
import imageio.v3 as imageio
import numpy as np
import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QDialog, QFileDialog, QInputDialog, QPushButton
from test_window import _view_image

from rockslice_gui.app.exports import Animation, AnimationDialog
from rockslice_gui.core.editing.replay import StepStory
from rockslice_gui.ui.views.exporter import (
    animation_frames,
    caption_height,
    caption_pixels,
    caption_strip,
    frame_scale,
    view_frame,
)

from helpers import show_kims_refused_cut


def _difference(a: np.ndarray, b: np.ndarray) -> float:
    """Mean absolute difference of two RGB pictures, 0-255."""
    return float(np.mean(np.abs(a.astype(float) - b.astype(float))))


def _downscaled(picture: np.ndarray, factor: int) -> np.ndarray:
    """Each ``factor`` × ``factor`` square of pixels averaged into one."""
    h, w = picture.shape[0] // factor, picture.shape[1] // factor
    squares = picture[: h * factor, : w * factor].reshape(h, factor, w, factor, 3)
    return squares.astype(float).mean(axis=(1, 3))


def _settled(qtbot, widget) -> None:
    """Let pending layout requests reach ``widget`` (a caption that wraps onto another line
    resizes the view a few event-loop turns after the window is shown, later on a loaded machine)."""
    sizes = []

    def stable() -> bool:
        sizes.append(widget.size())
        return len(sizes) >= 3 and sizes[-1] == sizes[-2] == sizes[-3]

    qtbot.waitUntil(stable)


def _view(window):
    return window.views.currentWidget()


def test_the_frames_of_an_animation_are_each_step_and_its_in_betweens():
    frames = animation_frames(2, 6, 3)
    assert len(frames) == 15
    assert [(f.step, round(f.progress, 3)) for f in frames[:4]] == [
        (2, 0.333),
        (2, 0.667),
        (2, 1.0),
        (3, 0.333),
    ]
    assert [f.step for f in animation_frames(0, 3)] == [0, 1, 2, 3]
    assert all(f.progress == 1.0 for f in animation_frames(0, 3))
    with pytest.raises(ValueError):
        animation_frames(4, 3)


def test_hold_shows_the_in_between_frame_the_player_animates_and_the_step_at_rest(open_window):
    window = open_window("classroom-2d")
    player, session, view = window.player, window.session, window.section_view
    player.set_animate(False)
    player.go_to(3)
    at_rest = _view_image(window)
    player.go_to(5)
    player.hold(3, 0.5)
    assert session.step == 3 and player.transition is not None and player.transition.start == 2
    assert view.frame.offsets, "half way through the cut, its children are apart"
    assert _difference(_view_image(window), at_rest) > 0.1
    player.hold(3)
    assert player.transition is None and not view.frame.offsets
    assert np.array_equal(_view_image(window), at_rest)


def test_a_gif_of_steps_2_to_6_has_the_frames_asked_for_each_step_where_it_belongs(
    open_window, qtbot, tmp_path
):
    window = open_window("kim-2d")
    session, player, view = window.session, window.player, _view(window)
    result = session.result
    assert all(StepStory.of(result, k).cuts for k in range(2, 7))  # each step moves: no two frames alike
    shown = session.step
    _settled(qtbot, view)
    before = _view_image(window)
    path = tmp_path / "kim.gif"
    window.view_exports.captions.setChecked(False)  # the view alone, to compare with the view
    assert window.view_exports.write_animation(
        path, Animation(2, 6, per_step=3, fps=10, width=640, height=400)
    )
    frames = imageio.imread(path, index=None)
    assert frames.shape == (15, 400, 640, 3)
    assert [imageio.immeta(path, index=i)["duration"] for i in range(15)] == [100] * 15
    assert session.step == shown and np.array_equal(_view_image(window), before), "back where it was"
    assert window.statusBar().currentMessage() == f"Wrote {path}"
    for number, step in enumerate(range(2, 7)):
        player.hold(step)
        expected = view_frame(view, (640, 400))
        rest = frames[3 * number + 2]
        assert _difference(rest, expected) < 2.0, f"the last frame of step {step} is that step at rest"
        if number:
            assert _difference(rest, frames[3 * number - 1]) > 0.05, f"step {step} looks like the one before"
        assert _difference(frames[3 * number + 1], rest) > 0.05, f"step {step}'s cut is not animated"
    assert not list(tmp_path.glob(".*")), "a temporary file was left behind"


def test_a_gif_keeps_the_timing_of_frames_alike_by_showing_one_for_longer(open_window, tmp_path):
    window = open_window("kim-2d")
    path = tmp_path / "start.gif"
    animation = Animation(0, 1, per_step=3, fps=10, width=320, height=200)  # step 0 is held: 3 alike
    assert window.view_exports.write_animation(path, animation)
    frames = imageio.imread(path, index=None)
    durations = [imageio.immeta(path, index=i)["duration"] for i in range(len(frames))]
    assert durations == [300, 100, 100, 100]
    assert sum(durations) == animation.frame_count * 100


def test_a_gif_at_12_frames_a_second_lasts_as_long_as_the_dialog_says(open_window, tmp_path):
    window = open_window("kim-2d")
    path = tmp_path / "twelve.gif"
    window.view_exports.captions.setChecked(False)
    animation = Animation(2, 5, per_step=4, fps=12, width=160, height=100)  # 16 frames, 1.33 s
    assert window.view_exports.write_animation(path, animation)
    frames = imageio.imread(path, index=None)
    durations = [imageio.immeta(path, index=i)["duration"] for i in range(len(frames))]
    assert abs(sum(durations) - 1000 * animation.seconds) <= 5  # not 16 × 80 ms = 1.28 s


def test_a_frame_twice_the_view_s_width_is_the_view_enlarged_labels_and_all(open_window, qtbot):
    window = open_window("kim-2d")
    view = window.section_view
    show_kims_refused_cut(qtbot, window)  # its banner across the top, the scale bar, the axes
    _settled(qtbot, view)
    screen = _view_image(window).astype(float)
    height, width = screen.shape[:2]
    halved = _downscaled(view_frame(view, (2 * width, 2 * height)), 2)  # back to the view's pixels
    assert _difference(halved, screen) < 4.0  # the same picture, text as large against the blocks
    assert caption_pixels(view, frame_scale(view, 2 * width)) == round(1.25 * view.label_pixels() * 2)


def test_an_mp4_of_a_3d_project_is_a_video_with_every_frame(open_window, tmp_path):
    window = open_window("classroom-3d")
    path = tmp_path / "classroom.mp4"
    animation = Animation(1, 4, per_step=2, fps=8, width=321, height=241)  # odd: H.264 needs even
    assert window.view_exports.write_animation(path, animation)
    reader = imageio_v2.get_reader(path)
    try:
        assert reader.count_frames() == 8
        assert reader.get_meta_data()["fps"] == 8
        first, last = reader.get_data(0), reader.get_data(7)
    finally:
        reader.close()
    assert first.shape == (240, 320, 3)
    assert _difference(first, last) > 0.5, "step 1 and step 4 look different"
    assert window.session.step == window.session.result.last_step


def test_cancel_stops_the_recording_within_a_frame_and_leaves_the_old_file(open_window, qtbot, tmp_path):
    window = open_window("kim-2d")
    exports = window.view_exports
    path = tmp_path / "kim.gif"
    path.write_bytes(b"an older animation")
    last = window.session.result.last_step
    animation = Animation(0, last, per_step=4, fps=10, width=480, height=300)
    clicked: list[int] = []

    def cancel_after_a_few_frames() -> None:
        progress = exports.progress
        if progress is None or progress.value() < 3:
            return
        if not clicked:
            clicked.append(progress.value())
            qtbot.mouseClick(progress.findChild(QPushButton), Qt.MouseButton.LeftButton)

    timer = QTimer()
    timer.timeout.connect(cancel_after_a_few_frames)
    timer.start(5)
    try:
        assert not exports.write_animation(path, animation)
    finally:
        timer.stop()
    assert clicked and clicked[0] < animation.frame_count
    assert path.read_bytes() == b"an older animation"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kim.gif"], "a temporary file was left behind"
    assert window.statusBar().currentMessage() == "Export cancelled: nothing was written"
    assert window.session.step == last and window.player.transition is None


@pytest.mark.parametrize("sample", ["kim-2d", "classroom-3d"])
def test_the_picture_of_the_view_has_the_size_asked_and_looks_like_the_view(
    open_window, qtbot, tmp_path, sample
):
    window = open_window(sample)
    window.player.set_animate(False)
    window.player.go_to(3)
    shown = _view_image(window)
    path = tmp_path / "view.png"
    window.view_exports.captions.setChecked(False)  # the view alone, to compare with the view
    assert window.view_exports.write_picture(path, 2)
    picture = imageio.imread(path)
    assert picture.shape == (2 * shown.shape[0], 2 * shown.shape[1], 3)
    likeness = _difference(_downscaled(picture, 2), shown)
    window.player.go_to(6)
    other = _view_image(window)
    assert likeness < 4.0, f"the picture differs from the view by {likeness:.1f} on average"
    assert likeness < _difference(other, shown) / 3, "the picture is no more like the view than another step"


def test_the_animation_dialog_reads_back_what_was_typed(open_window, qtbot):
    window = open_window("kim-2d")
    dialog = AnimationDialog(window.session.result.last_step, window)
    qtbot.addWidget(dialog)
    assert dialog.animation() == Animation(0, 45)
    for box, value in ((dialog.first, "2"), (dialog.last, "6"), (dialog.per_step, "3"), (dialog.fps, "10")):
        box.selectAll()
        qtbot.keyClicks(box, value)
    assert dialog.animation() == Animation(2, 6, 3, 10, 1280, 800)
    assert dialog.summary.text() == "15 frames, 1.5 s"
    assert dialog.last.minimum() == 2


def test_the_file_menu_asks_the_size_and_the_path_and_writes_them(open_window, tmp_path, monkeypatch):
    window = open_window("classroom-2d")
    file_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&File")
    export = next(a.menu() for a in file_menu.actions() if a.text() == "&Export")
    actions = {a.text(): a for a in export.actions() if not a.isSeparator()}
    assert "Blocks as &CSV table…" in actions  # the block table is the existing CSV export
    asked: list[str] = []

    def save_as(parent, title, start, filters):
        asked.append(Path(start).name)
        return str(tmp_path / Path(start).name), filters.split(";;")[0]

    monkeypatch.setattr(QFileDialog, "getSaveFileName", save_as)
    monkeypatch.setattr(QInputDialog, "getItem", lambda parent, title, label, items, *rest: (items[2], True))
    actions["&Picture of the view (PNG)…"].trigger()
    step = window.session.step
    assert asked == [f"classroom-2d-step{step}.png"]
    view = window.section_view
    picture = imageio.imread(tmp_path / asked[0])  # the view, and under it the step's caption
    strip = caption_strip(3 * view.width(), window.step_bar.caption.text(), caption_pixels(view, 3))
    assert picture.shape == (3 * view.height() + len(strip), 3 * view.width(), 3)
    assert np.array_equal(picture[3 * view.height() :], strip)
    monkeypatch.setattr(AnimationDialog, "exec", lambda dialog: QDialog.DialogCode.Accepted)
    actions["&Animation of the steps (GIF/MP4)…"].trigger()
    assert asked[1] == f"classroom-2d-steps0-{step}.gif"
    frames = imageio.imread(tmp_path / asked[1], index=None)
    assert frames.shape[1:] == (800, 1280, 3)  # the dialog's defaults: all the steps, 6 frames each
    pixels = caption_pixels(view, frame_scale(view, 1280))
    last = frames[-1][800 - caption_height(pixels) :]  # the last step's caption under its picture
    assert _difference(last, caption_strip(1280, window.step_bar.caption.text(), pixels)) < 3.0
    total = sum(imageio.immeta(tmp_path / asked[1], index=i)["duration"] for i in range(len(frames)))
    assert abs(1000 * Animation(0, step).seconds - total) <= 5  # each frame ends at its nearest 1/100 s
