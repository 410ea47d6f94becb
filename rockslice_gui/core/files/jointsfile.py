"""The joints file (``rockslice generate --out``): format ``rockslice-joints`` version 1.

``{"format": "rockslice-joints", "version": 1, "dimension": 3, "joints": [...]}``: every joint of
the project, explicit and generated, in the order the project's ``sequence`` slices them, each
in the explicit form of a project file's ``joints``. Put them in a project's ``joints`` (without
its ``joint_sets``) with ``"sequence": "as-listed"`` and the other settings as they were, and
the project slices to the same blocks. It sits above ``project`` (it reads a whole project) and
``jointsets`` (whose joints it writes), so that neither of those needs the other to write it.
"""

from __future__ import annotations

from typing import Any

from ..geometry.joint import FaceKind, Joint
from ..slicing.sequence import order_joints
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
    """The ``rockslice-joints`` document of a project (``rockslice generate --out``).

    Every joint, explicit and generated, in slicing order (``sequence.order_joints``), each in
    the explicit form of a project's ``joints``; ``set`` is what named its set in the project (a
    joint set's name, or an explicit joint's ``set`` as written), so sets stay apart and keep
    their order for ``end_at_earlier_sets``.
    """
    ordered = order_joints(project.joints, project.sequence)
    return {
        "format": JOINTS_FORMAT,
        "version": JOINTS_VERSION,
        "dimension": project.dimension,
        "joints": [explicit_form(joint, project.set_labels.get(joint.joint_set)) for joint in ordered],
    }
