"""The four stability samples show what their descriptions say, measured block by block: the
planar slide's and the wedge's FS, the roof's falling tetrahedron, and the key blocks of Kim's
tunnel in the three modes (the paper's point after Fig. 23)."""

import re
from pathlib import Path

import numpy as np
import pytest

from rockslice_gui.core.files.project import load_project, run_project
from rockslice_gui.core.geometry.joint import FaceKind
from rockslice_gui.core.stability.analysis import analyse_result

SAMPLES = Path(__file__).resolve().parents[1] / "samples"


def _analysis(name, mode=None):
    project = load_project(SAMPLES / f"{name}.rockslice.json")
    result = run_project(project, {"mode": mode} if mode else None)
    return project, analyse_result(result, project.free_faces, project.unit_weight)


def _key_bodies(analysis):
    return [b for b in analysis.bodies.values() if b.stability_class == "key-block"]


def _numbers(text):
    return {float(n.replace(",", "")) for n in re.findall(r"\d[\d,]*\.?\d*", text)}


def test_planar_slide_sample_has_one_sliding_key_block_of_the_stated_fs():
    project, analysis = _analysis("planar-slide-2d")
    (key,) = _key_bodies(analysis)
    assert key.mode.name == "sliding-one-face"
    assert round(key.mode.factor_of_safety, 2) == 0.93
    summary = analysis.summary()
    assert (summary["blocks"], summary["exposed"], summary["removable"], summary["key_block"]) == (4, 4, 2, 1)
    assert {0.93, 3392, 2938, 208, 1696, 130.5} <= _numbers(project.description)
    assert round(key.weight) == 3392 and round(key.mode.normal_forces[0]) == 2938
    assert round(key.mode.driving) == 1696 and round(key.volume, 1) == 130.5
    assert analysis.count("safe-removable") == 1


def test_wedge_sample_slides_on_both_joints_at_the_stated_fs():
    project, analysis = _analysis("wedge-slope-3d")
    (key,) = _key_bodies(analysis)
    assert key.mode.name == "sliding-two-faces"
    assert round(key.mode.factor_of_safety, 2) == 0.61
    assert [round(n) for n in key.mode.normal_forces] == [2069, 2069]
    assert round(key.weight) == 5493 and round(key.mode.driving) == 3945
    assert key.direction[2] == pytest.approx(np.sin(np.radians(45.9047)), abs=1e-4)  # plunge 45.9
    assert {0.61, 5493, 2069, 3945, 211.3, 45.9} <= _numbers(project.description)
    assert analysis.count("safe-removable") == 2


def test_tunnel_roof_sample_drops_its_tetrahedron():
    project, analysis = _analysis("tunnel-roof-3d")
    (key,) = _key_bodies(analysis)
    assert key.mode.name == "falling" and key.factor_of_safety == 0.0
    assert round(key.volume, 1) == 15.6 and round(key.weight) == 405
    assert len(analysis.bodies) < len(analysis.pieces)  # the clustered pieces move as bodies
    assert {15.6, 405} <= _numbers(project.description)


KIM_TUNNEL = {"persistent": (43, 5, 0.61), "non-persistent": (31, 3, 0.32), "min-size": (24, 2, 0.28)}


@pytest.mark.parametrize("mode", list(KIM_TUNNEL))
def test_kim_tunnel_gives_the_stated_key_blocks_in_each_mode(mode):
    project, analysis = _analysis("kim-tunnel-2d", mode)
    exposed, keys, volume = KIM_TUNNEL[mode]
    summary = analysis.summary()
    assert (summary["exposed"], summary["key_block"]) == (exposed, keys)
    assert round(summary["key_block_volume"], 2) == volume
    assert {exposed, keys, volume} <= _numbers(project.description)
    # every key block faces the tunnel: its free faces are there, not on the section's sides
    pieces = {piece.id: piece for piece in analysis.pieces}
    for body in _key_bodies(analysis):
        centre = np.mean([pieces[m].centroid for m in body.members], axis=0)
        assert 3.0 < centre[0] < 9.5 and 1.5 < centre[1] < 6.0


def test_kim_tunnel_frees_fewer_key_blocks_as_the_model_has_fewer_fractures():
    """Persistent joints are the conservative extreme (section 3.3): most key blocks, most volume."""
    found = {mode: _analysis("kim-tunnel-2d", mode)[1].summary() for mode in KIM_TUNNEL}
    keys = [found[m]["key_block"] for m in KIM_TUNNEL]
    volumes = [found[m]["key_block_volume"] for m in KIM_TUNNEL]
    assert keys == sorted(keys, reverse=True) and len(set(keys)) == 3
    assert volumes == sorted(volumes, reverse=True)


def test_a_cluster_moves_as_one_its_inner_faces_are_no_contacts():
    """Section 3.4: the blocks a construction joint split are one concave block again."""
    _, analysis = _analysis("kim-tunnel-2d", "non-persistent")
    body = {piece.id: piece.body for piece in analysis.pieces}
    clusters = [b for b in analysis.bodies.values() if len(b.members) > 1]
    assert len(clusters) == 48  # the description's 48 clusters
    assert all(body[c.piece] != body[c.neighbour] for c in analysis.contacts if c.neighbour is not None)
    classes = analysis.classes()
    assert all(len({classes[m] for m in cluster.members}) == 1 for cluster in clusters)
    # the construction faces between a cluster's members are covered by each other: not free
    pieces = {piece.id: piece for piece in analysis.pieces}
    inner = 0
    for cluster in clusters:
        for member in cluster.members:
            faces = pieces[member].faces
            for face in pieces[member].shapes:
                touching = {c.neighbour for c in analysis.contacts if (c.piece, c.face) == (member, face)}
                if faces.kinds[face] == FaceKind.CONSTRUCTION and not touching:
                    inner += analysis.cover[(member, face)].free_area == 0.0
    assert inner > 0
