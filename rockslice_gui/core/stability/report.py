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


def factor_of_safety_text(body: BodyStability, dimension: int) -> str:
    """``N₁ = 2,938 kN/m, φ₁ = 25°, c₁A₁ = 208 kN/m; W·s = 1,696 kN/m → FS = 0.93`` for a body
    with a mode (kN in 3-D, kN per metre of width in 2-D), one line per sliding face and one for
    the driving force; a short reason without a mode."""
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
    held = ";\n".join(parts) if parts else "no face holds it"
    return f"{held};\nW·s = {_force(mode.driving, unit)} → FS = {mode.factor_of_safety:.2f}"
