"""From joints to picture and file, as the user waits for it (issue 16; run by hand, never in the tests).

    .venv/bin/python benchmarks/end_to_end.py [--repeats 3] [--window | --window-only] [--skip-large]

Every ``rockslice`` row is the wall clock of the command as a process (``python -m
rockslice_gui.cli ...``: interpreter, imports, compiled-code loading, slicing, geometry, writing),
the median of ``--repeats`` runs, with the process's peak memory (``ru_maxrss``) and, where it
writes one, the size of its file. The cases:

* ``hudson``: the Hudson sample, non-persistent (59 blocks);
* ``table3-box``: the Table 3 sample in min-size mode (2,498 blocks);
* ``persistent 18,606``: table3-box's three joint sets at density 2.6e-5 in persistent mode (83
  joints, 18,606 blocks), the issue's held-out persistent project rebuilt from the sample;
* ``table3 to 100,000``: table3-box in persistent mode, stopped at ``max_blocks`` (100,000).

``--window`` (under Xvfb) adds the window's rows (``--window-only``: only those): for the default
sample, table3-box and the persistent 18,606 project, ``rockslice-gui PROJECT --report-startup
--screenshot OUT.png`` as a process, which prints the seconds from its launch (the kernel's start
time of the process) to the window's first paint and to its first picture of the blocks; the row
gives their medians, the process's wall clock to the picture written and exited, and its CPU
time (user + system, all threads: what other sessions on the machine disturb least). Unless
``--skip-large`` (or ``--window-only``), the same for the 100,000 blocks' ``.json`` and ``.npz``
opened as blocks files. Then a step forward on table3-box in 3-D and the Hudson pole drag
(``window_benchmark``). The load average is printed with the table: these 2-core machines are
shared, so read ratios and per-block costs beside the seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"


def _persistent(folder: Path, density: float | None, name: str) -> Path:
    """table3-box in persistent mode, its sets at ``density`` (``None``: the sample's)."""
    project = json.loads((SAMPLES / "table3-box.rockslice.json").read_text(encoding="utf-8"))
    if density is not None:
        for joint_set in project["joint_sets"]:
            joint_set["placement"]["density"] = density
    project["settings"]["mode"] = "persistent"
    project["settings"].pop("min_size", None)
    path = folder / f"{name}.rockslice.json"
    path.write_text(json.dumps(project, indent=2), encoding="utf-8")
    return path


def _run(argv: list[str]) -> tuple[float, float, str]:
    """Wall seconds, peak megabytes and standard output of one ``rockslice`` process."""
    started = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, "-m", "rockslice_gui.cli", *argv], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL
    )
    output = process.stdout.read().decode() if process.stdout else ""
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - started
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        raise SystemExit(f"rockslice {' '.join(argv)} failed ({process.returncode})")
    return seconds, usage.ru_maxrss / 1024, output


def _row(name: str, argv: list[str], repeats: int, written: Path | None = None) -> tuple[str, str, float]:
    runs = [_run(argv) for _ in range(repeats)]
    seconds = statistics.median(r[0] for r in runs)
    peak = max(r[1] for r in runs)
    line = runs[-1][2].splitlines()[0] if runs[-1][2] else ""
    sliced = line.split(" LP solves, ")[1].split(" s")[0] + " s" if " LP solves, " in line else "–"
    if "one process, not" in line:  # --workers N not followed (too few joints or idle cores)
        sliced += " in one process"
    size = f", {written.stat().st_size / 1e6:,.1f} MB file" if written is not None else ""
    return name, f"{seconds:6.2f} s wall (slicing {sliced}), {peak:,.0f} MB peak{size}", seconds


def _workers_rows(name: str, project: Path, repeats: int) -> list[tuple[str, str, float]]:
    """``project`` sliced with one worker and with two, writing nothing."""
    return [
        _row(f"{name}, --workers {w}", ["slice", str(project), "--quiet", "--workers", w], repeats)
        for w in ("1", "2")
    ]


