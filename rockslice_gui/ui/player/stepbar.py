"""The step bar under the views: |< < ▶ > >|, a timeline over every step with marks where cuts were
refused (red) and where the step log warns (orange), the speed, animation on or off, jumps to the
next step that cuts, refuses or warns, and the step's caption and explanation.

Keys (while the views or the bar have the focus): Left / Right step, Space plays and pauses,
Home / End go to the first and last step; Page Up / Page Down (a presenter's clicker) step from
anywhere in the window.
"""

from __future__ import annotations

import html

from PySide6.QtCore import QRect, QSize, Qt
from PySide6.QtGui import QColor, QFontMetrics, QIcon, QKeySequence, QPainter, QShortcut
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QMenu,
    QSlider,
    QStyle,
    QStyleOptionSlider,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ...bundled import explain
from ...core.editing.replay import StepStory, joint_names
from ...core.slicing.steplog import JointStep
from .fitted import FittedLabel
from .player import SPEEDS, StepPlayer

__all__ = ["StepBar", "Timeline"]

_REFUSED = QColor("#d62728")
_WARNED = QColor("#ff8c00")


class Timeline(QSlider):
    """A slider over the steps that marks the steps with refused cuts and with warnings."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(Qt.Orientation.Horizontal, parent)
        self.refused: list[int] = []
        self.warned: list[int] = []
        self.setMinimumWidth(80)
        self.setPageStep(10)

    def set_marks(self, refused: list[int], warned: list[int]) -> None:
        self.refused, self.warned = refused, warned
        self.update()

    def paintEvent(self, event) -> None:
        super().paintEvent(event)
        if not (self.refused or self.warned) or self.maximum() <= self.minimum():
            return
        option = QStyleOptionSlider()
        self.initStyleOption(option)
        groove = self.style().subControlRect(
            QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderGroove, self
        )
        handle = self.style().subControlRect(
            QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderHandle, self
        )
        span = groove.width() - handle.width()
        painter = QPainter(self)
        for steps, colour in ((self.warned, _WARNED), (self.refused, _REFUSED)):
            painter.setPen(colour)
            for step in steps:
                x = (
                    groove.left()
                    + handle.width() // 2
                    + round(span * (step - self.minimum()) / (self.maximum() - self.minimum()))
                )
                painter.fillRect(QRect(x - 1, groove.top() - 4, 3, 5), colour)
        painter.end()


def _button(icon: QIcon, tip: str, slot, parent: QWidget) -> QToolButton:
    button = QToolButton(parent)
    button.setIcon(icon)
    button.setIconSize(QSize(22, 22))
    button.setToolTip(tip)
    button.clicked.connect(slot)
    return button


class StepBar(QWidget):
    """See the module docstring; ``caption`` and ``explanation`` say what the step shown did."""

    def __init__(self, session, player: StepPlayer, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.player = player
        icon = self.style().standardIcon
        pixmaps = QStyle.StandardPixmap
        self.first = _button(
            icon(pixmaps.SP_MediaSkipBackward), "First step: the domain (Home)", player.first, self
        )
        self.back = _button(
            icon(pixmaps.SP_MediaSeekBackward), "One step back (Left, Page Up)", player.back, self
        )
        self.play = _button(icon(pixmaps.SP_MediaPlay), "Play / pause (Space)", player.toggle_play, self)
        self.forward = _button(
            icon(pixmaps.SP_MediaSeekForward), "One step forward (Right, Page Down)", player.forward, self
        )
        self.last = _button(
            icon(pixmaps.SP_MediaSkipForward), "Last step: the finished rock mass (End)", player.last, self
        )
        self._icons = (icon(pixmaps.SP_MediaPlay), icon(pixmaps.SP_MediaPause))
        self.timeline = Timeline(self)
        self.timeline.setToolTip("Every step of the slicing; red marks: refused cuts, orange: warnings")
        self.timeline.valueChanged.connect(self._dragged)
        self.speed = QComboBox(self)
        for speed in SPEEDS:
            self.speed.addItem(f"{speed:g}/s", speed)
        self.speed.setCurrentIndex(SPEEDS.index(1.0))
        self.speed.setToolTip("Playback speed, in steps a second")
        self.speed.currentIndexChanged.connect(lambda _: player.set_speed(self.speed.currentData()))
        self.animate = QCheckBox("Animate", self)
        self.animate.setChecked(player.animate)
        self.animate.setToolTip(
            "Animate each cut: the two children part and settle; a refused cut snaps back"
        )
        self.animate.toggled.connect(player.set_animate)
        self.jumps = QToolButton(self)
        self.jumps.setText("Jump")
        self.jumps.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        menu = QMenu(self.jumps)
        for what, title in (("cut", "cuts"), ("refusal", "refuses a cut"), ("warning", "warns")):
            menu.addAction(f"Next step that {title}", lambda w=what: player.jump(w))
            menu.addAction(f"Previous step that {title}", lambda w=what: player.jump(w, backwards=True))
        self.jumps.setMenu(menu)
        indicator = self.style().pixelMetric(QStyle.PixelMetric.PM_MenuButtonIndicator)
        self.jumps.setMinimumWidth(self.jumps.sizeHint().width() + indicator)  # the arrow beside "Jump"
        self.badge = QLabel(self)
        self.badge.setObjectName("badge")
        self.badge.setStyleSheet(
            "QLabel#badge { background: #cb181d; color: white; padding: 1px 8px; border-radius: 8px; }"
        )
        self.badge.setToolTip(explain("warnings"))
        self.badge.hide()
        self.caption = FittedLabel("", 2, parent=self)  # two lines, the rest in its tooltip
        self.caption.setObjectName("caption")
        self.caption.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self._compact = False
        story = QWidget(self)  # the note and the explanation: five lines, whatever they say
        self.story = story
        self.explanation = FittedLabel("", None, parent=story)  # the lines the note leaves it
        self.explanation.setObjectName("explanation")
        self.explanation.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.note = FittedLabel("", 1, parent=story)  # what a jump found, until the step changes again
        self.note.setObjectName("note")
        self.note.setStyleSheet("QLabel#note { color: #1f4e79; font-style: italic; }")
        self.note.hide()
        story_layout = QVBoxLayout(story)
        story_layout.setContentsMargins(0, 0, 0, 0)
        story_layout.setSpacing(0)
        story_layout.addWidget(self.note)
        story_layout.addWidget(self.explanation, 1)
        self._fix_heights()
        self._note_step = -1
        player.said.connect(self._say)
        controls = QHBoxLayout()
        controls.setContentsMargins(4, 2, 4, 0)
        for widget in (self.first, self.back, self.play, self.forward, self.last):
            controls.addWidget(widget)
        controls.addWidget(self.timeline, 1)
        for widget in (self.speed, self.animate, self.jumps):
            controls.addWidget(widget)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 4)
        layout.setSpacing(2)
        layout.addLayout(controls)
        heading = QHBoxLayout()
        heading.addWidget(self.badge)
        heading.addWidget(self.caption, 1)
        layout.addLayout(heading)
        layout.addWidget(story)
        self._names: list[str] = []
        session.outcome_changed.connect(self._new_result)
        session.step_changed.connect(lambda _: self._show_step())
        session.document_replaced.connect(self._new_result)
        player.playing_changed.connect(lambda playing: self.play.setIcon(self._icons[bool(playing)]))
        self._new_result()

    def set_text_scale(self, scale: float) -> None:
        """Larger caption and explanation (presentation mode), still two and five lines."""
        for label, base in ((self.caption, 11.0), (self.explanation, 9.5), (self.note, 9.5)):
            font = label.font()
            font.setPointSizeF(base * scale)
            label.setFont(font)
        for button in (self.first, self.back, self.play, self.forward, self.last):
            button.setIconSize(QSize(round(22 * scale), round(22 * scale)))
        self._fix_heights()

    def compact(self) -> None:
        """Only the buttons and a line for what a jump found (Compare modes, whose columns each
        say what their step did)."""
        self._compact = True
        self.caption.hide()
        self.explanation.hide()
        self._fix_heights()

    def _fix_heights(self) -> None:
        """The caption two lines, the note and the explanation five, so that the buttons and the
        view stay where they are from step to step (issue 24); what does not fit is elided, the
        whole text in the label's tooltip."""
        self.caption.set_lines(2)
        self.note.set_lines(1)
        if self._compact:
            self.story.setFixedHeight(self.note.height())
            return
        spacing = QFontMetrics(self.explanation.font()).lineSpacing()
        self.story.setFixedHeight(5 * spacing + 4)

    def add_shortcuts(self, area: QWidget, window: QWidget) -> None:
        """Left / Right / Space / Home / End while ``area`` has the focus; Page Up / Down anywhere."""
        local = Qt.ShortcutContext.WidgetWithChildrenShortcut
        for key, slot in (
            (Qt.Key.Key_Left, self.player.back),
            (Qt.Key.Key_Right, self.player.forward),
            (Qt.Key.Key_Space, self.player.toggle_play),
            (Qt.Key.Key_Home, self.player.first),
            (Qt.Key.Key_End, self.player.last),
        ):
            shortcut = QShortcut(QKeySequence(key), area)
            shortcut.setContext(local)
            shortcut.activated.connect(slot)
        for key, slot in ((Qt.Key.Key_PageUp, self.player.back), (Qt.Key.Key_PageDown, self.player.forward)):
            shortcut = QShortcut(QKeySequence(key), window)
            shortcut.setContext(Qt.ShortcutContext.WindowShortcut)
            shortcut.activated.connect(slot)

    def _new_result(self) -> None:
        result = self.session.result
        self._names = joint_names(self.session.project)
        self.timeline.blockSignals(True)
        self.timeline.setRange(0, 0 if result is None else result.last_step)
        self.timeline.blockSignals(False)
        if result is not None:
            refused = [r.step for r in result.steps if isinstance(r, JointStep) and len(r.refusals)]
            warned = [r.step for r in result.steps if r.warnings]
            self.timeline.set_marks(refused, warned)
        self._show_step()

    def _say(self, text: str) -> None:
        self.note.setText(text)
        self.note.show()
        self._note_step = self.session.step

    def _dragged(self, value: int) -> None:
        if value != self.session.step:
            self.player.go_to(value)

    def _show_step(self) -> None:
        session = self.session
        result = session.result
        if result is None:
            self.caption.setText("Slicing…")
            self.explanation.setText("")
            return
        step = session.step
        if step != self._note_step:
            self.note.hide()
        self.timeline.blockSignals(True)
        self.timeline.setValue(step)
        self.timeline.blockSignals(False)
        story = StepStory.of(result, step)
        sets = session.project.set_labels
        names = (
            self._names if len(self._names) == len(session.project.joints) else joint_names(session.project)
        )
        self.caption.setText(story.caption(names, sets))
        failed = sum(1 for r in story.refusals if r.reason == "lp-not-optimal")
        if story.warnings:
            what = f"{failed} LP not optimal" if failed else f"{len(story.warnings)} warning"
            self.badge.setText(f"⚠ {what}")
            self.badge.setToolTip("<br>".join(html.escape(w, quote=False) for w in story.warnings))
        self.badge.setVisible(bool(story.warnings))
        self.explanation.setText(story.explanation(names, sets))
        self.back.setEnabled(step > 0)
        self.first.setEnabled(step > 0)
        self.forward.setEnabled(step < result.last_step)
        self.last.setEnabled(step < result.last_step)
