"""Who solves the LPs, and where, changes the time and nothing else.

* every LP backend (``batched``, ``highs``, ``scipy``) gives the same blocks, ids and step log,
  record for record and bit for bit, on random projects in 2-D and 3-D in every mode;
* the batched Eq. 7 / Eq. 16 rows are those of ``joint_lp`` (the LP the inspector prints);
* ``--workers 1``, ``2``, ``3`` and ``--scheduler local:2`` write the same blocks file, byte for
  byte but the ``seconds`` the run took.
"""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from rockslice_gui.cli import main
from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import FaceKind, joint_2d, joint_3d
from rockslice_gui.core.slicing import dask_scheduler
from rockslice_gui.core.slicing.batch import Rows, intersection_rows
from rockslice_gui.core.slicing.settings import LP_BACKENDS, SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.slicing.steplog import JointStep
from rockslice_gui.core.slicing.subdivision import joint_lp

from helpers import fingerprint

SIZE = 10.0


def _joints(seed: int, dimension: int, count: int):
    rng = np.random.default_rng(seed)
    joints = []
    for i in range(count):
        point = rng.uniform(0.5, SIZE - 0.5, dimension)
        kind = FaceKind.CONSTRUCTION if i == count - 1 else FaceKind.BOUNDARY if i == 0 else FaceKind.JOINT
        if dimension == 3:
            extent = None if rng.random() < 0.3 else {"shape": "square", "length": float(rng.uniform(2, 8))}
            joint = joint_3d(
                rng.uniform(0, 90), rng.uniform(0, 360), point, extent=extent, index=i, kind=kind
            )
        else:
            length = None if rng.random() < 0.3 else float(rng.uniform(2, 8))
            joint = joint_2d(float(rng.uniform(0, 180)), point, length=length, index=i, kind=kind)
        joints.append(joint)
    return joints


MODES = st.sampled_from(
    [
        SliceSettings(mode="persistent"),
        SliceSettings(mode="non-persistent"),
        SliceSettings(mode="min-size", min_size=1.0, max_aspect=12.0),
        SliceSettings(mode="non-persistent", redundancy="each-step"),
        SliceSettings(mode="persistent", bounding_spheres=False, redundancy="off"),
    ]
)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 100_000), dimension=st.sampled_from([2, 3]), options=MODES)
def test_every_backend_gives_the_same_blocks_ids_and_step_log(seed, dimension, options):
    joints = _joints(seed, dimension, 9 if dimension == 3 else 14)
    domain = box_faces(np.zeros(dimension), np.full(dimension, SIZE))
    zone = box_faces(np.zeros(dimension), np.full(dimension, 2.0))
    results = {
        backend: slice_blocks(domain, joints, replace(options, lp_backend=backend), excavations=[zone])
        for backend in LP_BACKENDS
    }
    expected = fingerprint(results["batched"])
    for backend in ("highs", "scipy"):
        assert fingerprint(results[backend]) == expected, backend


def eq7_apart(normals: np.ndarray, offsets: np.ndarray, plane: np.ndarray, offset: float) -> float | None:
    """Eq. 7 (Eq. 16 with the polygon's edges among the rows; a construction joint is always
    persistent) solved here, apart from the engine: minimise s over (x, s) subject to
    a_i . x - s <= d_i and n . x = d; ``None`` if infeasible."""
    dimension = len(plane)
    answer = linprog(
        np.r_[np.zeros(dimension), 1.0],
        A_ub=np.c_[normals, -np.ones(len(offsets))],
        b_ub=offsets,
        A_eq=np.r_[plane, 0.0][None, :],
        b_eq=[offset],
        bounds=[(None, None)] * (dimension + 1),
        method="highs-ipm",
    )
    return float(answer.fun) if answer.status == 0 else None


@pytest.mark.parametrize("backend", LP_BACKENDS)
@pytest.mark.parametrize(
    ("seed", "dimension", "mode"),
    [(1, 2, "non-persistent"), (2, 3, "non-persistent"), (3, 2, "persistent"), (4, 3, "persistent")],
)
def test_every_backends_cuts_are_those_of_eq_7_solved_apart(backend, seed, dimension, mode):
    joints = _joints(seed, dimension, 9 if dimension == 3 else 14)
    domain = box_faces(np.zeros(dimension), np.full(dimension, SIZE))
    result = slice_blocks(domain, joints, SliceSettings(mode=mode, lp_backend=backend))
    cut, store, checked = result.tolerances.cut, result.blocks.store, 0
    for step in (s for s in result.steps if isinstance(s, JointStep)):
        joint = joints[step.joint]
        cut_here = set(step.cuts.parents.tolist())
        for block, s in zip(step.solves.blocks.tolist(), step.solves.s.tolist(), strict=True):
            faces = store.faces(block)
            normals, offsets = faces.normals, faces.offsets
            if mode != "persistent" and joint.extent is not None and joint.kind != FaceKind.CONSTRUCTION:
                normals = np.vstack([normals, joint.extent.edge_normals])
                offsets = np.r_[offsets, joint.extent.edge_offsets]
            apart = eq7_apart(normals, offsets, joint.normal, joint.offset)
            if apart is None:  # the plane misses the block's rows altogether: no cut
                assert block not in cut_here
                continue
            if abs(apart + cut) < 1e-6 * result.tolerances.length:
                continue  # too near the threshold for a second solver to settle it
            assert s == pytest.approx(apart, abs=1e-7 * result.tolerances.length)
            is_boundary = bool(store.boundary[block])
            assert (block in cut_here) == (apart < -cut and not is_boundary), (step.step, block, s, apart)
            checked += 1
    assert checked > 20


