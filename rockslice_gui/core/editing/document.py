"""An open project as the window edits it: the file's JSON tree and the validated ``Project`` it gives.

Every edit goes through ``ProjectDocument.apply``: the change is made on a copy of the tree,
the copy is validated by the same ``parse_project`` that loads files, and only a valid result
replaces the document. An edit the file loader would refuse is therefore refused here with the
loader's own message (``InputError``), and the document can never hold a project that could not
be saved and opened again. Undo and redo are ``commands.CommandStack``'s.

The document is plain Python: the window's session wraps it and turns ``listeners`` into signals.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..files.jsonfile import read_json, write_json_atomic
from ..files.project import FORMAT, VERSION, Project, parse_project
from ..validation.errors import InputError
from .commands import TreePath, get_value

__all__ = ["UNTITLED", "ProjectDocument", "blank_project"]

UNTITLED = "untitled.rockslice.json"
"""What messages call a project that has not been saved yet."""


def blank_project(dimension: int) -> dict[str, Any]:
    """A new project: a 10 m box (3-D) or a 10 m square section (2-D), no joints yet."""
    if dimension not in (2, 3):
        raise ValueError(f"a project is 2-D or 3-D, not {dimension}-D")
    return {
        "format": FORMAT,
        "version": VERSION,
        "title": f"New {dimension}-D project",
        "description": "",
        "dimension": dimension,
        "domain": {"min": [0.0] * dimension, "max": [10.0] * dimension},
        "settings": {"mode": "non-persistent"},
        "joint_sets": [],
        "joints": [],
    }


class ProjectDocument:
    """One open project: ``tree`` (the file's JSON), ``project`` (validated), ``path`` (or ``None``).

    ``read_only`` marks a file that must not be overwritten (a bundled sample): saving it needs a
    new path. ``listeners`` are called with no argument after every change of the tree (an edit,
    an undo, a redo). ``modified`` compares the tree with the one last saved or opened, so undoing back to
    the saved state clears it.
    """

    def __init__(
        self, tree: dict[str, Any], path: str | os.PathLike[str] | None = None, read_only: bool = False
    ) -> None:
        self.path = None if path is None else Path(path)
        self.read_only = read_only
        # a file is named as given when it is opened (like the command line), by its name in edits
        self._project = parse_project(tree, UNTITLED if path is None else str(path))
        self._saved = copy.deepcopy(self._project.raw)
        self.listeners: list[Callable[[], None]] = []

    @classmethod
    def open(cls, path: str | os.PathLike[str], read_only: bool = False) -> ProjectDocument:
        """Read and validate a project file; a bad file raises the loader's ``InputError``."""
        return cls(read_json(path), path, read_only)

    @classmethod
    def restored(
        cls, tree: dict[str, Any], path: str | os.PathLike[str] | None, read_only: bool = False
    ) -> ProjectDocument:
        """A document with unsaved changes brought back (``tree``, e.g. from a recovery file) for
        the file at ``path``: it is marked modified against the file as it is on disk."""
        document = cls(tree, path, read_only)
        on_disk: dict[str, Any] = {}
        if document.path is not None and document.path.is_file():
            try:
                on_disk = read_json(document.path)
            except InputError:
                on_disk = {}
        document._saved = on_disk
        return document

    @classmethod
    def new(cls, dimension: int) -> ProjectDocument:
        return cls(blank_project(dimension))

    @property
    def source(self) -> str:
        """The file's name as messages show it."""
        return UNTITLED if self.path is None else self.path.name

    @property
    def project(self) -> Project:
        return self._project

    @property
    def tree(self) -> dict[str, Any]:
        """The document as the file holds it. Read it; change it only through ``apply``."""
        return self._project.raw

    @property
    def dimension(self) -> int:
        return self._project.dimension

    @property
    def modified(self) -> bool:
        return self.tree != self._saved

    def value(self, path: TreePath) -> Any:
        """The value at ``path`` in the tree (``commands.ABSENT`` if it is not there)."""
        return get_value(self.tree, path)

    def check(self, change: Callable[[dict], None]) -> Project:
        """The project ``change`` would give, validated, without making the change."""
        tree = copy.deepcopy(self.tree)
        change(tree)
        return parse_project(tree, self.source)

    def apply(self, change: Callable[[dict], None]) -> None:
        """Make ``change`` (a function editing a tree in place) if the result is a valid project.

        Raises the loader's ``InputError`` and leaves the document as it was otherwise.
        """
        self._project = self.check(change)
        self._notify()

    def save(self, path: str | os.PathLike[str] | None = None) -> None:
        """Write the project atomically to ``path`` (default: where it came from).

        On failure (``OSError``) the file on disk is left as it was and so is the document.
        """
        target = self.path if path is None else Path(path)
        if target is None or (path is None and self.read_only):
            raise ValueError(f"{self.source} needs a new path to be saved to")
        write_json_atomic(target, self.tree)
        renamed = target != self.path
        self.path = target
        self.read_only = False
        self._saved = copy.deepcopy(self.tree)
        if renamed:
            self._project = parse_project(self.tree, self.source)  # messages now name the new file
        self._notify()

    def _notify(self) -> None:
        for listener in list(self.listeners):
            listener()
