"""The compiled half of ``polytopes``: clipping, merging, fanning and face loops, per block.

See ``polytopes`` for the method. Every function here is compiled by Numba once per machine and
cached beside this module (``cache=True``); they live in one module because Numba's cache does
not notice a change in another module's function it calls. ``polytopes`` loads them at import.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["CLASSIFY", "OK", "REFERENCE", "polytope_batch"]

OK = 0
REFERENCE = 1
"""Status of a block the compiled path leaves to Qhull (``vertices.block_geometry``)."""

CLASSIFY = 64 * 2.0**-52
"""A corner within this many units of the last place of the polytope's largest coordinate (in
the block's own frame, centred on its interior point) of a cutting plane lies on it: rounding,
not a cut. Relative to the block, so that a sliver a millionth of the domain thick keeps its
volume to the digits Qhull's does."""

_FLAT = 1e-9
"""A block whose merged vertices keep less than this fraction of its volume is left to Qhull,
which decides whether it is flat at the tolerance."""

_BOX = 4.0
"""The starting box's half-size, in domain diagonals (a block never reaches beyond one)."""


@njit(cache=True, nogil=True)
def _solve3(normals, offsets, i, j, k, out):
    """``out`` = the point on planes i, j, k (Cramer); False if they are nearly dependent."""
    a0, a1, a2 = normals[i, 0], normals[i, 1], normals[i, 2]
    b0, b1, b2 = normals[j, 0], normals[j, 1], normals[j, 2]
    c0, c1, c2 = normals[k, 0], normals[k, 1], normals[k, 2]
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    if abs(det) < 1e-12:
        return False
    da, db, dc = offsets[i], offsets[j], offsets[k]
    out[0] = (da * (b1 * c2 - b2 * c1) - a1 * (db * c2 - b2 * dc) + a2 * (db * c1 - b1 * dc)) / det
    out[1] = (a0 * (db * c2 - b2 * dc) - da * (b0 * c2 - b2 * c0) + a2 * (b0 * dc - db * c0)) / det
    out[2] = (a0 * (b1 * dc - db * c1) - a1 * (b0 * dc - db * c0) + da * (b0 * c1 - b1 * c0)) / det
    return True


@njit(cache=True, nogil=True)
def _solve2(normals, offsets, i, j, out):
    """``out`` = the point on lines i and j; False if they are nearly parallel."""
    det = normals[i, 0] * normals[j, 1] - normals[i, 1] * normals[j, 0]
    if abs(det) < 1e-12:
        return False
    out[0] = (offsets[i] * normals[j, 1] - normals[i, 1] * offsets[j]) / det
    out[1] = (normals[i, 0] * offsets[j] - offsets[i] * normals[j, 0]) / det
    return True


@njit(cache=True, nogil=True)
def _residual(normals, offsets, planes, count, point):
    worst = 0.0
    for m in range(count):
        p = planes[m]
        value = -offsets[p]
        for k in range(point.shape[0]):
            value += normals[p, k] * point[k]
        worst = max(worst, abs(value))
    return worst


@njit(cache=True, nogil=True)
def _plane_basis(normal, basis):
    """``vertices._plane_basis``, the same arithmetic, into ``basis``: rows spanning ``normal . x = 0``."""
    dim = normal.shape[0]
    k = 0
    for m in range(1, dim):
        if abs(normal[m]) > abs(normal[k]):
            k = m
    sigma = -1.0 if normal[k] > 0.0 else 1.0
    ww = 0.0
    for m in range(dim):
        w = normal[m] - (sigma if m == k else 0.0)
        ww += w * w
    row = 0
    for r in range(dim):
        if r == k:
            continue
        wr = normal[r]
        for c in range(dim):
            wc = normal[c] - (sigma if c == k else 0.0)
            basis[row, c] = (1.0 if r == c else 0.0) - 2.0 * (wr * wc) / ww
        row += 1
    if sigma * (-1.0) ** k > 0.0:
        for c in range(dim):
            basis[0, c] = -basis[0, c]


@njit(cache=True, nogil=True)
def _angular_order(xs, ys, count, angles, order):
    """``vertices._angular_order`` into ``order``: indices sorted counter-clockwise about the
    points' mean, ties in index order (a stable sort: insertion, the lists are short)."""
    mx, my = 0.0, 0.0
    for m in range(count):
        mx += xs[m]
        my += ys[m]
    mx /= count
    my /= count
    for m in range(count):
        angle = np.arctan2(ys[m] - my, xs[m] - mx)
        j = m
        while j > 0 and angles[j - 1] > angle:
            angles[j] = angles[j - 1]
            order[j] = order[j - 1]
            j -= 1
        angles[j] = angle
        order[j] = m


