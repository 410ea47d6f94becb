"""The LP inspector: for the step shown and the block picked, the LP that decided it, written out.

Eq. 7 (a persistent joint) or Eq. 16 (with the polygon's edges) as the slicer posed it — the
rows come from ``core.slicing.subdivision.joint_lp``, the function that builds them for the solver, so
the inspector cannot show a different LP — with every row's numbers and the face or edge it
comes from, the status, the slack ``s`` and the witness point the step log recorded (the views
draw it), and the verdict in a sentence: the cut, the miss, the refusal and its reason, or the
bounding volume that culled the block without an LP (Fig. 18). Terms link to the glossary.
"""

from __future__ import annotations

import html

import numpy as np
from PySide6.QtCore import QUrl
from PySide6.QtGui import QCursor
from PySide6.QtWidgets import QTextBrowser, QToolTip, QVBoxLayout, QWidget

from ...bundled import explain
from ...core.editing.replay import LPDecision, StepStory, joint_names, lp_decision
from ...core.geometry.joint import FaceKind

__all__ = ["LPInspector"]

_VERDICT_COLOURS = {
    "cut": "#d6007a",
    "refused": "#cb181d",
    "failed": "#cb181d",
    "miss": "#00897b",
    "touch": "#00897b",
    "culled": "#757575",
    "absent": "#757575",
}
_AXES = ("x", "y", "z")


def _term(word: str, term: str) -> str:
    return f'<a href="glossary:{term}" style="color:#1f4e79; text-decoration:none">{word}</a>'


def _number(value: float) -> str:
    return f"{value:+.4g}" if abs(value) >= 1e-12 else "0"


class LPInspector(QWidget):
    """See the module docstring; ``decision`` is what it shows (``core.editing.replay.LPDecision``)."""

    def __init__(self, session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.decision: LPDecision | None = None
        self.text = QTextBrowser(self)
        self.text.setOpenLinks(False)
        self.text.highlighted.connect(self._hover)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.text)
        session.selection_changed.connect(self.refresh)
        session.step_changed.connect(lambda _: self.refresh())
        session.outcome_changed.connect(self.refresh)
        self.refresh()

    def _hover(self, url: QUrl) -> None:
        address = url.toString()
        if address.startswith("glossary:"):
            QToolTip.showText(QCursor.pos(), explain(address.removeprefix("glossary:")), self.text)

    # ---- what it shows -------------------------------------------------------------------------
    def refresh(self) -> None:
        session, result = self.session, self.session.result
        block = session.selection.block
        self.decision = None
        if result is None:
            self.text.setHtml("<p>Slicing…</p>")
            return
        story = StepStory.of(result, session.step)
        if story.kind != "joint":
            self.text.setHtml(
                f"<p>{html.escape(story.caption())}</p><p>No joint, so no LP, at this step.</p>"
            )
            return
        if block is None or block >= len(result.blocks):
            self.text.setHtml(
                f"<p><b>Step {story.step}</b>: pick a block to see the {_term('LP', 'slack')} that "
                f"decided it ({'Eq. 7' if story.persistent else 'Eq. 16'}).</p>"
            )
            return
        self.decision = lp_decision(result, session.step, block)
        self.text.setHtml(self._page(self.decision, story))

    def _page(self, decision: LPDecision, story: StepStory) -> str:
        project = self.session.project
        names = joint_names(project) if len(self.session.result.joints) == len(project.joints) else []
        colour = _VERDICT_COLOURS[decision.verdict]
        parts = [
            f"<p><b>Step {story.step}</b>, block {decision.block}"
            + (
                f" (picked: {self.session.selection.block})"
                if decision.block != self.session.selection.block
                else ""
            )
            + "</p>",
            f'<p style="color:{colour}; font-weight:bold">{html.escape(decision.text)}</p>',
        ]
        if decision.model is not None:
            parts.append(self._lp_table(decision, names))
        marks = (
            self.session.shapes.redundant_faces(decision.block) if self.session.shapes is not None else None
        )
        if marks is not None:
            parts.append(
                f"<p>Block {decision.block}: {len(marks)} faces, {int(marks.sum())} "
                f"{_term('redundant', 'redundant')} (Eq. 8, drawn dashed).</p>"
            )
        return "".join(parts)

    def _source(self, kind: str, index: int, names: list[str]) -> str:
        if kind == "edge":
            if self.session.result.dimension == 2:  # a trace's edges are its two ends (Eq. 16)
                return f"end {index + 1} of the joint's {_term('trace', 'extent')}"
            return f"edge {index + 1} of the joint's {_term('polygon', 'extent')}"
        faces = self.session.result.blocks[self.decision.block].faces
        joint = int(faces.joints[index])
        face_kind = FaceKind(int(faces.kinds[index]))
        if joint < 0:
            return f"face {index}: the domain"
        name = names[joint] if joint < len(names) else f"#{joint + 1}"
        return f"face {index}: {face_kind.label} {name}"

    def _lp_table(self, decision: LPDecision, names: list[str]) -> str:
        model, solve = decision.model, decision.solve
        dim = model.normals.shape[1]
        axes = _AXES[:dim]
        witness = np.asarray(solve.point) if solve is not None and solve.status == "optimal" else None
        s = solve.s if solve is not None else float("nan")
        tolerance = 1e-6 * self.session.result.tolerances.length
        header = "".join(f"<th>{a}</th>" for a in axes)
        rows = [
            f"<p>{model.equation}: {_term('minimise s', 'slack')} over ({', '.join(axes)}, s) subject to</p>",
            '<table cellspacing="0" cellpadding="3" border="1" style="border-collapse:collapse">',
            f"<tr><th>row</th>{header}<th></th><th>d</th><th>a·x* − d</th></tr>",
        ]
        for (kind, index), normal, offset in zip(model.sources, model.normals, model.offsets, strict=True):
            coefficients = "".join(f"<td align='right'>{_number(c)}</td>" for c in normal)
            at = "" if witness is None else float(normal @ witness - offset)
            active = witness is not None and abs(at - s) <= tolerance  # the rows that hold the optimum
            style = ' style="background:#fff3c4"' if active else ""
            shown = "" if witness is None else _number(at)
            rows.append(
                f"<tr{style}><td>{self._source(kind, index, names)}</td>{coefficients}<td>− s ≤</td>"
                f"<td align='right'>{_number(offset)}</td><td align='right'>{shown}</td></tr>"
            )
        plane = "".join(f"<td align='right'>{_number(c)}</td>" for c in model.plane_normal)
        rows.append(
            f"<tr><td>the joint's plane (Eq. 4)</td>{plane}<td>=</td>"
            f"<td align='right'>{_number(model.plane_offset)}</td><td></td></tr></table>"
        )
        if solve is not None:
            point = "" if witness is None else ", ".join(f"{v:.4g}" for v in witness)
            rows.append(
                f"<p>Status: {html.escape(solve.status)}; {_term('s', 'slack')} = {_number(s)}"
                + (f"; witness point x* = ({point}) (drawn in the view)" if point else "")
                + ". Shaded rows hold the optimum: there a·x* − d = s.</p>"
            )
        return "".join(rows)