def test_the_batched_rows_are_the_rows_of_joint_lp():
    """One source of truth for the LP inspector: each block's rows in a batch are ``joint_lp``'s."""
    rng = np.random.default_rng(5)
    blocks = [box_faces(np.zeros(3), np.full(3, SIZE))]
    for k in range(5):
        blocks.append(
            blocks[-1].with_joint_face(joint_3d(*rng.uniform(0, 90, 2), rng.uniform(1, 9, 3), index=k), 1.0)
        )
    starts = np.concatenate([[0], np.cumsum([len(b) for b in blocks])]).astype(np.int64)
    rows = Rows(np.vstack([b.normals for b in blocks]), np.concatenate([b.offsets for b in blocks]), starts)
    joint = joint_3d(40, 120, [5, 5, 5], extent={"shape": "polygon", "sides": 6, "radius": 2.0})
    for mode in ("persistent", "non-persistent"):
        options = SliceSettings(mode=mode)
        batch = intersection_rows(rows, joint, options.mode != "persistent")
        for k, faces in enumerate(blocks):
            model = joint_lp(faces, joint, options)
            lo, hi = batch.starts[k], batch.starts[k + 1]
            assert np.array_equal(batch.normals[lo:hi], model.normals)
            assert np.array_equal(batch.offsets[lo:hi], model.offsets)


SAMPLE = str(Path(__file__).resolve().parents[1] / "samples" / "hudson-limestone-3d.rockslice.json")


def _blocks_file(tmp_path, name: str, *options: str) -> str:
    """Hudson's limestone in persistent mode (a thousand blocks: enough to share out) as written."""
    out = tmp_path / f"{name}.json"
    assert main(["slice", SAMPLE, "--mode", "persistent", "--out", str(out), *options]) == 0
    document = json.loads(out.read_text())
    assert document["summary"]["blocks"] > 500
    return re.sub(r'"seconds": ?[0-9.e+-]+', '"seconds": 0', out.read_text())


def test_workers_and_a_dask_cluster_write_the_same_blocks_file(tmp_path, monkeypatch):
    import distributed  # noqa: F401 (the test extras install it: a missing Dask fails here, never skips)

    # --workers N really slices in N processes here: Hudson's 56 joints are below the size where
    # parallel slicing pays, and a busy machine has fewer idle cores than workers
    monkeypatch.setattr("rockslice_gui.core.slicing.parallel.PARALLEL_FROM_JOINTS", 1)
    monkeypatch.setattr("os.getloadavg", lambda: (0.0, 0.0, 0.0))
    monkeypatch.setattr("os.cpu_count", lambda: 4)

    one = _blocks_file(tmp_path, "one")
    assert _blocks_file(tmp_path, "two", "--workers", "2") == one
    assert _blocks_file(tmp_path, "three", "--workers", "3") == one
    assert _blocks_file(tmp_path, "dask", "--scheduler", "local:2") == one


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--lp-backend", "glpk"], '--lp-backend: "glpk" is not one of batched, highs, scipy'),
        (["--scheduler", "local:0"], '--scheduler: "local:0" needs a whole number of workers of at least 1'),
        (["--scheduler", "bogus"], '--scheduler: "bogus" is not local:N or a scheduler address with a port'),
        (
            ["--scheduler", "local:2", "--workers", "2"],
            '--scheduler: "local:2" cannot be combined with --workers',
        ),
    ],
)
def test_bad_backend_or_scheduler_is_one_line_and_exit_2(options, message, capsys):
    assert main(["slice", SAMPLE, *options]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"rockslice: {message}") and "\n" not in err


def test_an_unreachable_scheduler_is_one_line_naming_it_after_the_stated_timeout(monkeypatch, capsys):
    import distributed  # noqa: F401 (the test extras install it: a missing Dask fails here, never skips)

    monkeypatch.setattr(dask_scheduler, "CONNECT_TIMEOUT", 0.5)
    assert main(["slice", SAMPLE, "--scheduler", "tcp://127.0.0.1:1"]) == 2
    err = capsys.readouterr().err
    assert err == 'rockslice: --scheduler: "tcp://127.0.0.1:1" no Dask scheduler answered within 0.5 s\n'
