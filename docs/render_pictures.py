"""Render the pictures in docs/images from the samples' VTK output (run under Xvfb).

    xvfb-run -a .venv/bin/python docs/render_pictures.py

Each picture is made the way a user would make it: ``rockslice slice SAMPLE --mode M --vtk
OUT.vtm``, then the ``.vtm`` read back with pyvista and drawn off-screen. Fractures (the
``faces`` layer) are coloured by the set that made them, with the set colours of the project.

* ``hudson-plan.png``: Hudson's limestone in plan, non-persistent (paper Fig. 16 and 19e): the
  blocks and fracture traces cut at 0.5 m below the pavement, North up, East to the right.
* ``hudson-plan-paper-only.png``: the same joints by the paper's Eq. 16 alone, without this
  program's ``end_at_earlier_sets`` (which makes the T-endings of the first picture).
* ``vajont-modes.png``: the Vajont section, persistent and non-persistent side by side (Fig. 24).
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pyvista as pv

from rockslice_gui.cli import main as rockslice
from rockslice_gui.core.rockmass.jointsets import PALETTE

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = ROOT / "samples"
IMAGES = ROOT / "docs" / "images"
KIND_COLOURS = {"boundary": "#404040", "construction": "#e31a1c"}
NO_SET = "#6a3d9a"  # a rock joint given without a set: Vajont's fictitious joint at the knee
BLOCK_COLOURS = ("#f3efe6", "#e9e2d3", "#ede8dc", "#e4dccb", "#f0ebe0")
BOUNDARY_GREY = "#b0b0b0"


def sliced(sample: str, mode: str, folder: Path, settings: dict | None = None) -> pv.MultiBlock:
    """The sample sliced by the command line in ``mode``, read back from its ``.vtm``; with
    ``settings``, a copy of the sample with those settings changed (as a user would edit it)."""
    project = SAMPLES / f"{sample}.rockslice.json"
    if settings:
        document = json.loads(project.read_text(encoding="utf-8"))
        document["settings"].update(settings)
        project = folder / f"{sample}-edited.rockslice.json"
        project.write_text(json.dumps(document), encoding="utf-8")
    out = folder / f"{sample}-{mode}.vtm"
    status = rockslice(["slice", str(project), "--mode", mode, "--vtk", str(out)])
    if status != 0:
        sys.exit(f"rockslice slice {sample} --mode {mode} failed ({status})")
    return pv.read(out)


def set_colours(sample: str) -> dict[str, str]:
    """The colour of each set the sample names: its ``colour``, else the palette by position."""
    document = json.loads((SAMPLES / f"{sample}.rockslice.json").read_text(encoding="utf-8"))
    colours = {
        entry["name"]: entry.get("colour", PALETTE[i % len(PALETTE)])
        for i, entry in enumerate(document.get("joint_sets", []))
    }
    for joint in document.get("joints", []):
        label = joint.get("set")
        if label is not None and str(label) not in colours:
            colours[str(label)] = PALETTE[len(colours) % len(PALETTE)]
    return colours


def face_colour(faces: pv.PolyData, index: int, colours: dict[str, str]) -> str:
    """A face's colour: its set's, or its kind's for a boundary or construction face without a set."""
    kind = str(faces.cell_data["kind_name"][index])
    name = str(faces.cell_data["set_name"][index])
    return colours[name] if name else KIND_COLOURS.get(kind, NO_SET)


def draw_blocks(plotter: pv.Plotter, blocks: pv.DataSet) -> None:
    """Blocks in soft stone colours by id, boundary blocks grey, with thin dark outlines."""
    ids = np.asarray(blocks.cell_data["id"])
    boundary = np.asarray(blocks.cell_data["boundary"]).astype(bool)
    cluster = np.asarray(blocks.cell_data["cluster"])
    # a concave block (a cluster) takes the colour of its first member, so it reads as one block
    key = np.where(cluster >= 0, 10_000 + cluster, ids)
    colours = np.array([pv.Color(BLOCK_COLOURS[k % len(BLOCK_COLOURS)]).int_rgb for k in key], dtype=np.uint8)
    colours[boundary] = pv.Color(BOUNDARY_GREY).int_rgb
    blocks.cell_data["colour"] = colours
    plotter.add_mesh(blocks, scalars="colour", rgb=True, show_edges=False, lighting=False)


