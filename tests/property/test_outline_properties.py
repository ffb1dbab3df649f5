"""The outline checks against a plain all-pairs segment test (hypothesis).

``polygon.self_intersection`` tests only edges whose bounding boxes overlap (a sweep over the
edges sorted by x) in vectorised blocks; here every pair of non-adjacent edges is tested
one by one with exact orientation signs, on random polygons that often cross themselves,
touch, or have collinear overlapping edges (integer vertices on a small grid).
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pushplan.polygon import self_intersection


def _orient(a, b, c) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _on_segment(a, b, c) -> bool:
    return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1],
                                                                                    b[1])


def _touch(a, b, c, d) -> bool:
    """Segments ab and cd share a point (the textbook orientation test)."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 != o2 and o3 != o4:
        return True
    return ((o1 == 0 and _on_segment(a, b, c)) or (o2 == 0 and _on_segment(a, b, d)) or
            (o3 == 0 and _on_segment(c, d, a)) or (o4 == 0 and _on_segment(c, d, b)))


def _all_pairs(p: list[tuple[int, int]]) -> tuple[int, int] | None:
    n = len(p)
    for i in range(n):
        for j in range(i + 1, n):
            if (i + 1) % n == j or (j + 1) % n == i:
                continue
            if _touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]):
                return i, j
    return None


@settings(max_examples=1000, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=12),
       st.integers(1, 64))
def test_self_intersection_equals_all_pairs(points, chunk):
    # Consecutive repeats are refused before this test runs in check_outline; drop them.
    p = [q for k, q in enumerate(points) if q != points[k - 1]] if len(set(points)) > 1 else []
    if len(p) < 3:
        return
    ours = self_intersection(np.asarray(p, dtype=float), chunk=chunk)
    assert ours == _all_pairs(p)
