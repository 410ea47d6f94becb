"""Fuzz the engine with nearly degenerate cases until time is up (not part of the test suite).

    python benchmarks/fuzz_geometry.py --seconds 300 --seed 1 [--dim 2|3] [--family vertex ...]
        [--out fuzz-failures] [--oracle]

Each case is built by ``tests/degenerate.py`` (the builders the property-based suite uses) from
the seed ``SEED * 1_000_000 + n`` for its number ``n``: a box 1 mm to 10 km across, at the origin
or up to 1e6 m away, a few joints, then joints of one family put on purpose through a block's
vertex or edge, 1e-10..1e-9 rad off a face, twice in one plane, on a domain face, or a sliver
1e-6..1e-10 of the domain away, in a random mode. ``degenerate.check`` lists what went wrong
(a crash, a block of non-positive inscribed radius, volumes that do not add up to 1e-9, blocks
that overlap, an LP that did not end optimal and was not reported, or cut).

With ``--oracle`` the near-parallel and near-vertex families (``parallel``, ``vertex``, and
``fan``: three joints through one line 1e-9..1e-7 rad apart and a fourth across them, the input
of issue 17) are run against an exact-arithmetic oracle (``oracle_problems``): every backend
(batched, highs, scipy) slices the case and must give the same blocks, every Eq. 7 / 16
decision of the step log is re-derived in rational arithmetic on the given planes
(``lp.exact``, independently of the slicer's own certificates) and must agree with it — a cut
exactly where the exact ``s`` is below ``-cut``, unless the cut was refused —, and every final
block's recorded centre must lie strictly inside it, exactly.

Prints a table of the cases tried and failed per family; every failing case is written to
``OUT/<family>-<seed>.json`` (``degenerate.Case.to_json``, with the problems in ``note``), which
``Case.from_json`` replays exactly; a fixed one belongs in ``tests/data/degenerate-cases``.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from degenerate import FAMILIES, RandomChooser, check, joint_of, make_case

ORACLE_FAMILIES = ("parallel", "vertex", "fan")


def fan_case(choose: RandomChooser, dimension: int | None):
    """Three joints through one line (a point in 2-D), 1e-9..1e-7 rad apart, and a fourth across
    them, in a box 1 m to 1 km across: the wedges between them are slivers (issue 17)."""
    import numpy as np

    from degenerate import Case

    dim = dimension or choose.choice([2, 3])
    size = 10.0 ** choose.uniform(0.0, 3.0)
    lower, upper = np.zeros(dim), np.full(dim, size)
    point = np.array([choose.uniform(0.3, 0.7) * size for _ in range(dim)])
    base = np.array([choose.uniform(-1.0, 1.0) for _ in range(dim)])
    base /= np.linalg.norm(base)
    other = np.array([choose.uniform(-1.0, 1.0) for _ in range(dim)])
    other -= (other @ base) * base
    other /= np.linalg.norm(other)
    step = 10.0 ** choose.uniform(-9.0, -7.0)
    normals = [np.cos(k * step) * base + np.sin(k * step) * other for k in range(3)]
    across = np.array([choose.uniform(-1.0, 1.0) for _ in range(dim)])
    normals.append(across / np.linalg.norm(across))
    points = [point] * 3 + [np.array([choose.uniform(0.3, 0.7) * size for _ in range(dim)])]
    joints = [
        {"normal": n.tolist(), "offset": float(n @ p), "centre": p.tolist(), "length": None, "kind": "joint"}
        for n, p in zip(normals, points, strict=True)
    ]
    mode = choose.choice(["persistent", "persistent", "min-size"])
    min_size = size * 1e-9 if mode == "min-size" else 0.0
    return Case("fan", dim, lower.tolist(), upper.tolist(), mode, min_size, joints, f"{step:.3g} rad apart")


BACKENDS = ("batched", "highs", "scipy")


def oracle_problems(case) -> list[str]:
    """What an exact-arithmetic oracle finds wrong with ``case`` on every backend (see above)."""
    from fractions import Fraction

    import numpy as np

    from rockslice_gui.core.geometry.block import box_faces
    from rockslice_gui.core.lp import exact
    from rockslice_gui.core.slicing.settings import SliceSettings
    from rockslice_gui.core.slicing.slicer import slice_blocks
    from rockslice_gui.core.slicing.steplog import JointStep
    from rockslice_gui.core.slicing.subdivision import joint_lp

    problems: list[str] = []
    counts = {}
    for backend in BACKENDS:
        settings = SliceSettings(
            mode=case.mode, min_size=case.min_size, redundancy=case.redundancy, lp_backend=backend
        )
        domain = box_faces(np.asarray(case.lower), np.asarray(case.upper))
        joints = [joint_of(spec, k) for k, spec in enumerate(case.joints)]
        try:
            result = slice_blocks(domain, joints, settings)
        except Exception as error:  # a crash is a problem the oracle reports
            problems.append(f"{backend}: crash: {type(error).__name__}: {error}")
            continue
        counts[backend] = len(result.final_blocks())
        cut = Fraction(result.tolerances.cut)
        for step in result.steps:
            if not isinstance(step, JointStep):
                continue
            joint = result.joints[step.step - 1]
            parents = {c.parent for c in step.cuts}
            refused = {r.block for r in step.refusals}
            for solve in step.solves:
                model = joint_lp(result.blocks[solve.block].faces, joint, settings)
                near = np.asarray(solve.point) if solve.status == "optimal" else np.asarray(joint.centre)
                answer = exact.intersection(model.normals, model.offsets, model.plane_normal,
                                            model.plane_offset, near)  # fmt: skip
                cuts = answer.optimal and answer.value < -cut
                if (solve.block in parents) != cuts and not (cuts and solve.block in refused):
                    problems.append(
                        f"{backend}: step {step.step}, block {solve.block}: exact s = "
                        f"{float(answer.value):.4g}, cut tolerance {float(cut):.4g}, but "
                        f"{'cut' if solve.block in parents else 'not cut'}"
                    )
        for block in result.final_blocks():
            if not exact.inside_by(
                block.faces.normals, block.faces.offsets, block.chebyshev_centre, Fraction(0)
            ):
                problems.append(f"{backend}: block {block.id}'s centre is not strictly inside it")
    if len(set(counts.values())) > 1:
        problems.append(f"backends disagree: {counts}")
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dim", type=int, choices=(2, 3), default=None)
    parser.add_argument("--family", choices=(*FAMILIES, "fan"), nargs="+", default=None)
    parser.add_argument("--out", type=Path, default=Path("fuzz-failures"))
    parser.add_argument("--oracle", action="store_true", help="near-parallel and near-vertex cases "
                        "on every backend against exact arithmetic")  # fmt: skip
    args = parser.parse_args()
    if args.oracle and not args.family:
        args.family = list(ORACLE_FAMILIES)
    tried: collections.Counter[str] = collections.Counter()
    failed: collections.Counter[str] = collections.Counter()
    written: list[tuple[str, int, str]] = []
    started = time.perf_counter()
    number = 0
    while time.perf_counter() - started < args.seconds:
        number += 1
        seed = args.seed * 1_000_000 + number
        choose = RandomChooser(seed)
        family = choose.choice(args.family) if args.family else None
        try:
            case = fan_case(choose, args.dim) if family == "fan" else make_case(choose, family, args.dim)
        except Exception as error:  # building slices the ordinary joints: that may fail too
            tried["(building)"] += 1
            failed["(building)"] += 1
            written.append(("(building)", seed, f"{type(error).__name__}: {error}"))
            continue
        tried[case.family] += 1
        problems = check(case) + (oracle_problems(case) if args.oracle else [])
        if not problems:
            continue
        failed[case.family] += 1
        case.note = f"seed {seed}; {case.note}; problems: " + " | ".join(problems)
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / f"{case.family}-{seed}.json"
        path.write_text(case.to_json() + "\n")
        written.append((case.family, seed, f"{path}: {problems[0]}"))
    seconds = time.perf_counter() - started
    oracle = ", exact oracle on every backend" if args.oracle else ""
    print(
        f"fuzz_geometry: seed {args.seed}, dim {args.dim or '2+3'}, {seconds:.0f} s, {number} cases{oracle}"
    )
    print(f"{'family':14s} {'tried':>7s} {'failed':>7s}")
    for family in (*FAMILIES, "fan", "(building)"):
        if tried[family]:
            print(f"{family:14s} {tried[family]:7d} {failed[family]:7d}")
    print(f"{'all':14s} {sum(tried.values()):7d} {sum(failed.values()):7d}")
    for family, seed, what in written:
        print(f"  {family} seed {seed}: {what}")
    return 1 if written else 0


if __name__ == "__main__":
    sys.exit(main())
