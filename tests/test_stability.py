"""Key blocks and their factor of safety against hand calculations (Hoek & Bray, Goodman & Shi),
and the properties every analysis must keep: rigid motions change nothing, and no block's
direction pushes into a contact."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from rockslice_gui.core.files.project import parse_project, run_project
from rockslice_gui.core.geometry.block import Faces, box_faces
from rockslice_gui.core.geometry.orientation import normal_from_dip
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.stability.analysis import analyse_pieces, analyse_result
from rockslice_gui.core.stability.pieces import domain_face_normals, gravity_of, pieces_of

UNIT_WEIGHT = 26.0


def _document(dimension, upper, joints, excavations=(), mode="persistent"):
    return {
        "format": "rockslice-project",
        "version": 1,
        "dimension": dimension,
        "domain": {"min": [0] * dimension, "max": upper},
        "settings": {"mode": mode},
        "joints": joints,
        "excavations": list(excavations),
    }


def _analyse(document, free_faces=()):
    project = parse_project(document, "test")
    result = run_project(project)
    return result, analyse_result(result, free_faces, UNIT_WEIGHT)


def _body_at(analysis, point):
    """The body whose piece holds ``point`` strictly inside."""
    for piece in analysis.pieces:
        if np.all(piece.faces.normals @ point < piece.faces.offsets):
            return analysis.body_of(piece.id)
    raise AssertionError(f"no piece holds {point}")


# --- the 2-D planar slide: bedding at psi = 30 degrees daylighting a 63.4 degree face, a crack --

PSI, PHI, COHESION = 30.0, 25.0, 10.0
PLANAR = _document(
    2,
    [40, 20],
    [
        {"angle": PSI, "point": [12, 4], "friction": PHI, "cohesion": COHESION},  # bedding
        {"angle": 90, "point": [30, 10], "friction": 30},  # tension crack at x = 30
        {"angle": float(np.degrees(np.arctan2(20, 10))), "point": [10, 0], "kind": "construction"},
    ],
    [{"vertices": [[0, 0], [10, 0], [20, 20], [0, 20]]}],
)
SLIDE_CORNERS = np.array([[12, 4], [30, 4 + 18 * np.tan(np.radians(PSI))], [30, 20], [20, 20]])


def _shoelace(corners):
    x, y = corners.T
    return 0.5 * abs(x @ np.roll(y, -1) - y @ np.roll(x, -1))


def test_planar_slide_factor_of_safety_is_hoek_and_brays():
    _, analysis = _analyse(PLANAR, ("top",))
    slide = _body_at(analysis, SLIDE_CORNERS.mean(axis=0))
    weight = UNIT_WEIGHT * _shoelace(SLIDE_CORNERS)  # kN per metre of width
    length = 18 / np.cos(np.radians(PSI))  # the bedding below the crack
    psi, phi = np.radians(PSI), np.radians(PHI)
    expected = (COHESION * length + weight * np.cos(psi) * np.tan(phi)) / (weight * np.sin(psi))
    assert slide.mode.name == "sliding-one-face"
    assert slide.mode.factor_of_safety == pytest.approx(expected, rel=1e-9)
    assert slide.mode.normal_forces == pytest.approx([weight * np.cos(psi)], rel=1e-9)
    assert slide.direction == pytest.approx([-np.cos(psi), -np.sin(psi)], abs=1e-12)
    assert slide.stability_class == ("key-block" if expected < 1 else "potential-key-block")


def test_planar_slide_rock_below_the_bedding_is_locked_though_it_faces_the_slope():
    _, analysis = _analyse(PLANAR, ("top",))
    below = _body_at(analysis, np.array([20.0, 3.0]))
    assert below.exposed and not below.removable
    assert below.stability_class == "non-removable"


def test_cohesion_counts_over_the_contact_area():
    """Doubling c adds c A / (W sin psi) to FS: the contact's area is the bedding's length."""
    stronger = {
        **PLANAR,
        "joints": [{**PLANAR["joints"][0], "cohesion": 2 * COHESION}, *PLANAR["joints"][1:]],
    }
    point = SLIDE_CORNERS.mean(axis=0)
    weak = _body_at(_analyse(PLANAR, ("top",))[1], point).mode.factor_of_safety
    strong = _body_at(_analyse(stronger, ("top",))[1], point).mode.factor_of_safety
    weight = UNIT_WEIGHT * _shoelace(SLIDE_CORNERS)
    length = 18 / np.cos(np.radians(PSI))
    assert strong - weak == pytest.approx(COHESION * length / (weight * np.sin(np.radians(PSI))), rel=1e-9)


# --- the 3-D wedge: two joints dipping 50 degrees, dip directions 150 and 210, a 70 degree face --

_FACE_TOP, _FACE_BOTTOM = 15 + 10 / np.tan(np.radians(70)), 15 - 10 / np.tan(np.radians(70))
WEDGE_PHI = 30.0


def _wedge_document(dips=(50, 50), directions=(150, 210)):
    return _document(
        3,
        [40, 40, 20],
        [
            {"dip": dips[0], "dip_direction": directions[0], "point": [15, 20, 10], "friction": WEDGE_PHI},
            {"dip": dips[1], "dip_direction": directions[1], "point": [15, 20, 10], "friction": WEDGE_PHI},
            {"dip": 70, "dip_direction": 180, "point": [15, 20, 10], "kind": "construction"},
        ],
        [
            {
                "vertices": [
                    [0, 0, 0],
                    [_FACE_TOP, 0, 0],
                    [0, 40, 0],
                    [_FACE_TOP, 40, 0],
                    [0, 0, 20],
                    [_FACE_BOTTOM, 0, 20],
                    [0, 40, 20],
                    [_FACE_BOTTOM, 40, 20],
                ]
            }
        ],
    )


WEDGE_POINT = np.array([19.0, 20.0, 2.0])  # inside the wedge, just behind the crest


def _hoek_bray_wedge(dips, directions, phi):
    """FS = K tan phi / tan psi_i, K = sin beta / sin(xi / 2) (Hoek & Bray 1981, eq. 8.2), from the
    wedge's geometry in the section normal to the line of intersection."""
    a, b = (normal_from_dip(dip, direction) for dip, direction in zip(dips, directions, strict=True))
    line = np.cross(a, b)
    line /= np.linalg.norm(line)
    line = line if line[2] > 0 else -line  # plunging: z down
    plunge = np.arcsin(line[2])
    horizontal = np.cross(line, [0.0, 0.0, 1.0])
    horizontal /= np.linalg.norm(horizontal)
    up = np.cross(horizontal, line)  # in the section, away from gravity
    up = up if up[2] < 0 else -up
    # each plane's trace in the section, pointing up out of the V
    traces = []
    for n in (a, b):
        trace = np.cross(line, n)
        traces.append(trace if trace @ up > 0 else -trace)
    xi = np.arccos(np.clip(traces[0] @ traces[1], -1, 1))
    bisector = (traces[0] + traces[1]) / np.linalg.norm(traces[0] + traces[1])
    beta = np.arccos(abs(bisector @ horizontal))
    return np.sin(beta) / np.sin(xi / 2) * np.tan(np.radians(phi)) / np.tan(plunge), np.degrees(beta)


