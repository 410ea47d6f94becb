"""Vertices, face loops, volume and centroid of a block, computed *after* the slicing.

The slicer never needs vertices: a block is only its half-spaces ``normals @ x <= offsets``
(section 2.1) and every cut is decided by a linear program. Section 2.4 of the paper notes that
vertices and edges may still be wanted afterwards (for display, volumes, bounding boxes) and can
be found "using existing methods in the literature"; here that method is the half-space
intersection of Qhull (``scipy.spatial.HalfspaceIntersection``), seeded at a strictly interior
point such as the block's Chebyshev centre (Eq. 18).

Qhull merges exactly degenerate vertices itself (four planes through one point in 3-D give one
vertex), but planes that *nearly* meet in one point give several vertices a rounding error
apart. Those are merged here when closer than ``tol``. A face keeps a vertex loop only if it
still has positive measure afterwards; a face without a loop is geometrically redundant
(the property that Eq. 8 decides by linear programming).

The same code serves 2-D (polygons, edges, area) and 3-D (polyhedra, polygons, volume); it only
branches where the two differ intrinsically, in how a face's vertices are ordered.

SciPy's spatial and sparse modules are imported when a block is first computed here, not with
the module: the batch geometry (``polytopes``) needs only its types, and the command line loads
faster without them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .block import Block, Faces
from .tolerance import Tolerances, centred_offsets

__all__ = [
    "BlockGeometry",
    "DegenerateBlockError",
    "block_geometry",
    "face_has_area",
    "geometry_of",
    "order_face_vertices",
    "vertex_tolerance",
]


class DegenerateBlockError(ValueError):
    """The block has no volume (area in 2-D) at the given tolerance, or Qhull could not build it."""


@dataclass(frozen=True, eq=False)
class BlockGeometry:
    """The vertices of a convex block and how its faces are bounded by them.

    ``vertices`` is ``(V, dim)``. ``face_loops`` holds ``(face_index, vertex_indices)`` for each
    face of positive area (3-D) or positive length (2-D), ``face_index`` indexing the block's
    ``Faces``. In 3-D a loop runs counter-clockwise seen from outside the block, so the
    right-hand rule gives the outward normal; in 2-D a face is an edge with its two vertices in
    counter-clockwise order around the polygon. ``polygon`` is the 2-D polygon's vertex loop,
    counter-clockwise (empty in 3-D). ``volume`` is the area in 2-D; ``centroid`` the exact
    centre of mass of the solid block.
    """

    vertices: np.ndarray
    face_loops: tuple[tuple[int, tuple[int, ...]], ...]
    polygon: tuple[int, ...]
    volume: float
    centroid: np.ndarray

    @property
    def dimension(self) -> int:
        return int(self.vertices.shape[1])

    @property
    def faces_with_area(self) -> frozenset[int]:
        """Indices (into the block's ``Faces``) of the faces that bound the block with positive measure."""
        return frozenset(index for index, _ in self.face_loops)


def face_has_area(geometry: BlockGeometry, face_index: int) -> bool:
    """Whether face ``face_index`` has positive area (3-D) / length (2-D): it is not redundant."""
    return face_index in geometry.faces_with_area


def block_geometry(
    faces: Faces, interior_point: np.ndarray, tol: float, origin: np.ndarray | None = None
) -> BlockGeometry:
    """The vertices, face loops, volume and centroid of the block ``faces`` (section 2.4).

    ``interior_point`` must lie strictly inside every half-space (the caller passes the
    Chebyshev centre of Eq. 18). ``tol`` is a length: vertices closer than ``tol`` are merged, a
    vertex lies on a face when ``|a . v - d| <= tol``, and a face gets a loop when at least
    ``dim`` vertices lie on it and its measure exceeds ``tol * scale`` with
    ``scale = diameter ** (dim - 2)`` (``diameter`` being the vertices' bounding-box diagonal), so
    area > tol * diameter in 3-D and length > tol in 2-D.

    The volume and centroid are those of the convex hull of Qhull's corners as they are, before
    any merging: a joint that passes a rounding error from a vertex leaves a sliver edge there,
    and merging its ends would move the block's boundary by up to ``tol``. Siblings' volumes
    then add up to their parent's to rounding, however close to a vertex the joint passed.

    Everything is computed in coordinates centred on ``origin`` (default: the interior point)
    and moved back only at the end, so a block 1e6 m from the global origin keeps the digits a
    small block needs: its volume and centroid are those of the centred vertices. Blocks of one
    run should pass one ``origin`` (``geometry_of`` passes the domain's centre): a face two
    blocks share is then moved to the same centred plane in both, bit for bit (its normal and
    offset are the other's negated, and ``centred_offsets`` sums in a fixed order), so their
    volumes add up to the domain's.

    Raises ``ValueError`` if the point is not strictly inside or the block is unbounded, and
    ``DegenerateBlockError`` (a ``ValueError``) if the block is flat at this tolerance.
    """
    normals = np.asarray(faces.normals, dtype=float)
    point = np.asarray(interior_point, dtype=float)
    shift = point if origin is None else np.asarray(origin, dtype=float)
    offsets = centred_offsets(normals, np.asarray(faces.offsets, dtype=float), shift)
    local_point = point - shift
    _check_interior(normals, offsets, local_point)
    corners = _halfspace_vertices(normals, offsets, local_point)
    vertices = _merge_close(corners, tol)
    if len(vertices) < len(corners):
        _volume_and_centroid(vertices)  # raises if the block is flat at this tolerance
    volume, centroid = _volume_and_centroid(corners)
    diameter = float(np.linalg.norm(np.ptp(vertices, axis=0)))
    min_measure = tol * diameter ** (vertices.shape[1] - 2)
    on_face = np.abs(vertices @ normals.T - offsets) <= tol  # (V, N): vertex v lies on face i
    candidates = np.flatnonzero(on_face.sum(axis=0) >= vertices.shape[1])
    loops = []
    for index in candidates:
        loop = _face_loop(vertices, np.flatnonzero(on_face[:, index]), normals[index], min_measure)
        if loop:
            loops.append((int(index), loop))
    polygon = _angular_order(vertices) if vertices.shape[1] == 2 else ()
    vertices = vertices + shift
    centroid = centroid + shift
    vertices.setflags(write=False)
    centroid.setflags(write=False)
    return BlockGeometry(vertices, tuple(loops), polygon, volume, centroid)


def vertex_tolerance(tolerances: Tolerances, inscribed_radius: float) -> float:
    """The vertex tolerance for a block: the domain's, or a hundredth of the block's inscribed
    radius if that is smaller. The slicer may legitimately leave a sliver thinner than the
    domain's vertex tolerance (it cuts whenever Eq. 7 gives ``s < -cut``), and its vertices must
    not be merged."""
    return min(tolerances.vertex, 0.01 * inscribed_radius)


def geometry_of(block: Block, tolerances: Tolerances) -> BlockGeometry:
    """The geometry of a finished block, seeded at its Chebyshev centre (Eq. 18), computed in
    coordinates centred on the domain (``tolerances.origin``)."""
    tol = vertex_tolerance(tolerances, block.inscribed_radius)
    return block_geometry(block.faces, block.chebyshev_centre, tol, np.asarray(tolerances.origin))


def _check_interior(normals: np.ndarray, offsets: np.ndarray, point: np.ndarray) -> None:
    slack = offsets - normals @ point
    worst = int(np.argmin(slack))
    if not slack[worst] > 0.0:
        raise ValueError(
            f"interior point {point.tolist()} is not strictly inside the block: "
            f"face {worst} has slack {slack[worst]:.3g} (must be > 0)"
        )


def _halfspace_vertices(normals: np.ndarray, offsets: np.ndarray, point: np.ndarray) -> np.ndarray:
    """All vertices from Qhull's half-space intersection (``A x - d <= 0`` in scipy's form)."""
    from scipy.spatial import HalfspaceIntersection, QhullError  # SciPy's spatial: only when used

    halfspaces = np.hstack([normals, -offsets[:, None]])
    try:
        with np.errstate(divide="ignore", invalid="ignore"):  # unbounded: inf/nan, reported below
            intersections = HalfspaceIntersection(halfspaces, point).intersections
    except QhullError as error:
        raise DegenerateBlockError(
            f"Qhull could not intersect the {len(offsets)} faces: {_first_line(error)}"
        ) from error
    if not np.all(np.isfinite(intersections)):
        raise ValueError("the block is unbounded: its faces do not enclose a finite region")
    return intersections


def _first_line(error: Exception) -> str:
    """Qhull's messages run to many lines; the first one says what went wrong."""
    return str(error).strip().splitlines()[0]


def _merge_close(points: np.ndarray, tol: float) -> np.ndarray:
    """Replace each cluster of points chained by distances ``<= tol`` by its mean, in first-seen order."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(tol, output_type="ndarray")
    if len(pairs) == 0:
        return points
    count = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(count, count))
    _, labels = connected_components(graph, directed=False)
    _, first, cluster = np.unique(labels, return_index=True, return_inverse=True)
    cluster = np.argsort(np.argsort(first))[cluster]  # number clusters by their first member
    sums = np.zeros((len(first), points.shape[1]))
    np.add.at(sums, cluster, points)
    return sums / np.bincount(cluster)[:, None]


def _volume_and_centroid(vertices: np.ndarray) -> tuple[float, np.ndarray]:
    """Hull volume, and the exact centroid from simplices fanned out of the vertices' mean.

    Each hull facet simplex (a triangle in 3-D, an edge in 2-D) and the mean form a tetrahedron
    (triangle); the centroid is their volume-weighted mean of simplex centroids.
    """
    from scipy.spatial import ConvexHull, QhullError

    dim = vertices.shape[1]
    try:
        hull = ConvexHull(vertices)
    except QhullError as error:
        raise DegenerateBlockError(
            f"the block's {len(vertices)} vertices span no volume: {_first_line(error)}"
        ) from error
    apex = vertices.mean(axis=0)
    simplices = vertices[hull.simplices]  # (S, dim, dim)
    sizes = np.abs(np.linalg.det(simplices - apex)) / math.factorial(dim)
    centres = (simplices.sum(axis=1) + apex) / (dim + 1)
    total = float(sizes.sum())
    if not total > 0.0:
        raise DegenerateBlockError("the block has zero volume")
    return float(hull.volume), sizes @ centres / total


def _plane_basis(normal: np.ndarray) -> np.ndarray:
    """Orthonormal rows spanning the plane ``normal . x = 0``, oriented so ``det([normal, basis]) > 0``.

    In 3-D that makes ``basis[0] x basis[1] = normal`` (counter-clockwise seen from the tip of the
    normal); in 2-D ``basis[0]`` is the normal turned by +90 degrees, the counter-clockwise
    direction along an edge whose outward normal is ``normal``.

    The rows are those of the Householder reflection ``H`` that maps ``sigma e_k`` to ``normal``
    (``k`` its largest component, ``sigma = -sign(normal_k)`` so that ``|w| >= sqrt(2)``), less row
    ``k``, which is ``sigma * normal``. Moving that row to the top takes ``k`` row swaps and
    ``det H = -1``, so ``det([normal, basis]) = -sigma (-1)^k``; a negative sign flips ``basis[0]``.
    """
    k = int(np.argmax(np.abs(normal)))
    sigma = -1.0 if normal[k] > 0.0 else 1.0
    w = normal.copy()
    w[k] -= sigma
    basis = np.delete(np.eye(normal.shape[0]) - 2.0 * np.outer(w, w) / (w @ w), k, axis=0)
    if sigma * (-1) ** k > 0.0:
        basis[0] = -basis[0]
    return basis


def _angular_order(points: np.ndarray) -> tuple[int, ...]:
    """Indices of 2-D ``points`` sorted counter-clockwise around their mean."""
    rel = points - points.mean(axis=0)
    return tuple(int(i) for i in np.argsort(np.arctan2(rel[:, 1], rel[:, 0]), kind="stable"))


def _order_on_plane(points: np.ndarray, normal: np.ndarray) -> tuple[tuple[int, ...], np.ndarray]:
    """``order_face_vertices``, and the points' coordinates in the plane's oriented basis."""
    local = np.asarray(points, dtype=float) @ _plane_basis(np.asarray(normal, dtype=float)).T
    if local.shape[1] == 1:
        return (int(np.argmin(local[:, 0])), int(np.argmax(local[:, 0]))), local
    return _angular_order(local), local


def order_face_vertices(points: np.ndarray, normal: np.ndarray) -> tuple[int, ...]:
    """Order points lying on one face (or joint plane) of outward normal ``normal``.

    The points must be in convex position (the vertices of a convex polygon in 3-D, points of
    one segment in 2-D). In 3-D all of them are returned counter-clockwise seen from the tip of
    ``normal`` (the right-hand rule gives ``normal``); in 2-D only the two ends of the segment,
    in the counter-clockwise direction around a polygon for which ``normal`` points outward.
    """
    return _order_on_plane(points, normal)[0]


def _face_loop(
    vertices: np.ndarray, on_face: np.ndarray, normal: np.ndarray, min_measure: float
) -> tuple[int, ...]:
    """The ordered indices of the vertices ``on_face`` bounding one face; ``()`` if its measure is too small.

    The measure is the face's length (2-D) or its area (3-D, the shoelace formula in the face's
    oriented basis, positive for a counter-clockwise loop).
    """
    order, local = _order_on_plane(vertices[on_face], normal)
    ordered = local[list(order)]
    if ordered.shape[1] == 1:
        measure = float(ordered[-1, 0] - ordered[0, 0])
    else:
        x, y = ordered.T
        measure = 0.5 * float(x[:-1] @ y[1:] - x[1:] @ y[:-1] + x[-1] * y[0] - x[0] * y[-1])
    if measure <= min_measure:
        return ()
    return tuple(int(on_face[i]) for i in order)
