"""The joints file (``rockslice generate --out``): format ``rockslice-joints`` version 1.

``{"format": "rockslice-joints", "version": 1, "dimension": 3, "joints": [...]}``, each joint in
the explicit form of a project file's ``joints``, ready to be pasted into one. It sits above
``project`` (it reads a whole project) and ``jointsets`` (whose joints it writes), so that
neither of those needs the other to write it.
"""

from __future__ import annotations

from typing import Any

from .joint import FaceKind, Joint
from .project import Project

__all__ = ["JOINTS_FORMAT", "JOINTS_VERSION", "explicit_form", "joints_document"]

JOINTS_FORMAT = "rockslice-joints"
JOINTS_VERSION = 1


def explicit_form(joint: Joint, set_label: int | str | None) -> dict[str, Any]:
    """A joint as an entry of a project file's ``joints`` (it loads back to the same joint)."""
    entry: dict[str, Any] = {**joint.orientation, "point": [float(x) + 0.0 for x in joint.centre]}
    if joint.extent is not None:
        entry["extent"] = dict(joint.extent.description)
    entry["kind"] = joint.kind.label
    if joint.kind == FaceKind.BOUNDARY:
        entry["boundary_side"] = joint.boundary_side
    entry.update(friction=joint.friction, cohesion=joint.cohesion)
    if set_label is not None:
        entry["set"] = set_label
    return entry


def joints_document(project: Project) -> dict[str, Any]:
    """The ``rockslice-joints`` document of the joints a project's sets generate (``rockslice generate``).

    Each joint is in the explicit form of a project's ``joints``, ``set`` being its set's name.
    """
    names = [joint_set.name for joint_set in project.joint_sets]
    return {
        "format": JOINTS_FORMAT,
        "version": JOINTS_VERSION,
        "dimension": project.dimension,
        "joints": [explicit_form(joint, names[joint.joint_set]) for joint in project.generated_joints],
    }
