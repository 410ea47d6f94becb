"""The headless command line: ``rockslice slice|generate|stats ...`` (DESIGN.md section 4).

``rockslice slice`` slices a project file, prints one summary line such as
``hudson.rockslice.json: 27 blocks, 0 clusters, 0 removed, 412 LP solves, 0.21 s`` and exits 0.
``rockslice generate PROJECT [--out JOINTS.json]`` writes the explicit joints a project's joint
sets generate (a ``rockslice-joints`` document) and prints a summary line and the joint statistics;
``rockslice stats BLOCKS.json`` prints the statistics of a blocks file.
Bad input (a file, a field, an option value) prints one line ``rockslice: <problem>`` on stderr
and exits 2, like argparse's own usage errors; a file that cannot be written exits 1. Warnings of
the run (an LP that was not optimal, for example) go to stderr, one line each.

Each subcommand is a function that adds its parser and one that runs it; ``main`` dispatches.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from . import __version__
from .core.block import Block
from .core.blocksfile import blocks_document, final_geometries, write_blocks
from .core.cluster import parse_scheduler
from .core.errors import InputError
from .core.geometry import BlockGeometry
from .core.jointsets import generation_seed
from .core.jointsfile import joints_document
from .core.jsonfile import read_json, write_json_atomic
from .core.project import Project, check_setting, load_project, run_project, with_settings
from .core.result import SliceResult
from .core.settings import DEFAULT_LP_BACKEND, LP_BACKENDS, MODES
from .core.statistics import block_statistics, format_statistics, joint_statistics

__all__ = ["build_parser", "main", "summary_line"]

PROGRAM = "rockslice"
_VTK_SUFFIXES = (".vtu", ".vtm")
_EXIT_BAD_INPUT = 2
_EXIT_WRITE_FAILED = 1


def number(text: str) -> int | float:
    """An option's number as written: ``-1`` stays an int, so messages show what was typed."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def summary_line(source: str, result: SliceResult) -> str:
    """The one line ``rockslice slice`` prints."""
    line = (
        f"{source}: {len(result.final_blocks())} blocks, {result.cluster_count} clusters, "
        f"{result.removed_count} removed, {result.lp_solves} LP solves, {result.seconds:.2f} s"
    )
    return f"{line}; {result.stopped}" if result.stopped else line


# --- rockslice slice ----------------------------------------------------------------------------


def _add_slice_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "slice",
        help="slice a project's rock mass into blocks",
        description="Slice the domain of a project file by its joints and print one summary line.",
    )
    parser.add_argument("project", metavar="PROJECT", help="a *.rockslice.json project file")
    parser.add_argument("--mode", metavar="M", help=f"slicing mode: {', '.join(MODES)}")
    parser.add_argument(
        "--min-size",
        metavar="D",
        type=number,
        help="minimum inscribed diameter of a block; implies --mode min-size unless --mode is given",
    )
    parser.add_argument(
        "--max-aspect", metavar="R", type=number, help="maximum bounding/inscribed radius ratio"
    )
    parser.add_argument(
        "--no-bounding-spheres",
        action="store_true",
        help="solve an LP for every block instead of culling by bounding spheres (same blocks, slower)",
    )
    parser.add_argument("--seed", metavar="N", type=int, help="random seed for generated joint sets")
    parser.add_argument(
        "--workers",
        metavar="N",
        type=int,
        default=1,
        help="slice independent blocks in N processes (the same blocks; faster on large runs)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS|local:N",
        help="slice independent blocks on a Dask cluster (a scheduler address, or local:N for N "
        'processes here); needs pip install "rockslice-gui[cluster]"',
    )
    parser.add_argument(
        "--lp-backend",
        metavar="NAME",
        default=DEFAULT_LP_BACKEND,
        help=f"who solves the LPs: {', '.join(LP_BACKENDS)} (default {DEFAULT_LP_BACKEND}; the same blocks)",
    )
    parser.add_argument("--out", metavar="BLOCKS.json", help="write the blocks (rockslice-blocks format)")
    parser.add_argument("--vtk", metavar="OUT.vtm", help="write the blocks (and joints, .vtm) for ParaView")
    parser.set_defaults(run=_run_slice)


def _check_scheduler(args: argparse.Namespace) -> None:
    """``--scheduler`` and ``--lp-backend``, checked before any slicing is done."""
    if args.lp_backend not in LP_BACKENDS:
        raise InputError("", "--lp-backend", args.lp_backend, f"is not one of {', '.join(LP_BACKENDS)}")
    if args.scheduler is None:
        return
    if args.workers != 1:
        raise InputError("", "--scheduler", args.scheduler, "cannot be combined with --workers")
    try:
        parse_scheduler(args.scheduler)
    except ValueError as error:
        raise InputError("", "--scheduler", args.scheduler, str(error)) from None
    if importlib.util.find_spec("distributed") is None:
        raise InputError(
            "", "--scheduler", args.scheduler, 'needs Dask: pip install "rockslice-gui[cluster]"'
        )


