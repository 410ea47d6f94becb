"""Fuzz the engine with nearly degenerate cases until time is up (not part of the test suite).

    python benchmarks/fuzz_geometry.py --seconds 300 --seed 1 [--dim 2|3] [--family vertex ...]
        [--out fuzz-failures]

Each case is built by ``tests/degenerate.py`` (the builders the property-based suite uses) from
the seed ``SEED * 1_000_000 + n`` for its number ``n``: a box 1 mm to 10 km across, at the origin
or up to 1e6 m away, a few joints, then joints of one family put on purpose through a block's
vertex or edge, 1e-10..1e-9 rad off a face, twice in one plane, on a domain face, or a sliver
1e-6..1e-10 of the domain away, in a random mode. ``degenerate.check`` lists what went wrong
(a crash, a block of non-positive inscribed radius, volumes that do not add up to 1e-9, blocks
that overlap, an LP that did not end optimal and was not reported, or cut).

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

from degenerate import FAMILIES, RandomChooser, check, make_case


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dim", type=int, choices=(2, 3), default=None)
    parser.add_argument("--family", choices=FAMILIES, nargs="+", default=None)
    parser.add_argument("--out", type=Path, default=Path("fuzz-failures"))
    args = parser.parse_args()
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
            case = make_case(choose, family, args.dim)
        except Exception as error:  # building slices the ordinary joints: that may fail too
            tried["(building)"] += 1
            failed["(building)"] += 1
            written.append(("(building)", seed, f"{type(error).__name__}: {error}"))
            continue
        tried[case.family] += 1
        problems = check(case)
        if not problems:
            continue
        failed[case.family] += 1
        case.note = f"seed {seed}; {case.note}; problems: " + " | ".join(problems)
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / f"{case.family}-{seed}.json"
        path.write_text(case.to_json() + "\n")
        written.append((case.family, seed, f"{path}: {problems[0]}"))
    seconds = time.perf_counter() - started
    print(f"fuzz_geometry: seed {args.seed}, dim {args.dim or '2+3'}, {seconds:.0f} s, {number} cases")
    print(f"{'family':14s} {'tried':>7s} {'failed':>7s}")
    for family in (*FAMILIES, "(building)"):
        if tried[family]:
            print(f"{family:14s} {tried[family]:7d} {failed[family]:7d}")
    print(f"{'all':14s} {sum(tried.values()):7d} {sum(failed.values()):7d}")
    for family, seed, what in written:
        print(f"  {family} seed {seed}: {what}")
    return 1 if written else 0


if __name__ == "__main__":
    sys.exit(main())
