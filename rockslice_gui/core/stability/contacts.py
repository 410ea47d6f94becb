"""Contacts and free faces of the final blocks: coincident opposite faces and their overlap.

Two blocks touch where a face of one and a face of the other lie on the same plane with
opposite outward normals (``n_a = -n_b``, ``d_a = -d_b``): in a sliced rock mass that is the two
sides of one joint, so faces are matched joint by joint. The contact's area is the overlap of
the two face polygons in that plane: face ``a``'s polygon clipped to the half-spaces of block
``b``'s other faces (Sutherland–Hodgman; in 2-D, face ``a``'s segment clipped by Liang–Barsky),
since ``b``'s face is exactly the part of the plane inside ``b``'s other faces.

What of a face no alive block covers is *free*: it faced a block that was excavated (section 3.4:
the free surface outlined by construction joints, or an opening) — the face's measure less
its contacts' areas. A domain face is free when listed (``Piece.free``), else it is a contact
with the rock beyond the model (``neighbour`` ``None``). Faces of one body (a cluster) cover
each other but are not contacts: the body moves as one.

An overlap counts when its area exceeds ``tolerance * sqrt(area of the face)`` in 3-D (a contact
along an edge or at a corner has none), its length exceeds ``tolerance`` in 2-D.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..geometry.clipping import clip_shape, shape_measure
from ..geometry.joint import FaceKind
from .pieces import Piece

__all__ = ["Contact", "FaceCover", "find_contacts"]

_OPPOSITE = 1.0 - 1e-9
"""Two unit normals are opposite when their dot product is below ``-_OPPOSITE``."""


@dataclass(frozen=True)
class Contact:
    """Face ``face`` of piece ``piece`` touches ``neighbour`` (a piece id, or ``None`` for the rock
    beyond a domain face) over ``area`` (m², m per metre of width in 2-D)."""

    piece: int
    face: int
    neighbour: int | None
    area: float


@dataclass(frozen=True)
class FaceCover:
    """A face of positive measure: its ``area`` and the part of it no alive block covers."""

    area: float
    free_area: float


def _threshold(measure: float, dimension: int, tolerance: float) -> float:
    return tolerance * np.sqrt(measure) if dimension == 3 else tolerance


def _overlap(a: Piece, face_a: int, b: Piece, face_b: int) -> float:
    others = np.arange(len(b.faces)) != face_b
    clipped = clip_shape(a.shapes[face_a], b.faces.normals[others], b.faces.offsets[others])
    return shape_measure(clipped) if len(clipped) else 0.0


def _joint_faces(pieces: Sequence[Piece]) -> dict[int, list[tuple[int, int]]]:
    """Every face of positive measure made by a joint, as (position in ``pieces``, face), by joint."""
    by_joint: dict[int, list[tuple[int, int]]] = defaultdict(list)
    for position, piece in enumerate(pieces):
        for face in piece.shapes:
            joint = int(piece.faces.joints[face])
            if piece.faces.kinds[face] != FaceKind.DOMAIN and joint >= 0:
                by_joint[joint].append((position, face))
    return by_joint


def _pairs_on_joint(
    pieces: Sequence[Piece], faces: list[tuple[int, int]], tolerance: float
) -> list[tuple[int, int, int, int]]:
    """The (piece a, face a, piece b, face b) of one joint whose faces are coincident and opposite
    and whose polygons' bounding boxes meet."""
    normals = np.array([pieces[p].faces.normals[f] for p, f in faces])
    offsets = np.array([pieces[p].faces.offsets[f] for p, f in faces])
    lows = np.array([pieces[p].shapes[f].min(axis=0) for p, f in faces]) - tolerance
    highs = np.array([pieces[p].shapes[f].max(axis=0) for p, f in faces]) + tolerance
    positive = normals @ normals[0] > 0.0
    plus, minus = np.flatnonzero(positive), np.flatnonzero(~positive)
    if not len(plus) or not len(minus):
        return []
    opposite = normals[plus] @ normals[minus].T < -_OPPOSITE
    coincident = np.abs(offsets[plus][:, None] + offsets[minus][None, :]) <= tolerance
    boxes = np.all(
        (lows[plus][:, None, :] <= highs[minus][None, :, :])
        & (lows[minus][None, :, :] <= highs[plus][:, None, :]),
        axis=2,
    )
    rows, columns = np.nonzero(opposite & coincident & boxes)
    return [(*faces[plus[i]], *faces[minus[j]]) for i, j in zip(rows, columns, strict=True)]


def find_contacts(
    pieces: Sequence[Piece], tolerance: float
) -> tuple[list[Contact], dict[tuple[int, int], FaceCover]]:
    """Every contact (one per side: a's face touching b and b's touching a) and, for every face of
    positive measure, keyed by (piece id, face), its area and its free area."""
    contacts: list[Contact] = []
    covered: dict[tuple[int, int], float] = defaultdict(float)
    for faces in _joint_faces(pieces).values():
        for pa, fa, pb, fb in _pairs_on_joint(pieces, faces, tolerance):
            a, b = pieces[pa], pieces[pb]
            area = _overlap(a, fa, b, fb)
            measure = min(shape_measure(a.shapes[fa]), shape_measure(b.shapes[fb]))
            if area <= _threshold(measure, a.dimension, tolerance):
                continue
            covered[(a.id, fa)] += area
            covered[(b.id, fb)] += area
            if a.body != b.body:
                contacts.append(Contact(a.id, fa, b.id, area))
                contacts.append(Contact(b.id, fb, a.id, area))
    cover: dict[tuple[int, int], FaceCover] = {}
    for piece in pieces:
        for face, shape in piece.shapes.items():
            measure = shape_measure(shape)
            if piece.faces.kinds[face] == FaceKind.DOMAIN and int(piece.faces.joints[face]) < 0:
                free = measure if face in piece.free else 0.0
                if face not in piece.free:
                    contacts.append(Contact(piece.id, face, None, measure))
            else:
                free = measure - covered.get((piece.id, face), 0.0)
                if free <= _threshold(measure, piece.dimension, tolerance):
                    free = 0.0
            cover[(piece.id, face)] = FaceCover(measure, free)
    contacts.sort(key=lambda c: (c.piece, c.face, -1 if c.neighbour is None else c.neighbour))
    return contacts, cover
