"""Slicing speed on the paper's scaling input (Table 3, Fig. 20): prints a table of medians.

    python benchmarks/slice_benchmark.py [--repeats 3] [--scales 0.1 0.25 0.5] [--workers 1 2]

Each row slices the Table 3 sample with its joint densities multiplied by ``scale``: as the
sample stands (non-persistent joints, minimum inscribed diameter 0.4 m, maximum aspect ratio
8000: Fig. 20b) with and without bounding spheres, and in persistent mode (Fig. 20a, at 6 % of
that density: persistent joints multiply blocks, and the full density would make tens of
millions). ``--scales 1`` is the sample itself (about 2,500 blocks). Times are
medians of ``--repeats`` runs on this machine; the ratio column compares each row with the same
input sliced without bounding spheres. Timing is never asserted in the tests: machines are
shared and noisy.
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import time
from pathlib import Path

from rockslice_gui.core.project import parse_project, run_project

SAMPLE = Path(__file__).resolve().parents[1] / "samples" / "table3-box.rockslice.json"


def _scaled(document: dict, scale: float) -> dict:
    scaled = copy.deepcopy(document)
    for joint_set in scaled["joint_sets"]:
        joint_set["placement"]["density"] *= scale
    return scaled


def _time(project, overrides: dict, workers: int, repeats: int) -> tuple[float, object]:
    seconds = []
    for _ in range(repeats):
        started = time.perf_counter()
        result = run_project(project, overrides, workers=workers)
        seconds.append(time.perf_counter() - started)
    return statistics.median(seconds), result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", type=Path, default=SAMPLE)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--scales", type=float, nargs="+", default=[0.1, 0.25, 0.5])
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    document = json.loads(args.project.read_text())
    rows = [(None, True, 1.0), (None, False, 1.0), ("persistent", True, 0.06), ("persistent", False, 0.06)]
    header = f"{'mode':<15} {'spheres':>7} {'scale':>6} {'workers':>7} {'joints':>7} {'blocks':>7} "
    header += f"{'LPs':>8} {'median s':>9} {'ms/block':>9} {'vs no spheres':>13}"
    print(header)
    print("-" * len(header))
    for scale in args.scales:
        baseline: dict[tuple[str, float, int], float] = {}
        for mode, spheres, density in sorted(rows, key=lambda row: row[1]):  # no spheres first
            label = mode or document["settings"]["mode"]
            project = parse_project(_scaled(document, scale * density), str(args.project))
            for workers in args.workers:
                overrides = {"bounding_spheres": spheres} | ({"mode": mode} if mode else {})
                median, result = _time(project, overrides, workers, args.repeats)
                blocks = len(result.final_blocks())
                key = (label, scale, workers)
                ratio = "" if not spheres else f"{baseline[key] / median:.2f}x"
                if not spheres:
                    baseline[key] = median
                print(
                    f"{label:<15} {'on' if spheres else 'off':>7} {scale * density:>6.3g} {workers:>7} "
                    f"{len(project.joints):>7} {blocks:>7} {result.lp_solves:>8} {median:>9.2f} "
                    f"{1000 * median / blocks:>9.2f} {ratio:>13}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
