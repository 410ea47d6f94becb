"""A label that never outgrows its panel: its text wrapped to the lines its height holds, the last
line elided ("…"), the whole text in its tooltip when any of it is cut (issue 24).

``text()`` is the whole text (as given to ``setText``); what is painted is what fits.
``set_lines(n)`` fixes the height to ``n`` lines of the label's font, so that the widgets around it
do not move when the text changes. Its width is the panel's, never the text's: a long value wraps
or is elided instead of widening the window.
"""

from __future__ import annotations

import html

from PySide6.QtCore import Qt
from PySide6.QtGui import QFontMetricsF, QTextLayout
from PySide6.QtWidgets import QLabel, QSizePolicy, QWidget

__all__ = ["FittedLabel"]


def fitted_lines(text: str, metrics: QFontMetricsF, font, width: float, lines: int) -> list[str]:
    """``text`` word-wrapped at ``width`` pixels into at most ``lines`` lines, the last elided if
    the text needs more."""
    shown: list[str] = []
    paragraphs = text.split("\n")
    for number, paragraph in enumerate(paragraphs):
        layout = QTextLayout(paragraph, font)
        layout.beginLayout()
        starts = []
        while True:
            line = layout.createLine()
            if not line.isValid():
                break
            line.setLineWidth(width)
            starts.append((line.textStart(), line.textLength()))
        layout.endLayout()
        for index, (start, length) in enumerate(starts or [(0, 0)]):
            if len(shown) == lines - 1 and (index < len(starts) - 1 or number < len(paragraphs) - 1):
                rest = " ".join([paragraph[start:], *paragraphs[number + 1 :]])
                shown.append(metrics.elidedText(rest, Qt.TextElideMode.ElideRight, width))
                return shown
            shown.append(paragraph[start : start + length].rstrip())
    return shown


class FittedLabel(QLabel):
    """See the module docstring; ``tip`` is the tooltip it always has (an explanation), after
    the whole text when that is cut."""

    def __init__(self, text: str = "", lines: int | None = 1, tip: str = "", parent: QWidget | None = None):
        super().__init__(parent)
        self._text = ""
        self._tip = tip
        self._lines = lines
        self.cut = False  # whether some of the text is not shown (then it is in the tooltip)
        self.setTextFormat(Qt.TextFormat.PlainText)
        self.setWordWrap(False)  # the lines are broken here, where they are counted
        self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.setMinimumWidth(24)
        if lines is not None:
            self.set_lines(lines)
        else:
            self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Ignored)
        self.setText(text)

    def set_lines(self, lines: int) -> None:
        """Exactly ``lines`` lines high, in the label's font (call again after changing the font)."""
        self._lines = lines
        margins = self.contentsMargins()
        spacing = QFontMetricsF(self.font()).lineSpacing()
        self.setFixedHeight(round(lines * spacing) + 2 + margins.top() + margins.bottom())
        self._fit()

    def text(self) -> str:  # the whole text, not the part painted
        return self._text

    def setText(self, text: str) -> None:
        self._text = text
        self._fit()

    def set_tip(self, tip: str) -> None:
        self._tip = tip
        self._fit()

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._fit()

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == event.Type.FontChange:  # a style sheet's font arrives when polished
            if self._lines is not None:
                self.set_lines(self._lines)
            else:
                self._fit()

    def _room(self) -> int:
        """The lines the label's height holds."""
        if self._lines is not None:
            return self._lines
        spacing = QFontMetricsF(self.font()).lineSpacing()
        return max(1, int((self.contentsRect().height() - 2) // spacing))

    def _fit(self) -> None:
        metrics = QFontMetricsF(self.font())
        width = max(1.0, self.contentsRect().width() - 2.0)
        shown = fitted_lines(self._text, metrics, self.font(), width, self._room())
        self.cut = " ".join(shown).split() != self._text.split()
        super().setText("\n".join(shown))
        whole = html.escape(self._text, quote=False) if self.cut else ""
        self.setToolTip("<br><br>".join(part for part in (whole, self._tip) if part))
