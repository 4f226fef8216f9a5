"""Connected components on grids: periodic seams, labels per class, holes.

Grids are 2-D arrays indexed [i, j] with axis 0 the first coordinate and axis 1 the second.
A periodic axis is sampled without its end point (the last sample is one step before the
first, modulo the period), so samples 0 and n-1 are neighbours across the seam.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

FOUR = ndimage.generate_binary_structure(2, 1)
EIGHT = ndimage.generate_binary_structure(2, 2)


class _UnionFind:
    def __init__(self, n: int):
        self.parent = np.arange(n)

    def find(self, a: int) -> int:
        p = self.parent
        while p[a] != a:
            p[a] = p[p[a]]
            a = p[a]
        return a

    def union(self, a: int, b: int) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)


def label_classes(classes: np.ndarray, periodic: tuple[bool, bool] = (False, False),
                  connectivity: int = 4) -> tuple[np.ndarray, int]:
    """Connected components of each class separately.

    classes: int array (n0, n1); negative entries are background (not labelled). Two cells
    are connected when they are neighbours (4- or 8-connectivity, across a periodic seam too)
    and have the same class. Returns (labels (n0, n1) with 0 on background and 1..N sorted by
    decreasing size, N)."""
    structure = FOUR if connectivity == 4 else EIGHT
    labels = np.zeros(classes.shape, dtype=np.int64)
    offset = 0
    for c in np.unique(classes[classes >= 0]):
        lab, n = ndimage.label(classes == c, structure=structure)
        labels[lab > 0] = lab[lab > 0] + offset
        offset += n
    if offset == 0:
        return labels, 0
    uf = _UnionFind(offset + 1)
    for axis, per in enumerate(periodic):
        if not per:
            continue
        first = np.take(labels, 0, axis=axis)
        last = np.take(labels, -1, axis=axis)
        pairs = [(first, last)]
        if connectivity == 8:
            pairs += [(first[1:], last[:-1]), (first[:-1], last[1:])]
        cf = np.take(classes, 0, axis=axis)
        cl = np.take(classes, -1, axis=axis)
        cpairs = [(cf, cl)] + ([(cf[1:], cl[:-1]), (cf[:-1], cl[1:])] if connectivity == 8 else [])
        for (a, b), (ca, cb) in zip(pairs, cpairs):
            ok = (a > 0) & (b > 0) & (ca == cb)
            for u, v in set(zip(a[ok].tolist(), b[ok].tolist())):
                uf.union(u, v)
    roots = np.array([uf.find(k) for k in range(offset + 1)])
    merged = roots[labels]
    ids, sizes = np.unique(merged[merged > 0], return_counts=True)
    order = ids[np.argsort(-sizes, kind="stable")]
    remap = np.zeros(offset + 1, dtype=np.int64)
    remap[order] = np.arange(1, len(order) + 1)
    return remap[merged], len(order)


def regions_and_holes(mask: np.ndarray) -> tuple[np.ndarray, int, np.ndarray, dict[int, int]]:
    """Connected regions of `mask` (8-connectivity) and the holes in them.

    A hole is a 4-connected component of ~mask that does not touch the grid's border (the
    complementary connectivities make the two labellings consistent). Returns (region labels,
    number of regions, hole labels, {region id: number of holes}); each hole is assigned to
    the region its border cells belong to."""
    regions, n = label_classes(np.where(mask, 0, -1), connectivity=8)
    holes_raw, nh = ndimage.label(~mask, structure=FOUR)
    border = np.unique(np.concatenate([holes_raw[0], holes_raw[-1], holes_raw[:, 0], holes_raw[:, -1]]))
    hole_ids = [h for h in range(1, nh + 1) if h not in set(border.tolist())]
    holes = np.zeros_like(holes_raw)
    per_region = {k: 0 for k in range(1, n + 1)}
    for new, h in enumerate(hole_ids, start=1):
        cells = holes_raw == h
        holes[cells] = new
        ring = ndimage.binary_dilation(cells, structure=EIGHT) & mask
        owners = np.unique(regions[ring])
        for o in owners[owners > 0][:1]:
            per_region[int(o)] += 1
    return regions, n, holes, per_region
