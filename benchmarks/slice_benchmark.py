"""Slicing speed on the paper's scaling input (Table 3, Fig. 20): a table, a fitted exponent, a plot.

    python benchmarks/slice_benchmark.py [--repeats 3] [--blocks 500 1000 2000 5000 10000 20000]
        [--with-100k] [--out docs/speed] [--update] [--only TEXT ...]

The Table 3 sample's joints (three near-orthogonal sets of square joints, Poisson centres in a
100 m box, introduced alternately) at densities scaled to give about the requested number of
blocks, in ``persistent`` mode (Fig. 20a: its orientations, every joint a plane) and in plain
``non-persistent`` mode (Fig. 20b: the sample's squares), redundancy at the end as in the sample.
Plain non-persistent mode does not apply Table 3's 0.4 m minimum size (its aspect limit, 8000,
does apply); the ``min-size`` rows, the sample itself as the paper ran it, apply both.

Culling (Fig. 18) is named by what it uses: ``culling: spheres, boxes, hierarchy`` is the
engine's default (bounding spheres, the boxes of the same Eq. 17 extents, and the lineage as a
bounding-volume hierarchy, ``lp.culling``); ``no culling`` solves an LP for every alive block
(``--no-bounding-spheres``); ``culling: spheres only`` is the paper's Fig. 18 as the paper made
it — every alive block's bounding sphere against the joint's plane (and, non-persistent, its
sphere), no boxes, no hierarchy — run by replacing ``Slicer._reachable`` in this benchmark's
process only. A run that reached ``settings.max_blocks`` says at which joint it stopped.
For every size: the default backend (``batched``) on 1 and 2 workers with bounding spheres, and
without them; ``highs`` and ``scipy`` (a cold linprog per LP) up to ``--highs-limit`` and
``--scipy-limit`` blocks, their LP cost making larger runs minutes long; ``--scheduler local:2``
at the largest size. Each run is a fresh process, as ``rockslice slice`` is: ``seconds`` is the
slicing time the command line reports (``SliceResult.seconds``; starting worker processes is in
it, importing the engine is not), ``peak MB`` the process's peak resident memory and, with
workers, each worker's (``in all``: the process plus every worker at the largest one's peak).

The table goes to ``OUT.md`` (the rows also to ``OUT.json``; ``--update`` keeps its rows but
those measured again, ``--only "spheres on"`` runs only the runs so labelled) and the log-log
plot (time against blocks, like the paper's Fig. 20) to ``OUT.png``; the exponent is fitted to
the 1-worker batched runs with spheres from 1,000 blocks on. Timings are this machine's and
noisy when it is shared: the load average is
printed with every row, and the tests never assert a time.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

SAMPLE = Path(__file__).resolve().parents[1] / "samples" / "table3-box.rockslice.json"
# Blocks against the sample's density scale, fitted to runs of this engine: persistent blocks
# grow as the cube of the density (3 sets of planes), non-persistent ones as its power 1.48.
CALIBRATION = {"persistent": (18_606, 0.078, 3.0), "non-persistent": (2_916, 1.0, 1.48)}
# The engine before the batches, one worker, on the same input (issue 8's table): drawn for
# comparison.
PREVIOUS = {"persistent": [(18_606, 31.9), (100_000, 180.0)], "non-persistent": [(2_916, 7.0)]}


def density_scale(mode: str, blocks: int) -> float:
    reference_blocks, reference_scale, power = CALIBRATION[mode]
    return reference_scale * (blocks / reference_blocks) ** (1.0 / power)


def run_case(case: dict) -> dict:
    """One slicing run in this process (``--case``): what the command line would report."""
    from rockslice_gui.core.files.project import parse_project, run_project

    document = json.loads(SAMPLE.read_text())
    for joint_set in document["joint_sets"]:
        joint_set["placement"]["density"] *= case["scale"]
    project = parse_project(document, str(SAMPLE))
    settings = replace(
        project.settings, mode=case["mode"], bounding_spheres=case["spheres"], lp_backend=case["backend"]
    )
    project = replace(project, settings=settings)
    if case.get("culling") == "spheres":
        from rockslice_gui.core.slicing.subdivision import Slicer

        Slicer._reachable = _spheres_only
    started = time.perf_counter()
    result = run_project(project, workers=case["workers"], scheduler=case.get("scheduler"))
    wall = time.perf_counter() - started
    stopped = None
    if result.stopped:
        stopped = result.stopped.split("during joint step ")[1].split(";")[0]
    return {
        "stopped": stopped,
        "joints": len(project.joints),
        "blocks": len(result.final_blocks()),
        "lps": result.lp_solves,
        "seconds": result.seconds,
        "wall": wall,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "worker_peak_mb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024,
    }


def _spheres_only(slicer, joint, use_extent):
    """Fig. 18 as the paper tests it: a block's bounding sphere (Eq. 17) must reach the joint's
    plane and, for a polygon, the joint's own sphere; every alive block tested, no boxes."""
    import numpy as np

    store, alive = slicer.store, slicer.alive
    lower, upper = store.lower[alive], store.upper[alive]
    known = np.all(np.isfinite(lower) & np.isfinite(upper), axis=1)
    centre, radius = (lower + upper) / 2.0, np.linalg.norm(upper - lower, axis=1) / 2.0
    slack = slicer.tol.cut
    with np.errstate(invalid="ignore"):
        reach = np.abs(centre @ joint.normal - joint.offset) <= radius + slack
        if use_extent:
            gap = np.linalg.norm(centre - joint.centre, axis=1)
            reach &= gap <= radius + joint.extent.radius + slack
    return alive[reach | ~known]