def cli_rows(folder: Path, repeats: int, large: bool) -> list[tuple[str, str, float]]:
    hudson = SAMPLES / "hudson-limestone-3d.rockslice.json"
    box = SAMPLES / "table3-box.rockslice.json"
    middle = _persistent(folder, 2.6e-5, "persistent-18606")
    json_out, npz_out, vtk_out = folder / "b.json", folder / "b.npz", folder / "b.vtm"
    rows = [
        _row("rockslice --help", ["--help"], repeats),
        _row("hudson, no output", ["slice", str(hudson), "--quiet"], repeats),
        _row(
            "table3-box min-size, --out .json",
            ["slice", str(box), "--quiet", "--out", str(json_out)],
            repeats,
            json_out,
        ),
        _row("persistent 18,606, no output", ["slice", str(middle), "--quiet"], repeats),
    ]
    for label, out in (("--out .json", json_out), ("--out .npz", npz_out), ("--vtk .vtm", vtk_out)):
        option = "--vtk" if out is vtk_out else "--out"
        rows.append(
            _row(
                f"persistent 18,606, {label}",
                ["slice", str(middle), "--quiet", option, str(out)],
                repeats,
                None if out is vtk_out else out,
            )
        )
        if out is not vtk_out:
            rows.append(_row(f"  stats of its {out.suffix}", ["stats", str(out)], repeats))
    rows += _workers_rows("persistent 18,606", middle, repeats)
    if large:
        table3 = _persistent(folder, None, "table3-persistent")
        for out in (json_out, npz_out):
            rows.append(
                _row(
                    f"table3 to 100,000, --out {out.suffix}",
                    ["slice", str(table3), "--quiet", "--out", str(out)],
                    repeats,
                    out,
                )
            )
            rows.append(_row(f"  stats of its {out.suffix}", ["stats", str(out)], repeats))
        rows += _workers_rows("table3 to 100,000", table3, repeats)
    return rows


def _window_start(argv: list[str]) -> tuple[float, float, float, float]:
    """First paint, first picture (seconds after launch, as the process reports them), wall
    seconds to the picture written and the process ended, and its CPU seconds."""
    started = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, "-m", "rockslice_gui", *argv, "--report-startup"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    error = process.stderr.read().decode() if process.stderr else ""
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - started
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"rockslice-gui {' '.join(argv)} failed: {error.strip()}")
    said = dict(re.findall(r"^startup: (first paint|first picture) ([\d.]+) s", error, re.MULTILINE))
    return float(said["first paint"]), float(said["first picture"]), seconds, usage.ru_utime + usage.ru_stime


def _start_rows(label: str, argv: list[str], folder: Path, repeats: int) -> list[tuple[str, str, float]]:
    """The window's first paint and first picture of ``argv`` (medians of ``repeats`` processes)."""
    runs = [_window_start([*argv, "--screenshot", str(folder / "w.png")]) for _ in range(repeats)]
    paint, picture, written, cpu = (statistics.median(r[i] for r in runs) for i in range(4))
    return [
        (f"window, {label}: first paint", f"{paint:6.2f} s after launch", paint),
        (
            f"window, {label}: first picture",
            f"{picture:6.2f} s after launch ({written:.2f} s to written and exit, {cpu:.2f} s CPU)",
            picture,
        ),
    ]


def blocks_file_rows(folder: Path, repeats: int) -> list[tuple[str, str, float]]:
    """The window opening the 100,000 blocks' files ``cli_rows`` left (``b.json``, ``b.npz``)."""
    rows = []
    for name in ("b.json", "b.npz"):
        rows += _start_rows(f"the 100,000 blocks' {Path(name).suffix}", [str(folder / name)], folder, repeats)
    return rows


def window_rows(folder: Path, repeats: int) -> list[tuple[str, str, float]]:
    """The window's cold start (a process each), then the step and drag rows."""
    rows = []
    for label, project in (
        ("default sample", []),
        ("table3-box", [str(SAMPLES / "table3-box.rockslice.json")]),
        ("persistent 18,606", [str(_persistent(folder, 2.6e-5, "persistent-18606"))]),
    ):
        rows += _start_rows(label, project, folder, repeats)
    sys.path.insert(0, str(Path(__file__).parent))
    import window_benchmark  # Qt only when the window rows are asked for

    window_benchmark.application([])
    for name, value in window_benchmark.stepping(15)[:1] + window_benchmark.pole_drag(5.0):
        rows.append((name, value, 0.0))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs of each row, for the median")
    parser.add_argument("--window", action="store_true", help="add the window's rows (needs a display)")
    parser.add_argument("--window-only", action="store_true", help="only the window's rows")
    parser.add_argument("--skip-large", action="store_true", help="leave out Table 3 to 100,000 blocks")
    args = parser.parse_args()
    load = os.getloadavg()
    with tempfile.TemporaryDirectory() as folder:
        rows = [] if args.window_only else cli_rows(Path(folder), args.repeats, not args.skip_large)
        if args.window or args.window_only:
            rows += window_rows(Path(folder), args.repeats)
            if not args.skip_large and not args.window_only:  # the files cli_rows wrote
                rows += blocks_file_rows(Path(folder), args.repeats)
    after = os.getloadavg()
    width = max(len(name) for name, _, _ in rows)
    print(f"| {'what the user does'.ljust(width)} | what the user waits (median of {args.repeats}) |")
    print(f"|{'-' * (width + 2)}|---|")
    for name, value, _ in rows:
        print(f"| {name.ljust(width)} | {value} |")
    print(f"\nload average {load[0]:.2f} before, {after[0]:.2f} after, on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