@njit(cache=True, nogil=True)
def _box(point, half, dim, vx, planes_n, planes_d, face_plane, face_lo, face_len, buf, base):
    """The starting box about ``point``: its corners, and its faces as loops (planes ``base..``)."""
    corners = 1 << dim
    for v in range(corners):
        for k in range(dim):
            vx[v, k] = point[k] + (half if (v >> k) & 1 else -half)
    for k in range(dim):
        for side in range(2):
            row = base + 2 * k + side
            for c in range(dim):
                planes_n[row, c] = 0.0
            planes_n[row, k] = 1.0 if side == 0 else -1.0
            planes_d[row] = point[k] + half if side == 0 else -(point[k] - half)
    if dim == 3:
        loops = np.array([[1, 3, 7, 5], [0, 4, 6, 2], [2, 6, 7, 3], [0, 1, 5, 4], [4, 5, 7, 6], [0, 2, 3, 1]])
        for f in range(6):
            face_plane[f] = base + f
            face_lo[f] = 4 * f
            face_len[f] = 4
            for m in range(4):
                buf[4 * f + m] = loops[f, m]
        return corners, 6, 24
    # 2-D: one loop, counter-clockwise; face_plane[m] is the line of the edge leaving vertex m
    order = np.array([0, 1, 3, 2])
    lines = np.array([base + 3, base + 0, base + 2, base + 1])  # bottom (-y), right (+x), top (+y), left (-x)
    for m in range(4):
        buf[m] = order[m]
        face_plane[m] = lines[m]
    return corners, 1, 4


@njit(cache=True, nogil=True)
def _clip3(vx, nv, cap_v, planes_n, planes_d, p, eps, face_plane, face_lo, face_len, nf, buf, nb,
           new_plane, new_lo, new_len, new_buf, dist, side, mark, cache, point, planes, basis, ids, xs,
           ys, angles, order):  # fmt: skip
    """Cut the polytope by plane ``p`` (keep ``n . x <= d``); the new faces go to ``new_*``.
    Returns (vertex count, face count, loop-buffer length, code): code 0 cut or untouched,
    1 nothing left, 2 a buffer is full."""
    any_out, any_in = False, False
    for v in range(nv):
        value = -planes_d[p]
        for k in range(3):
            value += planes_n[p, k] * vx[v, k]
        dist[v] = value
        side[v] = 1 if value > eps else (-1 if value < -eps else 0)
        mark[v] = False
    for f in range(nf):
        for m in range(face_len[f]):
            v = buf[face_lo[f] + m]
            if side[v] > 0:
                any_out = True
            elif side[v] < 0:
                any_in = True
    if not any_out:
        return nv, nf, nb, -1
    if not any_in:
        return nv, nf, nb, 1
    cached = 0
    out_f, out_b = 0, 0
    for f in range(nf):
        lo, length = face_lo[f], face_len[f]
        start = out_b
        for m in range(length):
            a = buf[lo + m]
            b = buf[lo + (m + 1) % length]
            if side[a] <= 0:
                if out_b >= new_buf.shape[0]:
                    return nv, nf, nb, 2
                new_buf[out_b] = a
                out_b += 1
                if side[a] == 0:
                    mark[a] = True
            if (side[a] < 0 and side[b] > 0) or (side[a] > 0 and side[b] < 0):
                lo_v, hi_v = min(a, b), max(a, b)
                found = -1
                for c in range(cached):
                    if cache[c, 0] == lo_v and cache[c, 1] == hi_v:
                        found = c
                        break
                if found >= 0:
                    vid = cache[found, 2]
                    planes[0], planes[1], planes[2] = cache[found, 3], face_plane[f], p
                    if _solve3(planes_n, planes_d, planes[0], planes[1], planes[2], point):
                        if _residual(planes_n, planes_d, planes, 3, point) < _residual(
                            planes_n, planes_d, planes, 3, vx[vid]
                        ):
                            for k in range(3):
                                vx[vid, k] = point[k]
                else:
                    if nv >= cap_v or cached >= cache.shape[0]:
                        return nv, nf, nb, 2
                    vid = nv
                    nv += 1
                    t = dist[a] / (dist[a] - dist[b])
                    for k in range(3):
                        vx[vid, k] = vx[a, k] + t * (vx[b, k] - vx[a, k])
                    mark[vid] = True
                    side[vid] = 0
                    cache[cached, 0], cache[cached, 1] = lo_v, hi_v
                    cache[cached, 2], cache[cached, 3] = vid, face_plane[f]
                    cached += 1
                if out_b >= new_buf.shape[0]:
                    return nv, nf, nb, 2
                new_buf[out_b] = vid
                out_b += 1
        if out_b - start >= 3:
            new_plane[out_f], new_lo[out_f], new_len[out_f] = face_plane[f], start, out_b - start
            out_f += 1
        else:
            out_b = start
    # the cut's own face: the vertices on the plane, by angle seen from the tip of its normal
    count = 0
    for v in range(nv):
        if mark[v]:
            count += 1
    if count >= 3:
        if out_b + count > new_buf.shape[0] or out_f >= new_plane.shape[0]:
            return nv, nf, nb, 2
        _plane_basis(planes_n[p], basis)
        c = 0
        for v in range(nv):
            if mark[v]:
                ids[c] = v
                xs[c] = basis[0, 0] * vx[v, 0] + basis[0, 1] * vx[v, 1] + basis[0, 2] * vx[v, 2]
                ys[c] = basis[1, 0] * vx[v, 0] + basis[1, 1] * vx[v, 1] + basis[1, 2] * vx[v, 2]
                c += 1
        _angular_order(xs, ys, count, angles, order)
        new_plane[out_f], new_lo[out_f], new_len[out_f] = p, out_b, count
        out_f += 1
        for m in range(count):
            new_buf[out_b] = ids[order[m]]
            out_b += 1
    return nv, out_f, out_b, 0


