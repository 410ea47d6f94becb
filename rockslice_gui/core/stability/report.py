"""A body's factor of safety written out with its numbers, as a lecturer would on the board."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .analysis import BodyStability

__all__ = ["factor_of_safety_text"]

_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _force(value: float, unit: str) -> str:
    return f"{value:,.0f} {unit}" if abs(value) >= 10 else f"{value:.3g} {unit}"


def _release_text(count: int, force: float | None, unit: str) -> str:
    """The release faces' line: what they add to the resisting force (``settings.release_cohesion``),
    or that they add nothing (``force`` None, the textbook rule)."""
    faces = f"{count} release {'face' if count == 1 else 'faces'}"  # parallel to s, no normal force
    if force is None:
        return f"{faces}: no resistance"
    return f"{faces}: ΣcA = {'0' if force == 0 else _force(force, unit)}"


def factor_of_safety_text(body: BodyStability, dimension: int) -> str:
    """``N₁ = 2,938 kN/m, φ₁ = 25°, c₁A₁ = 208 kN/m; W·s = 1,696 kN/m → FS = 0.93`` for a body
    with a mode (kN in 3-D, kN per metre of width in 2-D), one line per sliding face, one for
    the release faces if there are any (their ``ΣcA`` when ``settings.release_cohesion`` counts
    it) and one for the driving force; a short reason without a mode."""
    unit = "kN" if dimension == 3 else "kN/m"
    mode = body.mode
    if mode is None:
        if not body.removable:
            return "no direction leaves every contact: it cannot move"
        return "removable, but gravity presses it onto its contacts: no mode, no FS"
    parts = []
    for number, (plane, force) in enumerate(zip(mode.planes, mode.normal_forces, strict=True), start=1):
        k = str(number).translate(_SUBSCRIPTS)
        friction = math.degrees(math.atan(body.planes[plane].tan_friction))
        cohesion = body.planes[plane].cohesion_force
        parts.append(
            f"N{k} = {_force(force, unit)}, φ{k} = {friction:.3g}°, "
            f"c{k}A{k} = {'0' if cohesion == 0 else _force(cohesion, unit)}"
        )
    if not parts:
        parts.append("no face holds it")
    if mode.release:
        parts.append(_release_text(len(mode.release), mode.release_force, unit))
    held = ";\n".join(parts)
    return f"{held};\nW·s = {_force(mode.driving, unit)} → FS = {mode.factor_of_safety:.2f}"