def test_symmetric_wedge_factor_of_safety_is_the_wedge_factor_times_the_plane_one():
    _, analysis = _analyse(_wedge_document(), ("top",))
    wedge = _body_at(analysis, WEDGE_POINT)
    expected, beta = _hoek_bray_wedge((50, 50), (150, 210), WEDGE_PHI)
    assert beta == pytest.approx(90.0)  # symmetric: the bisector is vertical in the section
    # closed form for the symmetric case: tan psi_i = tan 50 cos 30, xi = 180 - angle of the normals
    psi_i = np.arctan(np.tan(np.radians(50)) * np.cos(np.radians(30)))
    between = np.arccos(normal_from_dip(50, 150) @ normal_from_dip(50, 210))
    closed = np.tan(np.radians(WEDGE_PHI)) / (np.sin((np.pi - between) / 2) * np.tan(psi_i))
    assert expected == pytest.approx(closed, rel=1e-12)
    assert wedge.mode.name == "sliding-two-faces"
    assert wedge.mode.factor_of_safety == pytest.approx(expected, rel=1e-9)
    assert wedge.stability_class == "key-block"
    assert wedge.mode.normal_forces[0] == pytest.approx(wedge.mode.normal_forces[1], rel=1e-9)


def test_asymmetric_wedge_with_equal_friction_keeps_hoek_and_brays_factor():
    dips, directions = (45, 65), (140, 215)
    _, analysis = _analyse(_wedge_document(dips, directions), ("top",))
    wedge = _body_at(analysis, WEDGE_POINT)
    expected, beta = _hoek_bray_wedge(dips, directions, WEDGE_PHI)
    assert abs(beta - 90.0) > 5.0
    assert wedge.mode.name == "sliding-two-faces"
    assert wedge.mode.factor_of_safety == pytest.approx(expected, rel=1e-9)