@njit(cache=True, nogil=True)
def _clip2(
    vx, nv, cap_v, planes_n, planes_d, p, eps, edge_line, buf, nb, new_line, new_buf, dist, side, point
):
    """Cut the polygon (one loop ``buf``, ``edge_line[m]`` the line from vertex m to the next) by
    line ``p``; returns (vertex count, loop length, code) as ``_clip3``."""
    any_out, any_in = False, False
    for m in range(nb):
        v = buf[m]
        value = -planes_d[p] + planes_n[p, 0] * vx[v, 0] + planes_n[p, 1] * vx[v, 1]
        dist[v] = value
        side[v] = 1 if value > eps else (-1 if value < -eps else 0)
        any_out |= side[v] > 0
        any_in |= side[v] < 0
    if not any_out:
        return nv, nb, -1
    if not any_in:
        return nv, nb, 1
    out = 0
    for m in range(nb):
        a, b, line = buf[m], buf[(m + 1) % nb], edge_line[m]
        if out + 2 > new_buf.shape[0]:
            return nv, nb, 2
        if side[a] <= 0:
            new_buf[out] = a
            new_line[out] = p if (side[a] == 0 and side[b] > 0) else line
            out += 1
        if (side[a] < 0 and side[b] > 0) or (side[a] > 0 and side[b] < 0):
            if nv >= cap_v:
                return nv, nb, 2
            vid = nv
            nv += 1
            if not _solve2(planes_n, planes_d, line, p, point):
                t = dist[a] / (dist[a] - dist[b])
                point[0] = vx[a, 0] + t * (vx[b, 0] - vx[a, 0])
                point[1] = vx[a, 1] + t * (vx[b, 1] - vx[a, 1])
            vx[vid, 0], vx[vid, 1] = point[0], point[1]
            new_buf[out] = vid
            new_line[out] = p if side[a] < 0 else line
            out += 1
    return nv, out, 0


@njit(cache=True, nogil=True)
def _compact(vx, nv, buf, nb, remap):
    """Drop the vertices no loop uses any more (a cut's dead corners), keeping the others' order,
    so that later cuts measure only the live ones; returns the vertex count."""
    for v in range(nv):
        remap[v] = -1
    for m in range(nb):
        remap[buf[m]] = 0
    live = 0
    for v in range(nv):
        if remap[v] == 0:
            remap[v] = live
            for k in range(vx.shape[1]):
                vx[live, k] = vx[v, k]
            live += 1
    for m in range(nb):
        buf[m] = remap[buf[m]]
    return live