def measure(case: dict, repeats: int) -> dict:
    """``repeats`` fresh processes of one case; medians of their seconds."""
    runs = []
    for _ in range(repeats):
        output = subprocess.run(
            [sys.executable, __file__, "--case", json.dumps(case)], capture_output=True, text=True, check=True
        )
        runs.append(json.loads(output.stdout.strip().splitlines()[-1]))
    row = dict(case)
    row.update({key: runs[0][key] for key in ("joints", "blocks", "lps", "stopped")})
    row["seconds"] = statistics.median(run["seconds"] for run in runs)
    row["wall"] = statistics.median(run["wall"] for run in runs)
    row["peak_mb"] = max(run["peak_mb"] for run in runs)
    workers = case.get("count", case["workers"])
    row["all_mb"] = row["peak_mb"] + (
        workers * max(run["worker_peak_mb"] for run in runs) if workers > 1 else 0
    )
    row["load"] = os.getloadavg()[0]
    return row


def cases(args: argparse.Namespace) -> list[dict]:
    sizes = sorted(set(args.blocks + ([100_000] if args.with_100k else [])))
    largest = max(size for size in sizes if size <= 20_000)
    plan = []
    for mode in ("persistent", "non-persistent"):
        for blocks in sizes:
            base = {"mode": mode, "target": blocks, "scale": density_scale(mode, blocks), "spheres": True}
            plan.append(base | {"backend": "batched", "workers": 1})
            plan.append(base | {"backend": "batched", "workers": 2})
            if blocks <= args.no_spheres_limit or (blocks == largest and mode == "non-persistent"):
                plan.append(base | {"backend": "batched", "workers": 1, "spheres": False})
            if blocks <= args.highs_limit:
                plan.append(base | {"backend": "highs", "workers": 1})
            if blocks <= args.scipy_limit:
                plan.append(base | {"backend": "scipy", "workers": 1})
            if blocks <= args.spheres_only_limit:
                plan.append(base | {"backend": "batched", "workers": 1, "culling": "spheres"})
            if blocks == largest:
                plan.append(base | {"backend": "batched", "workers": 1, "scheduler": "local:2", "count": 2})
    # the sample as the paper ran it (Table 3): min-size 0.4 m, aspect at most 8000
    sample = {"mode": "min-size", "target": 2_498, "scale": 1.0, "spheres": True, "workers": 1}
    plan.append(sample | {"backend": "batched"})
    plan.append(sample | {"backend": "batched", "culling": "spheres"})
    plan.append(sample | {"backend": "batched", "spheres": False})
    return plan


def label(row: dict) -> str:
    where = f"scheduler {row['scheduler']}" if row.get("scheduler") else f"{row['workers']} worker"
    where += "s" if row.get("workers", 1) > 1 and not row.get("scheduler") else ""
    if not row["spheres"]:
        culling = "no culling"
    elif row.get("culling") == "spheres":
        culling = "culling: spheres only"
    else:
        culling = "culling: spheres, boxes, hierarchy"
    return f"{row['backend']}, {where}, {culling}"


def fitted_exponent(rows: list[dict], mode: str) -> float | None:
    import numpy as np

    points = [
        (row["blocks"], row["seconds"])
        for row in rows
        if row["mode"] == mode
        and label(row) == "batched, 1 worker, culling: spheres, boxes, hierarchy"
        and 1_000 <= row["target"] <= 20_000
    ]
    if len(points) < 2:
        return None
    x, y = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    return float(np.polyfit(x, y, 1)[0])


HEADER = """\
# Slicing speed: the Table 3 joints at scaled densities

Written by `benchmarks/slice_benchmark.py` (its docstring says how). The input is the joints of
`samples/table3-box.rockslice.json` at densities scaled to the number of blocks, in
`persistent` mode and in plain `non-persistent` mode: those rows do not apply Table 3's 0.4 m
minimum size (the sample's aspect limit, 8000, does apply). The `min-size` rows are the sample
itself as the paper ran it (Table 3: min-size 0.4 m). Culling is named by what it uses:
*spheres, boxes, hierarchy* is the engine's default (bounding spheres, the boxes of the same
Eq. 17 extents, the lineage as a bounding-volume hierarchy); *spheres only* is the paper's
Fig. 18 test alone, every alive block's sphere against the joint; *no culling* solves an LP for
every alive block. A run that reached `settings.max_blocks` says at which
joint it stopped. Medians of fresh processes; the load average is this shared 2-core
machine's at the time.

"""


