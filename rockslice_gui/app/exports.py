"""File ▸ Export ▸ a picture of the view (PNG) and an animation of the steps (GIF or MP4).

The picture is the view as it is on screen, two to four times its size in pixels, for a slide or
a handout. The animation dialog asks for the steps (first, last), the frames each step gets
(1: the steps alone; more: the player's animation of each cut in between), the frame rate and
the size; the frames are drawn by ``ui.exporter`` while a progress dialog shows how far it is
and can cancel: a cancelled export writes nothing. The block table (CSV) is
``FileActions.export_csv``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QHBoxLayout,
    QInputDialog,
    QLabel,
    QMessageBox,
    QProgressDialog,
    QSpinBox,
    QWidget,
)

from ..core.editing.replay import StepStory, joint_names
from ..ui.player.player import StepPlayer
from .files import FileActions

__all__ = ["Animation", "AnimationDialog", "ViewExports"]

PICTURE_SCALES = (1, 2, 3, 4)
_ANIMATION_FILTER = "Animated GIF (*.gif);;MP4 video (*.mp4)"


@dataclass(frozen=True)
class Animation:
    """What to record: steps ``first`` to ``last``, ``per_step`` frames each, ``fps`` frames a
    second, ``width`` × ``height`` pixels."""

    first: int
    last: int
    per_step: int = 6
    fps: int = 12
    width: int = 1280
    height: int = 800

    @property
    def frame_count(self) -> int:
        return (self.last - self.first + 1) * self.per_step

    @property
    def seconds(self) -> float:
        return self.frame_count / self.fps


def _room_for(dialog: QWidget, title: str, longest: str) -> int:
    """A width in which neither the title (beside the title bar's buttons) nor the longest text
    of the dialog is cut, within the screen (issue 24: "Anima… steps")."""
    metrics = dialog.fontMetrics()
    wanted = max(metrics.horizontalAdvance(title) + 160, metrics.horizontalAdvance(longest) + 60)
    return min(wanted, dialog.screen().availableGeometry().width())


def _spin(low: int, high: int, value: int, suffix: str = "", step: int = 1) -> QSpinBox:
    box = QSpinBox()
    box.setRange(low, high)
    box.setSingleStep(step)
    box.setValue(value)
    box.setSuffix(suffix)
    return box


class AnimationDialog(QDialog):
    """Asks for an ``Animation`` of a run of ``last_step`` steps; ``animation()`` reads it back."""

    def __init__(self, last_step: int, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Animation of the steps")
        defaults = Animation(0, last_step)
        self.first = _spin(0, last_step, defaults.first)
        self.first.setToolTip("Step 0 is the domain, before any joint")
        self.last = _spin(0, last_step, defaults.last)
        self.per_step = _spin(1, 60, defaults.per_step)
        self.per_step.setToolTip("1: one frame a step; more: the animation of each cut in between")
        self.fps = _spin(1, 60, defaults.fps, " frames/s")
        self.width = _spin(64, 3840, defaults.width, " px", 2)
        self.height = _spin(64, 2160, defaults.height, " px", 2)
        self.summary = QLabel()
        size_row = QHBoxLayout()
        size_row.addWidget(self.width)
        size_row.addWidget(QLabel("×"))
        size_row.addWidget(self.height)
        form = QFormLayout(self)
        form.addRow("First step", self.first)
        form.addRow("Last step", self.last)
        form.addRow("Frames per step", self.per_step)
        form.addRow("Frame rate", self.fps)
        form.addRow("Size", size_row)
        form.addRow(self.summary)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self.first.valueChanged.connect(lambda value: self.last.setMinimum(value))
        for box in (self.first, self.last, self.per_step, self.fps):
            box.valueChanged.connect(self._summarise)
        self._summarise()

    def animation(self) -> Animation:
        return Animation(
            self.first.value(),
            self.last.value(),
            self.per_step.value(),
            self.fps.value(),
            self.width.value(),
            self.height.value(),
        )

    def _summarise(self) -> None:
        animation = self.animation()
        self.summary.setText(f"{animation.frame_count} frames, {animation.seconds:.1f} s")


class ViewExports(QObject):
    """The two export actions (``picture``, ``animation``) for the view ``current_view()`` returns,
    stepped by ``player``; paths are asked and errors shown through ``files``."""

    def __init__(
        self,
        files: FileActions,
        player: StepPlayer,
        current_view: Callable[[], QWidget],
        window: QWidget,
    ) -> None:
        super().__init__(window)
        self.files = files
        self.player = player
        self.session = player.session
        self.current_view = current_view
        self.window = window
        self.progress: QProgressDialog | None = None  # while an animation is recorded
        self.picture = QAction("&Picture of the view (PNG)…", window)
        self.picture.setStatusTip("The view as it is now, 2 to 4 times its size in pixels")
        self.picture.triggered.connect(self.export_picture)
        self.animation = QAction("&Animation of the steps (GIF/MP4)…", window)
        self.animation.setStatusTip("A range of steps, each cut animated, as an animated GIF or an MP4 video")
        self.animation.triggered.connect(self.export_animation)
        self.captions = QAction("Step &caption on pictures and animations", window)
        self.captions.setCheckable(True)
        self.captions.setChecked(True)
        self.captions.setStatusTip("Write the step's caption under each exported picture, for handouts")

    def caption(self, step: int) -> str:
        """The step bar's caption of ``step``: what it did, in the paper's words."""
        session = self.session
        return StepStory.of(session.result, step).caption(
            joint_names(session.project), session.project.set_labels
        )

    def _caption(self):
        """The caption of a step for the files written, or ``None`` when captions are off."""
        return self.caption if self.captions.isChecked() and self.session.result is not None else None

    # ---- the picture ----------------------------------------------------------------------------
    def export_picture(self) -> None:
        view = self.current_view()
        choices = [f"{k}× ({k * view.width()} × {k * view.height()} pixels)" for k in PICTURE_SCALES]
        choice, chosen = QInputDialog.getItem(
            self.window, "Picture of the view", "Size:", choices, PICTURE_SCALES.index(2), False
        )
        if not chosen:
            return
        path = self.files.export_path(
            "Export a picture of the view", ".png", "PNG pictures (*.png)", f"step{self.session.step}"
        )
        if path is not None:
            self.write_picture(path, PICTURE_SCALES[choices.index(choice)])

    def write_picture(self, path: Path, scale: int) -> bool:
        """Write the view, ``scale`` times its size, as a PNG at ``path``."""
        if path.suffix.lower() != ".png":
            path = path.with_suffix(".png")
        view = self.current_view()
        caption = self._caption()

        def write() -> None:
            from ..ui.views.exporter import (  # imageio loads here
                caption_pixels,
                caption_strip,
                view_picture,
                write_picture,
            )

            picture = view_picture(view, scale)
            if caption is not None:
                text = caption(self.session.step)
                strip = caption_strip(picture.shape[1], text, caption_pixels(view, scale))
                picture = np.concatenate([picture, strip])
            write_picture(path, picture)

        return self.files.write(path, write)

    # ---- the animation ----------------------------------------------------------------------------
    def export_animation(self) -> None:
        if self.session.busy or self.session.result is None:
            QMessageBox.information(
                self.window, "Animation of the steps", "The project is being sliced: export when it is done."
            )
            return
        view = self.current_view()
        dialog = AnimationDialog(self.session.result.last_step, self.window)
        if dialog.exec() != QDialog.DialogCode.Accepted:
            return
        animation = dialog.animation()
        path = self.files.export_path(
            "Export an animation of the steps",
            ".gif",
            _ANIMATION_FILTER,
            f"steps{animation.first}-{animation.last}",
        )
        if path is not None:
            from ..ui.views.exporter import ANIMATION_SUFFIXES  # imageio loads with it

            if path.suffix.lower() not in ANIMATION_SUFFIXES:
                path = path.with_suffix(".gif")
            self.write_animation(path, animation, view)

    def write_animation(self, path: Path, animation: Animation, view: QWidget | None = None) -> bool:
        """Record ``animation`` of the view to ``path`` (GIF or MP4) with a progress dialog; False if
        it was cancelled (nothing is written then) or failed."""
        view = view or self.current_view()
        total = animation.frame_count
        progress = QProgressDialog(f"Drawing frame 1 of {total}…", "Cancel", 0, total, self.window)
        progress.setWindowTitle("Animation of the steps")
        progress.setMinimumWidth(_room_for(progress, progress.windowTitle(), f"Writing {path.name}…"))
        progress.setWindowModality(Qt.WindowModality.WindowModal)
        progress.setMinimumDuration(0)
        progress.setAutoClose(False)
        progress.setValue(0)
        self.progress = progress

        def advance(done: int, frames: int) -> bool:
            if progress.wasCanceled():
                return False
            progress.setValue(done)
            if done < frames:
                progress.setLabelText(f"Drawing frame {done + 1} of {frames}…")
            else:
                progress.setLabelText(f"Writing {path.name}…")
                progress.setCancelButton(None)  # the file is being finished: too late to cancel
            return not progress.wasCanceled()

        def record() -> bool:
            from ..ui.views.exporter import animation_frames, record_animation  # imageio loads here

            frames = animation_frames(animation.first, animation.last, animation.per_step)
            size = (animation.width, animation.height)
            return record_animation(
                self.player, view, frames, path, size, animation.fps, advance, self._caption()
            )

        try:
            written = self.files.write(path, record)
            cancelled = progress.wasCanceled()
        finally:
            progress.close()
            progress.deleteLater()
            self.progress = None
        if cancelled:
            self.window.statusBar().showMessage("Export cancelled: nothing was written", 5000)
        return written