@njit(cache=True, nogil=True)
def _merge(corners, count, tol, cluster, parent, label):
    """``vertices._merge_close``: clusters chained by distances <= tol, numbered by first member;
    returns the cluster count, ``cluster[i]`` each corner's."""
    dim = corners.shape[1]
    for i in range(count):
        parent[i] = i
        label[i] = -1
    for i in range(count):
        for j in range(i + 1, count):
            gap = 0.0
            for k in range(dim):
                gap += (corners[i, k] - corners[j, k]) ** 2
            if np.sqrt(gap) <= tol:
                ri, rj = i, j
                while parent[ri] != ri:
                    ri = parent[ri]
                while parent[rj] != rj:
                    rj = parent[rj]
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
    clusters = 0
    for i in range(count):
        root = i
        while parent[root] != root:
            root = parent[root]
        if label[root] < 0:
            label[root] = clusters
            clusters += 1
        cluster[i] = label[root]
    return clusters


@njit(cache=True, nogil=True)
def _fan(points, loops_lo, loops_len, buf, nloops, dim, apex, centroid):
    """Volume (area in 2-D) of the loops fanned from ``apex``; ``centroid`` gets its centre."""
    total = 0.0
    for k in range(dim):
        centroid[k] = 0.0
    for f in range(nloops):
        lo, length = loops_lo[f], loops_len[f]
        first = buf[lo]
        stop = length - 1 if dim == 3 else length
        for m in range(1 if dim == 3 else 0, stop):
            if dim == 3:
                u, v = buf[lo + m], buf[lo + m + 1]
                a0, a1, a2 = (
                    points[first, 0] - apex[0],
                    points[first, 1] - apex[1],
                    points[first, 2] - apex[2],
                )
                b0, b1, b2 = points[u, 0] - apex[0], points[u, 1] - apex[1], points[u, 2] - apex[2]
                c0, c1, c2 = points[v, 0] - apex[0], points[v, 1] - apex[1], points[v, 2] - apex[2]
                size = (a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)) / 6.0
                for k in range(3):
                    centroid[k] += size * (apex[k] + points[first, k] + points[u, k] + points[v, k]) / 4.0
            else:
                u, v = buf[lo + m], buf[lo + (m + 1) % length]
                size = (
                    (points[u, 0] - apex[0]) * (points[v, 1] - apex[1])
                    - (points[u, 1] - apex[1]) * (points[v, 0] - apex[0])
                ) / 2.0
                for k in range(2):
                    centroid[k] += size * (apex[k] + points[u, k] + points[v, k]) / 3.0
            total += size
    if total > 0.0:
        for k in range(dim):
            centroid[k] /= total
    return total


@njit(cache=True, nogil=True)
def _face_loops(vertices, count, normals, offsets, lo, n, tol, min_measure, out_face, out_lo, out_len,
                out_buf, nl, nb, on, basis, xs, ys, angles, order):  # fmt: skip
    """``block_geometry``'s face loops of the merged ``vertices``; returns (loops, buffer) used,
    or (-1, -1) when the output is full."""
    dim = vertices.shape[1]
    for i in range(n):
        face = lo + i
        found = 0
        for v in range(count):
            value = -offsets[face]
            for k in range(dim):
                value += vertices[v, k] * normals[face, k]
            if abs(value) <= tol:
                on[found] = v
                found += 1
        if found < dim:
            continue
        _plane_basis(normals[face], basis)
        if dim == 2:
            first, last = 0, 0
            low, high = np.inf, -np.inf
            for m in range(found):
                x = basis[0, 0] * vertices[on[m], 0] + basis[0, 1] * vertices[on[m], 1]
                if x < low:
                    low, first = x, m
                if x > high:
                    high, last = x, m
            if not high - low > min_measure:
                continue
            if nl >= out_face.shape[0] or nb + 2 > out_buf.shape[0]:
                return -1, -1
            out_face[nl], out_lo[nl], out_len[nl] = i, nb, 2
            out_buf[nb], out_buf[nb + 1] = on[first], on[last]
            nl += 1
            nb += 2
            continue
        for m in range(found):
            v = on[m]
            xs[m] = basis[0, 0] * vertices[v, 0] + basis[0, 1] * vertices[v, 1] + basis[0, 2] * vertices[v, 2]
            ys[m] = basis[1, 0] * vertices[v, 0] + basis[1, 1] * vertices[v, 1] + basis[1, 2] * vertices[v, 2]
        _angular_order(xs, ys, found, angles, order)
        area = 0.0
        for m in range(found):
            a, b = order[m], order[(m + 1) % found]
            area += xs[a] * ys[b] - xs[b] * ys[a]
        if not 0.5 * area > min_measure:
            continue
        if nl >= out_face.shape[0] or nb + found > out_buf.shape[0]:
            return -1, -1
        out_face[nl], out_lo[nl], out_len[nl] = i, nb, found
        for m in range(found):
            out_buf[nb + m] = on[order[m]]
        nl += 1
        nb += found
    return nl, nb


