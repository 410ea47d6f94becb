"""Files shipped with the program: the samples and the window's resources.

The wheel puts ``samples/`` and ``resources/`` inside the package (``pyproject.toml``'s
``force-include``), where ``importlib.resources`` finds them; an editable install from the
repository reads them from the repository's top level instead.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_SAMPLE", "Sample", "bundled_folder", "explain", "glossary", "resource", "samples"]

DEFAULT_SAMPLE = "classroom-3d.rockslice.json"
"""The sample the window opens when it is given no project."""


def bundled_folder(name: str) -> Path:
    """The folder ``name`` (``"samples"`` or ``"resources"``) shipped with the program."""
    packaged = resources.files("rockslice_gui").joinpath(name)
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(__file__).resolve().parent.parent / name


def resource(*parts: str) -> Path:
    """A file among the window's resources: ``resource("icons", "rockslice.svg")``."""
    return bundled_folder("resources").joinpath(*parts)


@cache
def glossary() -> dict[str, dict[str, str]]:
    """The glossary of the paper's terms: ``{"dip": {"title", "text", "ref"}, ...}``."""
    return json.loads(resource("glossary.json").read_text(encoding="utf-8"))


def explain(term: str) -> str:
    """The glossary's rich-text tooltip for ``term`` (empty if the term is not in it)."""
    entry = glossary().get(term)
    if entry is None:
        return ""
    ref = f" <i>({entry['ref']})</i>" if entry.get("ref") else ""
    return f"<b>{entry['title']}</b>{ref}<br>{entry['text']}"


@dataclass(frozen=True)
class Sample:
    """A bundled sample project: its file, title, description and dimension."""

    path: Path
    title: str
    description: str
    dimension: int


def _sample(path: Path) -> Sample:
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return Sample(
        path, str(data.get("title", path.stem)), str(data.get("description", "")), int(data["dimension"])
    )


def samples() -> list[Sample]:
    """Every bundled sample, 2-D ones first, then by file name."""
    found = [_sample(path) for path in sorted(bundled_folder("samples").glob("*.rockslice.json"))]
    return sorted(found, key=lambda sample: (sample.dimension, sample.path.name))
