"""Sets of explicit joints: joints of the file's ``joints`` that share a ``set`` no entry of
``joint_sets`` generates (the classroom cube's "bedding", "J1", "J2").

The loader gives each such name a set index after the generated sets' (``Project.set_labels``);
nothing else lists them, so the window shows them from here, and turns them as one.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..files.project import Project

__all__ = ["NamedSet", "named_sets", "set_words"]


@dataclass(frozen=True)
class NamedSet:
    """``name`` (as the file writes it), the set ``index`` the loader gave it, and its explicit
    joints (indices into ``project.joints``, in the file's order)."""

    index: int
    name: str
    joints: tuple[int, ...]


def named_sets(project: Project) -> list[NamedSet]:
    """The sets of explicit joints of ``project``, by set index."""
    members: dict[int, list[int]] = {}
    for joint in project.joints[: project.explicit_count]:
        if joint.joint_set is not None and joint.joint_set >= len(project.joint_sets):
            members.setdefault(joint.joint_set, []).append(joint.index)
    return [
        NamedSet(index, str(project.set_labels.get(index, index)), tuple(joints))
        for index, joints in sorted(members.items())
    ]


def set_words(name: str, joint_names: list[str]) -> str:
    """How a table shows a set's name: ``"set J1"`` where a joint has the same name (the classroom
    cube's set "J1" holds joints J3 and J4, and joint J1 is in set "bedding"), else the name."""
    return f"set {name}" if name in joint_names else name