def table(rows: list[dict]) -> str:
    lines = [
        "| mode | run | joints | blocks | LPs | median s | µs/LP | blocks/s | peak MB (in all) | load |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        memory = f"{row['peak_mb']:.0f}" + (
            f" ({row['all_mb']:.0f})" if row["all_mb"] != row["peak_mb"] else ""
        )
        blocks = f"{row['blocks']:,}"
        if row.get("stopped"):
            blocks += f" (stopped at max_blocks, joint {row['stopped']})"
        lines.append(
            f"| {row['mode']} | {label(row)} | {row['joints']:,} | {blocks} | {row['lps']:,} | "
            f"{row['seconds']:.2f} | {1e6 * row['seconds'] / row['lps']:.1f} | "
            f"{row['blocks'] / row['seconds']:,.0f} | {memory} | {row['load']:.1f} |"
        )
    for mode in ("persistent", "non-persistent"):
        exponent = fitted_exponent(rows, mode)
        if exponent is not None:
            lines.append(
                f"\n{mode}: time ∝ blocks^{exponent:.2f} "
                "(batched, 1 worker, culling: spheres, boxes, hierarchy, 1,000 to 20,000 blocks)"
            )
    return "\n".join(lines)


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, 2, figsize=(11, 5.4), sharey=True)
    for axis, mode, title in zip(
        axes, ("persistent", "non-persistent"), ("(a) persistent", "(b) non-persistent"), strict=True
    ):
        series: dict[str, list[tuple[int, float]]] = {}
        for row in rows:
            if row["mode"] == mode:
                series.setdefault(label(row), []).append((row["blocks"], row["seconds"]))
        for name, points in sorted(series.items()):
            points.sort()
            style = "o-" if len(points) > 1 else "s"
            axis.loglog([p[0] for p in points], [p[1] for p in points], style, label=name, markersize=4)
        previous = PREVIOUS[mode]
        axis.loglog(*zip(*previous, strict=True), "kx", label="previous engine (HiGHS per LP), 1 worker")
        exponent = fitted_exponent(rows, mode)
        axis.set_title(f"{title}" + (f": time ∝ blocks^{exponent:.2f}" if exponent else ""))
        axis.set_xlabel("blocks")
        axis.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("slicing time, s (median)")
    legend = {}
    for axis in axes:
        legend.update(zip(*reversed(axis.get_legend_handles_labels()), strict=True))
    figure.legend(legend.values(), legend.keys(), loc="lower center", ncol=4, fontsize=8, frameon=False)
    figure.suptitle("Table 3 joints at scaled densities (the paper's Fig. 20), this 2-core machine")
    figure.tight_layout(rect=(0, 0.1, 1, 1))
    figure.savefig(path, dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", help=argparse.SUPPRESS)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--blocks", type=int, nargs="+", default=[500, 1_000, 2_000, 5_000, 10_000, 20_000])
    parser.add_argument("--with-100k", action="store_true", help="also about 100,000 blocks")
    parser.add_argument("--no-spheres-limit", type=int, default=5_000)
    parser.add_argument("--highs-limit", type=int, default=5_000)
    parser.add_argument("--scipy-limit", type=int, default=1_000)
    parser.add_argument("--spheres-only-limit", type=int, default=5_000)
    parser.add_argument("--out", type=Path, default=Path("docs/speed"))
    parser.add_argument(
        "--update", action="store_true", help="keep OUT.json's rows but those re-measured now"
    )
    parser.add_argument(
        "--only", nargs="+", metavar="TEXT", help="only the runs whose label or mode is one of these"
    )
    args = parser.parse_args()
    if args.case:
        print(json.dumps(run_case(json.loads(args.case))))
        return
    rows = json.loads(args.out.with_suffix(".json").read_text()) if args.update else []
    for case in cases(args):
        if args.only and not any(text in label(case) or text == case["mode"] for text in args.only):
            continue
        row = measure(case, args.repeats)
        same = (row["mode"], label(row), row["target"])
        rows = [old for old in rows if (old["mode"], label(old), old["target"]) != same] + [row]
        print(table([row]).splitlines()[-1], flush=True)
    modes = ("persistent", "non-persistent", "min-size")
    rows.sort(key=lambda row: (modes.index(row["mode"]), label(row), row["target"]))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text(HEADER + table(rows) + "\n")
    args.out.with_suffix(".json").write_text(json.dumps(rows, indent=1) + "\n")
    plot(rows, args.out.with_suffix(".png"))
    print(table(rows))


if __name__ == "__main__":
    main()