@njit(cache=True, nogil=True)
def polytope_batch(normals, offsets, starts, counts, points, tols, length, first, status, vertex_start,
                   vertex_count, vertices, loop_start, loop_count, loop_face, loop_lo, loop_len, loop_buf,
                   polygon, volume, centroid, used):  # fmt: skip
    """The geometry of blocks ``first ..`` (see the module docstring), written into the output
    arrays from ``used = [vertices, loops, loop buffer]``; returns the first block it had no room
    for (``len(starts)`` when all are done), ``used`` updated."""
    dim = normals.shape[1]
    blocks = starts.shape[0]
    most = 0
    for b in range(blocks):
        most = max(most, counts[b])
    cap_f = most + 2 * dim + 2
    cap_v = 8 * cap_f + 16
    cap_b = 12 * cap_f + 48
    planes_n = np.empty((cap_f, dim))
    planes_d = np.empty(cap_f)
    vx = np.empty((cap_v, dim))
    face_plane, face_lo, face_len = (
        np.empty(cap_v, np.int64),
        np.empty(cap_f, np.int64),
        np.empty(cap_f, np.int64),
    )
    new_plane, new_lo, new_len = (
        np.empty(cap_v, np.int64),
        np.empty(cap_f, np.int64),
        np.empty(cap_f, np.int64),
    )
    buf, new_buf = np.empty(cap_b, np.int64), np.empty(cap_b, np.int64)
    dist, side = np.empty(cap_v), np.empty(cap_v, np.int8)
    mark = np.empty(cap_v, np.bool_)
    cache = np.empty((cap_v, 4), np.int64)
    point = np.empty(dim)
    remap = np.empty(cap_v, np.int64)
    cluster = np.empty(cap_v, np.int64)
    apex = np.empty(dim)
    centre = np.empty(dim)
    planes3 = np.empty(3, np.int64)
    basis = np.empty((dim - 1, dim))
    ids, order, on = np.empty(cap_v, np.int64), np.empty(cap_v, np.int64), np.empty(cap_v, np.int64)
    xs, ys, angles = np.empty(cap_v), np.empty(cap_v), np.empty(cap_v)
    parent, label = np.empty(cap_v, np.int64), np.empty(cap_v, np.int64)
    merged, members = np.empty((cap_v, dim)), np.empty(cap_v)
    zero = np.zeros(dim)
    for b in range(first, blocks):
        lo, n = starts[b], counts[b]
        if used[0] + cap_v > vertices.shape[0] or used[1] + n > loop_face.shape[0]:
            return b
        status[b] = REFERENCE
        vertex_start[b], vertex_count[b], loop_start[b], loop_count[b] = used[0], 0, used[1], 0
        volume[b] = np.nan
        for k in range(dim):
            centroid[b, k] = np.nan
        if not tols[b] > 0.0:  # asked to leave it to Qhull
            continue
        inside = True
        for i in range(n):
            slack = offsets[lo + i]
            for k in range(dim):
                planes_n[i, k] = normals[lo + i, k]
                slack -= normals[lo + i, k] * points[b, k]
            planes_d[i] = slack  # the block's own frame: its interior point at the origin
            inside &= slack > 0.0
        if not inside:
            continue
        nv, nf, nb = _box(
            zero, _BOX * length, dim, vx, planes_n, planes_d, face_plane, face_lo, face_len, buf, n
        )
        if dim == 2:
            nb = 4
        code = 0
        for p in range(n):
            scale = 0.0
            for m in range(nb):
                for k in range(dim):
                    scale = max(scale, abs(vx[buf[m], k]))
            eps = CLASSIFY * scale
            if dim == 3:
                nv, nf2, nb2, code = _clip3(vx, nv, cap_v, planes_n, planes_d, p, eps, face_plane,
                                            face_lo, face_len, nf, buf, nb, new_plane, new_lo, new_len,
                                            new_buf, dist, side, mark, cache, point, planes3, basis, ids,
                                            xs, ys, angles, order)  # fmt: skip
                if code == 0:
                    nf, nb = nf2, nb2
                    face_plane, new_plane = new_plane, face_plane
                    face_lo, new_lo = new_lo, face_lo
                    face_len, new_len = new_len, face_len
                    buf, new_buf = new_buf, buf
                    nv = _compact(vx, nv, buf, nb, remap)
            else:
                nv, nb2, code = _clip2(vx, nv, cap_v, planes_n, planes_d, p, eps, face_plane, buf, nb,
                                       new_plane, new_buf, dist, side, point)  # fmt: skip
                if code == 0:
                    nb = nb2
                    face_plane, new_plane = new_plane, face_plane
                    buf, new_buf = new_buf, buf
                    nv = _compact(vx, nv, buf, nb, remap)
            if code > 0:
                break
        if code > 0:
            continue
        if dim == 2:
            nf, face_lo[0], face_len[0] = 1, 0, nb
        bounded = True
        for f in range(nf):
            if dim == 3 and face_plane[f] >= n:
                bounded = False
        if dim == 2:
            for m in range(nb):
                bounded &= face_plane[m] < n
        if not bounded:
            continue
        # the corners, numbered in the order the loops first meet them
        for v in range(nv):
            remap[v] = -1
        corners = 0
        for f in range(nf):
            for m in range(face_len[f]):
                v = buf[face_lo[f] + m]
                if remap[v] < 0:
                    remap[v] = corners
                    corners += 1
        here = vertices[used[0] : used[0] + corners]
        for v in range(nv):
            if remap[v] >= 0:
                for k in range(dim):
                    here[remap[v], k] = vx[v, k]
        for m in range(nb):
            buf[m] = remap[buf[m]]
        for k in range(dim):
            apex[k] = 0.0
            for v in range(corners):
                apex[k] += here[v, k]
            apex[k] /= corners
        size = _fan(here, face_lo, face_len, buf, nf, dim, apex, centre)
        if not size > 0.0:
            continue
        for k in range(dim):  # back to the domain's frame, where tolerances and faces are decided
            centre[k] += points[b, k]
            for v in range(corners):
                here[v, k] += points[b, k]
        clusters = _merge(here, corners, tols[b], cluster, parent, label)
        if clusters < corners:
            if clusters <= dim:
                continue
            merged[:clusters] = 0.0
            members[:clusters] = 0.0
            for v in range(corners):
                members[cluster[v]] += 1.0
                for k in range(dim):
                    merged[cluster[v], k] += here[v, k]
            for c in range(clusters):
                for k in range(dim):
                    merged[c, k] /= members[c]
            for m in range(nb):
                buf[m] = cluster[buf[m]]
            for k in range(dim):
                apex[k] = 0.0
                for c in range(clusters):
                    apex[k] += merged[c, k]
                apex[k] /= clusters
            flat = _fan(merged, face_lo, face_len, buf, nf, dim, apex, point)
            if not flat > _FLAT * size:
                continue
            here[:clusters] = merged[:clusters]
        diameter = 0.0
        for k in range(dim):
            low, high = np.inf, -np.inf
            for v in range(clusters):
                low, high = min(low, here[v, k]), max(high, here[v, k])
            diameter += (high - low) ** 2
        diameter = np.sqrt(diameter)
        min_measure = tols[b] * diameter ** (dim - 2)
        loops, filled = _face_loops(here, clusters, normals, offsets, lo, n, tols[b], min_measure,
                                    loop_face, loop_lo, loop_len, loop_buf, used[1], used[2], on, basis,
                                    xs, ys, angles, order)  # fmt: skip
        if loops < 0:
            return b
        if dim == 2:
            for m in range(clusters):
                xs[m], ys[m] = here[m, 0], here[m, 1]
            _angular_order(xs, ys, clusters, angles, order)
            for m in range(clusters):
                polygon[used[0] + m] = order[m]
        status[b] = OK
        vertex_count[b], loop_count[b] = clusters, loops - used[1]
        volume[b] = size
        for k in range(dim):
            centroid[b, k] = centre[k]
        used[0] += clusters
        used[1] = loops
        used[2] = filled
    return blocks