# --- the roof of a tunnel: a tetrahedron of three joints and the roof ---------------------------

TUNNEL = _document(
    3,
    [20, 20, 20],
    [{"dip": 60, "dip_direction": d, "point": [10, 10, 7], "friction": 35} for d in (0, 120, 240)]
    + [{"dip": 0, "dip_direction": 0, "point": [10, 10, z], "kind": "construction"} for z in (10, 14)]
    + [{"dip": 90, "dip_direction": 90, "point": [10, y, 12], "kind": "construction"} for y in (4, 16)],
    [{"min": [0, 4, 10], "max": [20, 16, 14]}],
)


def test_roof_tetrahedron_falls_with_factor_of_safety_zero():
    _, analysis = _analyse(TUNNEL)
    block = _body_at(analysis, np.array([10.0, 10.0, 9.0]))
    side = 2 * np.sqrt(3) * 3 / np.tan(np.radians(60))  # the roof triangle: inradius 3 / tan 60
    assert block.volume == pytest.approx(np.sqrt(3) / 4 * side**2 * 3 / 3, rel=1e-9)
    assert block.mode.name == "falling"
    assert block.mode.factor_of_safety == 0.0
    assert block.direction == pytest.approx([0.0, 0.0, 1.0])  # straight down: z points down
    assert block.stability_class == "key-block"
    assert analysis.count("key-block") == 1


# --- locked and safe blocks: a lattice of blocks -------------------------------------------------

LATTICE = _document(
    3,
    [3, 3, 2],
    [{"dip": 90, "dip_direction": 0, "point": [x, 1, 1]} for x in (1, 2)]
    + [{"dip": 90, "dip_direction": 90, "point": [1, y, 1]} for y in (1, 2)]
    + [{"dip": 0, "dip_direction": 0, "point": [1, 1, 1]}],
)


def test_blocks_with_contacts_on_every_side_are_non_removable_without_an_lp():
    _, analysis = _analyse(LATTICE)  # no free face: the rock continues beyond every side
    assert {b.stability_class for b in analysis.bodies.values()} == {"non-removable"}
    assert not any(b.exposed for b in analysis.bodies.values())
    assert analysis.lp_solves == 0


def test_a_block_resting_on_a_horizontal_floor_is_safe_removable():
    _, analysis = _analyse(LATTICE, ("top",))
    top = _body_at(analysis, np.array([1.5, 1.5, 0.5]))  # the middle of the upper layer
    assert top.exposed and top.removable and top.mode is None
    assert top.stability_class == "safe-removable"
    assert top.direction == pytest.approx([0.0, 0.0, -1.0])  # it can only be lifted out
    bottom = _body_at(analysis, np.array([1.5, 1.5, 1.5]))
    assert bottom.stability_class == "non-removable"
    assert analysis.count("safe-removable") == 9


# --- the properties ---------------------------------------------------------------------------


def _rotation(angles):
    (a, b, c) = np.radians(angles)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rx = np.array([[1, 0, 0], [0, np.cos(c), -np.sin(c)], [0, np.sin(c), np.cos(c)]])
    return rz @ ry @ rx


def _moved_faces(faces: Faces, rotation, shift) -> Faces:
    normals = faces.normals @ rotation.T
    return replace(faces, normals=normals, offsets=faces.offsets + normals @ shift)


def _moved_analysis(document, free_faces, rotation, shift):
    """The model, rotated and translated as a whole (gravity with it), sliced and analysed."""
    project = parse_project(document, "test")
    domain = _moved_faces(box_faces(project.domain_lower, project.domain_upper), rotation, shift)
    joints = []
    for joint in project.joints:
        normal = rotation @ joint.normal
        centre = rotation @ joint.centre + shift
        joints.append(replace(joint, normal=normal, offset=float(normal @ centre), centre=centre))
    zones = [_moved_faces(zone, rotation, shift) for zone in project.excavations]
    result = slice_blocks(domain, joints, project.settings, zones)
    free = domain_face_normals(project.dimension, free_faces) @ rotation.T
    gravity = rotation @ gravity_of(project.dimension)
    return analyse_pieces(pieces_of(result, free), gravity, UNIT_WEIGHT, result.tolerances.vertex)