def draw_fractures(plotter: pv.Plotter, faces: pv.PolyData, colours: dict[str, str], width: float) -> None:
    """The fracture traces, one colour per set (or kind)."""
    by_colour: dict[str, list[int]] = {}
    for index in range(faces.n_cells):
        by_colour.setdefault(face_colour(faces, index, colours), []).append(index)
    for colour, cells in by_colour.items():
        plotter.add_mesh(faces.extract_cells(cells), color=colour, line_width=width, lighting=False)


def legend(plotter: pv.Plotter, entries: dict[str, str], left: float, top: float) -> None:
    """One coloured line of text per entry, from ``(left, top)`` down (in pixels of the view)."""
    for row, (name, colour) in enumerate(entries.items()):
        plotter.add_text(f"— {name}", position=(left, top - 34 * row), font_size=14, color=colour)


def hudson_plan(folder: Path, paper_only: bool = False) -> None:
    """Hudson's limestone in plan; ``paper_only``: without ``end_at_earlier_sets`` (Eq. 16 alone)."""
    settings = {"end_at_earlier_sets": False} if paper_only else None
    data = sliced("hudson-limestone-3d", "non-persistent", folder, settings)
    depth = 0.5  # z points down: 0.5 m below the pavement
    section = data["blocks"].slice(normal=(0, 0, 1), origin=(0, 0, depth))
    traces = data["faces"].slice(normal=(0, 0, 1), origin=(0, 0, depth))
    colours = set_colours("hudson-limestone-3d")
    plotter = pv.Plotter(off_screen=True, window_size=(1400, 1100))
    plotter.set_background("white")
    draw_blocks(plotter, section)
    draw_fractures(plotter, traces, colours, width=4)
    plotter.add_mesh(
        pv.Box((0, 20, 0, 20, depth, depth)).extract_feature_edges(), color="black", line_width=2
    )
    legend(plotter, {f"set {name}": colour for name, colour in colours.items()}, 1080, 1020)
    title = "Hudson's limestone, non-persistent, in plan 0.5 m down (North up)"
    if paper_only:
        title = "The same joints by Eq. 16 alone (no end_at_earlier_sets), 0.5 m down"
    plotter.add_text(title, font_size=12, color="black")
    # plan view: looking down (+z, since z points down), North (+x) up, East (+y) to the right
    plotter.camera_position = [(10, 13.2, -60), (10, 13.2, 2), (1, 0, 0)]
    plotter.enable_parallel_projection()
    plotter.camera.parallel_scale = 11.2
    plotter.screenshot(IMAGES / ("hudson-plan-paper-only.png" if paper_only else "hudson-plan.png"))
    plotter.close()


def vajont_modes(folder: Path) -> None:
    colours = set_colours("vajont-2d")
    plotter = pv.Plotter(off_screen=True, shape=(1, 2), window_size=(2000, 760), border=False)
    for column, mode in enumerate(("persistent", "non-persistent")):
        data = sliced("vajont-2d", mode, folder)
        plotter.subplot(0, column)
        plotter.set_background("white")
        draw_blocks(plotter, data["blocks"])
        draw_fractures(plotter, data["faces"], colours, width=3)
        plotter.add_text(f"Vajont section, {mode}", font_size=12, color="black")
        if column == 0:
            entries = {name: colour for name, colour in colours.items()}
            entries.update(
                {
                    "knee (fictitious joint)": NO_SET,
                    "boundary": KIND_COLOURS["boundary"],
                    "construction": KIND_COLOURS["construction"],
                }
            )
            legend(plotter, entries, 30, 660)
        plotter.view_xy()
        plotter.enable_parallel_projection()
        plotter.reset_camera(bounds=(0, 1000, 150, 700, 0, 0))
        plotter.camera.zoom(1.35)
    plotter.screenshot(IMAGES / "vajont-modes.png")
    plotter.close()


if __name__ == "__main__":
    IMAGES.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as temporary:
        hudson_plan(Path(temporary))
        hudson_plan(Path(temporary), paper_only=True)
        vajont_modes(Path(temporary))
    names = ("hudson-plan.png", "hudson-plan-paper-only.png", "vajont-modes.png")
    print("wrote " + ", ".join(str(IMAGES / name) for name in names))
