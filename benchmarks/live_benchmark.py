"""Live re-slicing, as a stereonet drag asks for it: re-slice from the step an edit affects.

    python benchmarks/live_benchmark.py [--repeats 10]

For Hudson's limestone (non-persistent, 168 blocks) and the Table 3 joints at 15 % of their
density (non-persistent, about 250 blocks): the time from scratch (``SliceResult.seconds``,
what ``rockslice slice`` prints), then, for one joint turned by half a degree at a time, the
median time of ``resume_slice`` from ``unchanged_steps`` (the first step the edit changes),
for an edit of the last joint, the fifth from last, three quarters and half way through.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from dataclasses import replace
from pathlib import Path

from rockslice_gui.core.files.project import Project, load_project, parse_project
from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_3d
from rockslice_gui.core.slicing.sequence import order_joints
from rockslice_gui.core.slicing.slicer import resume_slice, slice_blocks, unchanged_steps

SAMPLES = Path(__file__).resolve().parents[1] / "samples"


def live(project: Project, label: str, repeats: int) -> None:
    joints = order_joints(project.joints, project.sequence)
    domain = box_faces(project.domain_lower, project.domain_upper)
    full = slice_blocks(domain, joints, project.settings, project.excavations)
    count = len(joints)
    print(f"{label}: {len(full.final_blocks())} blocks, {count} joints, {full.seconds:.3f} s from scratch")
    for back in (1, 5, count // 4, count // 2):
        step = count - back
        joint = joints[step]
        times = []
        for turn in range(1, repeats + 1):
            moved = joint_3d(
                joint.orientation["dip"] + 0.5 * turn,
                joint.orientation["dip_direction"],
                joint.centre,
                extent=joint.extent.description if joint.extent else None,
                index=joint.index,
                joint_set=joint.joint_set,
            )
            edited = [*joints[:step], moved, *joints[step + 1 :]]
            started = time.perf_counter()
            resume_slice(full, unchanged_steps(full, edited, project.settings), edited, project.excavations)
            times.append(time.perf_counter() - started)
        median = statistics.median(times)
        print(
            f"  edit joint {step + 1} of {count}: {1000 * median:.1f} ms a re-slice, "
            f"{1 / median:.0f} a second"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    live(load_project(SAMPLES / "hudson-limestone-3d.rockslice.json"), "Hudson, non-persistent", args.repeats)
    document = json.loads((SAMPLES / "table3-box.rockslice.json").read_text())
    for joint_set in document["joint_sets"]:
        joint_set["placement"]["density"] *= 0.15
    table3 = parse_project(document, "table3")
    table3 = replace(table3, settings=replace(table3.settings, mode="non-persistent"))
    live(table3, "Table 3 joints at 15 % density, non-persistent", args.repeats)


if __name__ == "__main__":
    main()
