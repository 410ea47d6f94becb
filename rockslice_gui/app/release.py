"""View ▸ Release key blocks: the key blocks slide or fall out along their directions, in the view.

A kinematic picture, not a dynamic simulation: each key block (``core.stability``, FS < 1)
translates along its mode's direction — straight down for a falling block, down the face or the
line of two faces for a sliding one — over ``DURATION`` ms, all at once, as if nothing else
moved; no forces, no collisions, no progressive failure. Triggering it again puts them back. The
analysis is of the final blocks, so the action shows the last step first.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, QVariantAnimation
from PySide6.QtGui import QAction

from ..ui.views.view_options import ViewOptions
from .session import Session

__all__ = ["DURATION", "Release"]

DURATION = 1500
"""How long the key blocks take to come out, in ms."""


class Release(QObject):
    """The *Release key blocks* ``action`` and its animation of ``ViewOptions.release``."""

    def __init__(self, session: Session, options: ViewOptions, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.options = options
        self.action = QAction("Re&lease key blocks", self)
        self.action.setShortcut("Ctrl+Shift+L")
        self.action.setStatusTip(
            "The key blocks (FS < 1) slide or fall out along their directions: a kinematic picture,"
            " not a dynamic simulation"
        )
        self.action.triggered.connect(self.toggle)
        self.animation = QVariantAnimation(self)
        self.animation.setDuration(DURATION)
        self.animation.setStartValue(0.0)
        self.animation.setEndValue(1.0)
        self.animation.valueChanged.connect(lambda value: options.set(release=float(value)))
        self._start_when_known = False  # triggered before the analysis was in
        session.outcome_changed.connect(self.reset)
        session.stability_changed.connect(self._analysis_in)

    @property
    def released(self) -> bool:
        """Out, on the way out, or waiting for the analysis to go."""
        return self.options.release > 0.0 or self._start_when_known

    def _analysis_in(self) -> None:
        if self._start_when_known:
            self._start_when_known = False
            self.animation.start()

    def toggle(self) -> None:
        """Release the key blocks, or put them back if they are out (or on their way)."""
        if self.released:
            self.reset()
            return
        session = self.session
        if session.result is None:
            return
        if session.step != session.result.last_step:
            session.set_step(session.result.last_step)
        if session.stability_known:
            self.animation.start()
            return
        self._start_when_known = True  # the first frame moves once the analysis is in
        session.request_stability()

    def reset(self) -> None:
        self._start_when_known = False
        self.animation.stop()
        if self.options.release:
            self.options.set(release=0.0)