def _slice_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The settings the options replace, each checked and named by its option in messages."""
    given = {
        "mode": ("--mode", args.mode),
        "min_size": ("--min-size", args.min_size),
        "max_aspect": ("--max-aspect", args.max_aspect),
        "bounding_spheres": ("--no-bounding-spheres", False if args.no_bounding_spheres else None),
        "seed": ("--seed", args.seed),
    }
    overrides = {
        name: check_setting(name, value, path=option)
        for name, (option, value) in given.items()
        if value is not None
    }
    if "min_size" in overrides and "mode" not in overrides:
        overrides["mode"] = "min-size"
    return overrides


def _cannot_write(error: OSError, path: Path | None) -> int:
    print(f"{PROGRAM}: {error.filename or path}: cannot write ({error.strerror})", file=sys.stderr)
    return _EXIT_WRITE_FAILED


def _output_path(option: str, value: str | None, suffixes: Sequence[str] = ()) -> Path | None:
    """An output file option, checked before any slicing is done."""
    if value is None:
        return None
    path = Path(value)
    if suffixes and path.suffix.lower() not in suffixes:
        raise InputError("", option, value, f"must end in {' or '.join(suffixes)}")
    if not path.parent.is_dir():
        raise InputError("", option, value, "is in a directory that does not exist")
    return path


def _cell_data(block: Block, geometry: BlockGeometry) -> dict[str, float | int]:
    """What ParaView can colour a block by."""
    cluster = -1 if block.cluster is None else block.cluster
    return {"id": block.id, "volume": geometry.volume, "cluster": cluster, "boundary": int(block.boundary)}


def _write_vtk(
    path: Path, project: Project, result: SliceResult, geometries: list[tuple[Block, BlockGeometry]]
) -> None:
    """Blocks (one cell each) and joints as drawn in the mode used: persistent mode draws planes."""
    from .viz import blocks_grid, joint_polydata, write_vtk  # pyvista is only needed here

    grid = blocks_grid(
        [(geometry, _cell_data(block, geometry)) for block, geometry in geometries], project.dimension
    )
    joints = result.joints
    if not result.settings.uses_extents:
        joints = tuple(replace(joint, extent=None) for joint in joints)
    write_vtk(path, grid, joint_polydata(joints, project.domain_lower, project.domain_upper))


def _run_slice(args: argparse.Namespace) -> int:
    overrides = _slice_overrides(args)
    if args.workers < 1:
        raise InputError("", "--workers", args.workers, "must be at least 1")
    _check_scheduler(args)
    out = _output_path("--out", args.out)
    vtk = _output_path("--vtk", args.vtk, _VTK_SUFFIXES)
    project = load_project(args.project)
    if overrides:
        project = with_settings(project, overrides)
    project = replace(project, settings=replace(project.settings, lp_backend=args.lp_backend))
    result = run_project(project, workers=args.workers, scheduler=args.scheduler)
    geometries = final_geometries(result) if out or vtk else []
    try:
        if out:
            write_blocks(out, blocks_document(result, project, geometries))
        if vtk:
            _write_vtk(vtk, project, result, geometries)
    except OSError as error:
        return _cannot_write(error, out or vtk)
    print(summary_line(project.source, result))
    for warning in result.warnings:
        if warning != result.stopped:  # already on the summary line
            print(f"{PROGRAM}: warning: {warning}", file=sys.stderr)
    return 0


# --- rockslice generate -------------------------------------------------------------------------


def _add_generate_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "generate",
        help="write the joints a project's joint sets generate",
        description="Generate the joints of a project's joint sets, print a summary line and their "
        "statistics, and write them as explicit joints (rockslice-joints format).",
    )
    parser.add_argument("project", metavar="PROJECT", help="a *.rockslice.json project file")
    parser.add_argument("--seed", metavar="N", type=int, help="random seed (default: the project's, else 0)")
    parser.add_argument("--out", metavar="JOINTS.json", help="write the generated joints here")
    parser.set_defaults(run=_run_generate)


def _run_generate(args: argparse.Namespace) -> int:
    overrides = {} if args.seed is None else {"seed": check_setting("seed", args.seed, path="--seed")}
    out = _output_path("--out", args.out)
    project = load_project(args.project)
    if overrides:
        project = with_settings(project, overrides)
    if out:
        try:
            write_json_atomic(out, joints_document(project))
        except OSError as error:
            return _cannot_write(error, out)
    line = (
        f"{project.source}: {len(project.generated_joints)} joints from {len(project.joint_sets)} joint sets"
        f" (seed {generation_seed(project.seed)}), {project.explicit_count} explicit joints"
    )
    print(f"{line}, written to {out}" if out else line)
    print(format_statistics(joint_statistics(project)))
    return 0


# --- rockslice stats ----------------------------------------------------------------------------


def _add_stats_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "stats",
        help="print the statistics of a blocks file",
        description="Print block count, clusters, removed blocks, total volume and the percentiles of "
        "block volume and inscribed diameter of a blocks file (written by rockslice slice --out).",
    )
    parser.add_argument("blocks", metavar="BLOCKS.json", help="a rockslice-blocks file")
    parser.set_defaults(run=_run_stats)


def _run_stats(args: argparse.Namespace) -> int:
    statistics = block_statistics(read_json(args.blocks), args.blocks)
    print(f"{args.blocks}: {format_statistics(statistics)}")
    return 0


# --- the program --------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog=PROGRAM,
        description="The rock slicing method of Boon, Houlsby & Utili (2012), on the command line.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    _add_slice_parser(commands)
    _add_generate_parser(commands)
    _add_stats_parser(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 success, 2 bad input, 1 write failure)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # --help, --version and usage errors (status 2) end here
        return int(exit_.code or 0)
    try:
        return args.run(args)
    except InputError as error:
        print(f"{PROGRAM}: {error}", file=sys.stderr)
        return _EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader went away (rockslice generate p.json | head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
