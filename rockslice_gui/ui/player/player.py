"""The step player: which step the views show, playing through the steps, animating each one.

It moves the session's step (``Session.set_step``) and, when animation is on, runs each single
step as a transition (``viz.frame.Transition``) on a Qt animation in the GUI thread: views redraw
on ``frame_changed`` and read ``transition``. Nothing blocks: a new request finishes the
transition under way at once (its last frame is the rest frame of its end step) and starts the
next. Jumps (first, last, the timeline, "next cut") do not animate.
"""

from __future__ import annotations

from PySide6.QtCore import QEasingCurve, QObject, QTimer, QVariantAnimation, Signal

from ...core.editing.replay import next_step
from ...viz.frame import Transition

__all__ = ["SPEEDS", "StepPlayer"]

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
"""Playback speeds offered, in steps per second."""

_JUMP_WORDS = {"cut": "cuts a block", "refusal": "refuses a cut", "warning": "warns"}

_BASE_DURATION_MS = 650
"""How long one step's animation takes at 1 step a second (shorter at faster speeds)."""


class StepPlayer(QObject):
    """Steps the ``session`` back and forth; see the module docstring."""

    frame_changed = Signal()  # redraw: the transition moved, or ended
    playing_changed = Signal(bool)
    settings_changed = Signal()  # speed or animation switched
    said = Signal(str)  # a jump that had to start again from the other end, or found nothing

    def __init__(self, session, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.animate = True
        self.speed = 1.0
        self.transition: Transition | None = None
        self._animation = QVariantAnimation(self)
        self._animation.setStartValue(0.0)
        self._animation.setEndValue(1.0)
        self._animation.setEasingCurve(QEasingCurve.Type.InOutCubic)
        self._animation.valueChanged.connect(self._advance)
        self._animation.finished.connect(self._finish)
        self._timer = QTimer(self)
        self._timer.timeout.connect(self._tick)
        session.outcome_changed.connect(self._new_result)

    # ---- state -----------------------------------------------------------------------------
    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    @property
    def step(self) -> int:
        return self.session.step

    @property
    def last_step(self) -> int:
        result = self.session.result
        return 0 if result is None else result.last_step

    def set_speed(self, steps_per_second: float) -> None:
        self.speed = float(steps_per_second)
        if self.playing:
            self._timer.setInterval(self._interval())
        self.settings_changed.emit()

    def set_animate(self, on: bool) -> None:
        self.animate = bool(on)
        if not on:
            self.finish_transition()
        self.settings_changed.emit()

    def _duration(self) -> int:
        return int(_BASE_DURATION_MS / max(0.5, min(self.speed, 4.0)))

    def _interval(self) -> int:
        return max(20, int(1000 / self.speed))

    # ---- moving ----------------------------------------------------------------------------
    def go_to(self, step: int, animate: bool = False) -> None:
        """Show ``step``; a move of one step animates if ``animate`` and animation is on."""
        self.finish_transition()
        step = max(0, min(int(step), self.last_step))
        start = self.session.step
        if step == start:
            return
        if animate and self.animate and abs(step - start) == 1:
            self.transition = Transition(start, step, 0.0)
            self._animation.setDuration(self._duration())
            self._animation.start()
        self.session.set_step(step)  # the views redraw once, at the transition's first frame

    def forward(self) -> None:
        self.go_to(self.session.step + 1, animate=True)

    def back(self) -> None:
        self.go_to(self.session.step - 1, animate=True)

    def first(self) -> None:
        self.pause()
        self.go_to(0)

    def last(self) -> None:
        self.pause()
        self.go_to(self.last_step)

    def jump(self, what: str, backwards: bool = False) -> bool:
        """Go to the next (or previous) step that cuts, refuses or warns; with none after (before)
        the step shown, to the first (last) of the run, and say so (``said``): after a mode switch
        the window shows the last step, and "next refusal" must still find the first one. False,
        and said, if no step does."""
        result = self.session.result
        if result is None:
            return False
        step = self.session.step
        target = next_step(result, step, what, backwards)
        words = _JUMP_WORDS[what]
        if target is not None:
            self.go_to(target)
            return True
        target = next_step(result, result.last_step + 1 if backwards else 0, what, backwards)
        if target is None:
            self.said.emit(f"No step {words}.")
            return False
        self.go_to(target)
        where, which = ("before", "last") if backwards else ("after", "first")
        self.said.emit(f"No step {where} step {step} {words}: the {which} one is step {target}.")
        return True

    # ---- playing ---------------------------------------------------------------------------
    def play(self) -> None:
        if self.playing:
            return
        if self.session.step >= self.last_step:
            self.go_to(0)
        self._timer.start(self._interval())
        self.playing_changed.emit(True)

    def pause(self) -> None:
        if self.playing:
            self._timer.stop()
            self.playing_changed.emit(False)

    def toggle_play(self) -> None:
        if self.playing:
            self.pause()
        else:
            self.play()

    def _tick(self) -> None:
        if self.session.step >= self.last_step:
            self.pause()
            return
        self.forward()
        if (
            self.session.step >= self.last_step
            and not self._animation.state() == self._animation.State.Running
        ):
            self.pause()

    # ---- the animation -------------------------------------------------------------------------
    def finish_transition(self) -> None:
        """End the running animation now, on its last frame."""
        if self.transition is None:
            return
        self._animation.stop()
        self.transition = None
        self.frame_changed.emit()

    def hold(self, step: int, progress: float = 1.0) -> None:
        """Show the animation into ``step`` (from the step before it) ``progress`` of the way
        through, eased as when it plays, and stay there: no animation runs. ``progress`` 1, or step
        0, is the rest frame of ``step``. For exports that draw the in-between frames one by one."""
        self.pause()
        self._animation.stop()
        step = max(0, min(int(step), self.last_step))
        if step > 0 and progress < 1.0:
            eased = self._animation.easingCurve().valueForProgress(max(0.0, progress))
            self.transition = Transition(step - 1, step, eased)
        else:
            self.transition = None
        if step != self.session.step:
            self.session.set_step(step)  # the views redraw, with the transition
        else:
            self.frame_changed.emit()

    def _advance(self, value: float) -> None:
        if self.transition is not None:
            self.transition = Transition(self.transition.start, self.transition.end, float(value))
            self.frame_changed.emit()

    def _finish(self) -> None:
        self.transition = None
        self.frame_changed.emit()
        if self.playing and self.session.step >= self.last_step:
            self.pause()

    def _new_result(self) -> None:
        """A new slicing result: whatever was animating belongs to the old one."""
        self._animation.stop()
        self.transition = None