def _by_centroid(analysis, rotation=None, shift=None):
    """Each body's class and FS, keyed by its first piece's centroid (moved back if given)."""
    table = {}
    for piece in analysis.pieces:
        body = analysis.body_of(piece.id)
        centroid = piece.centroid if rotation is None else rotation.T @ (piece.centroid - shift)
        table[tuple(np.round(centroid, 6))] = (body.stability_class, body.factor_of_safety)
    return table


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.tuples(st.floats(0, 360), st.floats(-90, 90), st.floats(0, 360)),
    st.tuples(*[st.floats(-1e3, 1e3)] * 3),
)
def test_rotating_and_translating_the_whole_model_changes_no_class_and_no_factor(angles, shift):
    rotation, shift = _rotation(angles), np.array(shift)
    for document, free in ((_wedge_document(), ("top",)), (TUNNEL, ())):
        _, still = _analyse(document, free)
        moved = _moved_analysis(document, free, rotation, shift)
        expected, found = _by_centroid(still), _by_centroid(moved, rotation, shift)
        assert found.keys() == expected.keys()
        for key, (klass, fs) in expected.items():
            assert found[key][0] == klass
            assert (fs is None) == (found[key][1] is None)
            if fs is not None:
                assert found[key][1] == pytest.approx(fs, rel=1e-7, abs=1e-9)


def _independently_removable(normals, dimension):
    """Whether some d != 0 has normals @ d <= 0: scipy's LP, apart from the analysis's HiGHS."""
    for cost in [*np.eye(dimension), *(-np.eye(dimension))]:
        found = linprog(-cost, A_ub=normals, b_ub=np.zeros(len(normals)), bounds=[(-1, 1)] * dimension)
        if found.status == 0 and -found.fun > 1e-7:
            return True
    return False


@pytest.mark.parametrize("document, free", [(PLANAR, ("top",)), (_wedge_document(), ("top",)), (TUNNEL, ())])
def test_no_direction_pushes_into_a_contact_and_an_lp_apart_agrees_on_removability(document, free):
    _, analysis = _analyse(document, free)
    pieces = {piece.id: piece for piece in analysis.pieces}
    for body in analysis.bodies.values():
        normals = np.array(
            [pieces[c.piece].faces.normals[c.face] for c in analysis.contacts if c.piece in body.members]
        ).reshape(-1, analysis.dimension)
        if body.direction is not None:
            assert np.all(normals @ body.direction <= 1e-9)
            assert np.linalg.norm(body.direction) == pytest.approx(1.0)
        if not body.fixed:
            assert body.removable == _independently_removable(normals, analysis.dimension)


def test_a_block_falling_between_vertical_faces_is_held_by_their_cohesion_only():
    """A column over an opening falls sliding on its four vertical joints: they carry no normal
    force, so FS = sum c A / W (0 without cohesion, the textbooks' falling block)."""
    cohesion = 5.0
    document = _document(
        3,
        [3, 3, 3],
        [{"dip": 90, "dip_direction": 0, "point": [x, 1, 1], "cohesion": cohesion} for x in (1, 2)]
        + [{"dip": 90, "dip_direction": 90, "point": [1, y, 1], "cohesion": cohesion} for y in (1, 2)]
        + [{"dip": 0, "dip_direction": 0, "point": [1, 1, 2]}],
        [{"min": [0, 0, 2], "max": [3, 3, 3]}],  # the opening below z = 2 (z down)
    )
    _, analysis = _analyse(document)
    column = _body_at(analysis, np.array([1.5, 1.5, 1.0]))
    weight = UNIT_WEIGHT * 1 * 1 * 2
    assert column.mode.name == "falling" and column.direction == pytest.approx([0, 0, 1])
    assert len(column.mode.planes) == 4 and column.mode.normal_forces == pytest.approx([0.0] * 4, abs=1e-9)
    assert column.mode.factor_of_safety == pytest.approx(4 * cohesion * (1 * 2) / weight, rel=1e-9)
    assert column.stability_class == "key-block"  # 0.77
    corner = _body_at(analysis, np.array([0.5, 0.5, 1.0]))  # two of its sides are the model's
    assert corner.mode.factor_of_safety == pytest.approx(2 * cohesion * 2 / weight, rel=1e-9)
