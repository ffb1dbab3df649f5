"""A real part: a simple polygon outline, its centre of mass and its convex corners.

Frames: the body frame B is the frame the outline is given in (a part file's own
coordinates). Each convex vertex of the outline is a candidate pushed corner with its own part
frame P (Balorda & Bajd 1994, §II, Fig. 2): origin at the vertex C, x_P along the facet that
the right finger M touches, y_P into the part, and the facet that the left finger N touches
leaving C at the angle α from x_P. With the outline counter-clockwise, the M facet runs from
vertex i to vertex i+1 and the N facet from vertex i to vertex i−1.

Round fingers (derivation in ``docs/planning.md``): a finger of radius r that touches a
straight facet has its centre on the facet moved outwards by r. The two offset facets meet at
the effective vertex C' = C + r (−cot(α/2), −1) (in P), so the corner a point finger at the
finger's centre sees has the same α and the centre of mass

    (η', ξ') = (η_T + r cot(α/2), ξ_T + r)

in the effective frame P' (origin C', axes of P). r = 0 gives the paper's point fingers.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .corner import Corner, inside_wedge
from .errors import InputError
from .geometry import (
    FloatArray,
    Pose,
    check_coordinates,
    check_finite,
    check_point,
    cross2,
    rotate,
)
from .polygon import (
    centroid,
    convex_hull,
    hull_width,
    outline_distance,
    point_in_polygon,
    self_intersection,
    signed_area,
)

__all__ = ["Part", "PartCorner", "MassElement", "effective_offset", "MAX_VERTICES", "MASS_UNITS"]

#: The most vertices a part's outline may have in a file (simplify a finer CAD outline).
MAX_VERTICES = 10_000

#: The units :attr:`Part.mass` may be given in, and each one in kilograms.
MASS_UNITS = {"kg": 1.0, "g": 1e-3}

#: Relative tolerance (to the outline's size) for collinear vertices and boundary tests.
_REL_TOL = 1e-9


def check_outline(outline: Any, *, field: str = "outline",
                  ) -> tuple[FloatArray, tuple[int, ...]]:
    """Validate a polygon outline; return it counter-clockwise and each vertex's source index.

    Consecutive repeated vertices are an error, a last vertex repeating the first included
    (the outline closes by itself); vertices on a straight line between their neighbours
    (interior angle 180°) are dropped, since they are no corner and would split a facet. The
    polygon must be simple (no edge touches or crosses a non-adjacent edge).
    """
    try:
        p = np.asarray(outline, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field, outline, "a list of [x, y] vertices") from None
    if p.ndim != 2 or p.shape[1] != 2:
        raise InputError(field, outline, "a list of [x, y] vertices")
    if not np.all(np.isfinite(p)):
        raise InputError(field, outline, "finite vertex coordinates")
    check_coordinates(field, p)
    if len(p) < 3:
        raise InputError(field, len(p), "a polygon with at least 3 vertices")
    size = float(np.max(np.ptp(p, axis=0)))
    if size <= 0:
        raise InputError(field, outline, "a polygon with a non-zero area")
    if np.hypot(*(p[-1] - p[0])) <= _REL_TOL * size:
        # The outline closes by itself: a last vertex repeating the first is a repeated
        # vertex like any other (docs/parts.md), named by its own index.
        raise InputError(f"{field}[{len(p) - 1}]", p[-1].tolist(),
                         "a vertex different from vertex 0 (the outline closes by itself: "
                         "leave out the repeated first vertex)")
    centred = p - p.mean(axis=0)
    if np.linalg.svd(centred, compute_uv=False)[-1] <= _REL_TOL * size:
        raise InputError(field, outline, "a polygon with a non-zero area (the vertices lie on "
                         "one line)")
    idx = list(range(len(p)))
    step = np.roll(p, -1, axis=0) - p
    rep = np.hypot(step[:, 0], step[:, 1]) <= _REL_TOL * size
    if np.any(rep):
        i = int(np.argmax(rep))
        raise InputError(f"{field}[{(i + 1) % len(p)}]", p[(i + 1) % len(p)].tolist(),
                         f"a vertex different from the previous one, vertex {i}")
    # Drop collinear (straight) vertices.
    changed = True
    while changed and len(p) >= 3:
        changed = False
        prev = np.roll(p, 1, axis=0)
        nxt = np.roll(p, -1, axis=0)
        e1, e2 = p - prev, nxt - p
        cr = cross2(e1, e2)
        dot = np.sum(e1 * e2, axis=1)
        lens = np.hypot(e1[:, 0], e1[:, 1]) * np.hypot(e2[:, 0], e2[:, 1])
        flat = np.abs(cr) <= _REL_TOL * lens
        if np.any(flat & (dot < 0)):
            k = int(np.argmax(flat & (dot < 0)))
            raise InputError(f"{field}[{idx[k]}]", p[k].tolist(),
                             "a vertex where the outline does not fold back on itself")
        straight = flat & (dot > 0)
        if np.any(straight):
            # Dropping a straight vertex leaves its neighbours' edge directions unchanged,
            # so all of them go at once.
            p = p[~straight]
            idx = [k for k, s in zip(idx, straight, strict=True) if not s]
            changed = True
    if len(p) < 3:
        raise InputError(field, outline, "a polygon with a non-zero area")
    hit = self_intersection(p)
    if hit is not None:
        i, j = (idx[hit[0]], idx[hit[1]])
        raise InputError(field, f"edges {i}-{idx[(hit[0] + 1) % len(p)]} and "
                         f"{j}-{idx[(hit[1] + 1) % len(p)]} cross",
                         "a simple polygon (no edge may cross or touch another)")
    area = float(signed_area(p))
    if abs(area) <= _REL_TOL * size * size:
        raise InputError(field, outline, "a polygon with a non-zero area")
    if area < 0:  # clockwise: reverse, keeping the first vertex first
        p = np.concatenate([p[:1], p[:0:-1]])
        idx = idx[:1] + idx[:0:-1]
    return np.ascontiguousarray(p), tuple(idx)


@dataclass(frozen=True)
class MassElement:
    """A point or disc mass added to the part (an inserted weight), body frame B.

    A disc's centre of mass is its centre; ``radius`` matters for the support pressure, not
    for the centre of mass. The mass is in the part's :attr:`Part.mass_unit` (part files
    use grams).
    """

    position: tuple[float, float]
    mass: float
    radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", check_point("position", self.position))
        m = check_finite("mass", self.mass)
        if m <= 0:
            raise InputError("mass", self.mass, "a mass > 0")
        r = check_finite("radius", self.radius)
        if r < 0:
            raise InputError("radius", self.radius, "a radius >= 0")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "radius", r)


def mass_centre(outline: ArrayLike, areal_density: float, *,
                holes: tuple[tuple[tuple[float, float], float], ...] = (),
                weights: tuple[MassElement, ...] = ()) -> tuple[FloatArray, float]:
    """Centre of mass and total mass of a uniform plate with round holes and added weights.

    The plate has the areal density ``areal_density`` over the outline, less the discs
    ``holes`` (centre, radius); each weight adds its mass at its centre.

    Returns
    -------
    com : ndarray, shape (2,)
    mass : float
    """
    p = np.asarray(outline, dtype=float)
    a = abs(float(signed_area(p)))
    # Absurd masses overflow to inf or NaN here; the caller checks (no warning reaches a
    # terminal).
    with np.errstate(all="ignore"):
        m_body = areal_density * a
        moment = m_body * centroid(p)
        total = m_body
        for centre, radius in holes:
            mh = areal_density * math.pi * radius * radius
            moment = moment - mh * np.asarray(centre, dtype=float)
            total -= mh
        for w in weights:
            moment = moment + w.mass * np.asarray(w.position, dtype=float)
            total += w.mass
        com = np.asarray(moment / total)
    return com, float(total)


def effective_offset(alpha: float, finger_radius: float) -> tuple[float, float]:
    """The effective vertex C' − C in P for round fingers of radius r: (−r cot(α/2), −r)."""
    return (-finger_radius / math.tan(alpha / 2.0), -finger_radius)


@dataclass(frozen=True)
class PartCorner:
    """One convex vertex of a part as a pushed corner.

    Attributes
    ----------
    index : int
        The vertex's position in :attr:`Part.outline` (counter-clockwise, collinear
        vertices dropped; for indexing :attr:`Part.vertices`).
    source_index : int
        Its index in the outline as it was given (a file's vertex list): the public corner
        index, which :meth:`Part.corner` takes.
    vertex : (x, y)
        The vertex C in B.
    alpha : float
        Vertex angle α (radians).
    m_neighbour, n_neighbour : int
        The outline indices of the far ends of the M facet (x_P, vertex i+1) and of the N
        facet (vertex i−1).
    length_m, length_n : float
        Lengths of the two facets.
    frame : Pose
        The part frame P in B (origin C, x_P along the M facet).
    com_p : (float, float)
        The centre of mass (η_T, ξ_T) in P.
    far_angle_m, far_angle_n : float
        Interior angles at the facets' far vertices.
    finger_radius : float
        The finger radius r the effective quantities are for (0: point fingers).
    """

    index: int
    source_index: int
    vertex: tuple[float, float]
    alpha: float
    m_neighbour: int
    n_neighbour: int
    length_m: float
    length_n: float
    frame: Pose
    com_p: tuple[float, float]
    far_angle_m: float
    far_angle_n: float
    finger_radius: float = 0.0

    @property
    def point_corner(self) -> Corner:
        """The corner for point fingers (r = 0): (α, (η_T, ξ_T)) in P."""
        return Corner(self.alpha, self.com_p)

    @cached_property
    def corner(self) -> Corner:
        """The effective corner (α, (η', ξ')) a point finger at the finger's centre sees."""
        dx, dy = effective_offset(self.alpha, self.finger_radius)
        return Corner(self.alpha, (self.com_p[0] - dx, self.com_p[1] - dy))

    @property
    def com_inside_wedge(self) -> bool:
        """Whether :attr:`corner` is a valid corner (the CoM strictly inside its wedge, §II),
        without building it (a fine outline has thousands of corners)."""
        dx, dy = effective_offset(self.alpha, self.finger_radius)
        return 0.0 < self.alpha < math.pi and inside_wedge(
            self.alpha, self.com_p[0] - dx, self.com_p[1] - dy)

    @property
    def effective_vertex(self) -> tuple[float, float]:
        """The effective vertex C' in B (the offset facets' intersection)."""
        v = self.frame.apply(effective_offset(self.alpha, self.finger_radius))
        return (float(v[0]), float(v[1]))

    @property
    def effective_frame(self) -> Pose:
        """The effective frame P' in B: origin C', axes of P."""
        v = self.effective_vertex
        return Pose(v[0], v[1], self.frame.theta)

    def _reach(self, length: float, far_angle: float) -> tuple[float, float]:
        r = self.finger_radius
        near = r / math.tan(self.alpha / 2.0)
        far = r * math.tan((far_angle - math.pi) / 2.0) if far_angle > math.pi else 0.0
        return (near, length + near - far)

    @property
    def reach_m(self) -> tuple[float, float]:
        """Contact positions on the offset M facet (from C') where a round finger touches the
        flat facet: (r cot(α/2), L + r cot(α/2) − c_far), c_far = r tan((β − π)/2) for a
        reflex far vertex of interior angle β, else 0."""
        return self._reach(self.length_m, self.far_angle_m)

    @property
    def reach_n(self) -> tuple[float, float]:
        """As :attr:`reach_m`, for the N facet."""
        return self._reach(self.length_n, self.far_angle_n)

    def with_radius(self, finger_radius: float) -> PartCorner:
        """The same corner for fingers of another radius."""
        r = check_finite("finger_radius", finger_radius)
        if r < 0:
            raise InputError("finger_radius", finger_radius, "a radius >= 0")
        return replace(self, finger_radius=r)

    def to_part_frame(self, points: ArrayLike) -> FloatArray:
        """Map points in B, shape (..., 2), to the effective frame P'."""
        return self.effective_frame.inverse_apply(points)

    def to_body_frame(self, points: ArrayLike) -> FloatArray:
        """Map points in the effective frame P', shape (..., 2), to B."""
        return self.effective_frame.apply(points)


@dataclass(frozen=True)
class Part:
    """A planar part: a simple polygon outline in its body frame B and its centre of mass.

    Parameters
    ----------
    outline : sequence of (x, y)
        The vertices, in either order (stored counter-clockwise); non-convex outlines are
        allowed. Collinear vertices are dropped.
    com : (x, y)
        The centre of mass in B; it must lie strictly inside the outline.
    name : str
    mass : float
        The part's mass in ``mass_unit`` (NaN when unknown).
    mass_unit : str
        The unit of ``mass`` and of the weights' masses, one of :data:`MASS_UNITS`
        (default ``"kg"``; a part read from a file or a drawing has ``"g"``, as the files
        give it). :attr:`mass_kg` converts.
    weights : tuple of MassElement
        Inserted weights (kept for the simulators' pressure models).
    holes : tuple of ((x, y), radius)
        Round holes in the body (kept for the simulators).

    Examples
    --------
    >>> p = Part([(0, 0), (80, 0), (80, 60), (0, 60)], (40, 30), name="plate")
    >>> [round(math.degrees(c.alpha)) for c in p.corners()]
    [90, 90, 90, 90]
    """

    outline: tuple[tuple[float, float], ...]
    com: tuple[float, float]
    name: str = "part"
    mass: float = math.nan
    weights: tuple[MassElement, ...] = ()
    holes: tuple[tuple[tuple[float, float], float], ...] = ()
    source_index: tuple[int, ...] = field(default=(), compare=False)
    mass_unit: str = "kg"

    def __post_init__(self) -> None:
        if self.mass_unit not in MASS_UNITS:
            raise InputError("mass_unit", self.mass_unit,
                             f"one of {', '.join(MASS_UNITS)}")
        p, idx = check_outline(self.outline)
        object.__setattr__(self, "outline", tuple((float(x), float(y)) for x, y in p))
        if not self.source_index or len(self.source_index) != len(idx):
            object.__setattr__(self, "source_index", idx)
        com = check_point("com", self.com)
        t = np.asarray(com)
        size = float(np.max(np.ptp(p, axis=0)))
        if not bool(point_in_polygon(t, p)) or float(outline_distance(t, p)) <= _REL_TOL * size:
            raise InputError("com", list(com), "a centre of mass strictly inside the outline")
        object.__setattr__(self, "com", com)
        if not isinstance(self.name, str) or not self.name:
            raise InputError("name", self.name, "a non-empty name")

    @classmethod
    def from_mass(cls, outline: Any, *, areal_density: float,
                  weights: tuple[MassElement, ...] = (),
                  holes: tuple[tuple[tuple[float, float], float], ...] = (),
                  name: str = "part", mass_unit: str = "kg") -> Part:
        """A part whose centre of mass follows from its mass elements.

        The body is a plate of uniform ``areal_density`` over the outline less the round
        ``holes``; each weight adds its mass at its centre (Table I's 50 g weight in a
        drilled hole). The mass comes out in ``mass_unit``: the density's and the weights'
        mass unit (grams per mm² and grams in part files).
        """
        rho = check_finite("areal_density", areal_density)
        if rho <= 0:
            raise InputError("areal_density", areal_density, "a density > 0")
        p, idx = check_outline(outline)
        size = float(np.max(np.ptp(p, axis=0)))
        discs: list[tuple[FloatArray, float]] = []
        for k, (c, r) in enumerate(holes):
            centre = np.asarray(check_point(f"holes[{k}].center", c))
            if not check_finite(f"holes[{k}].radius", r) > 0:
                raise InputError(f"holes[{k}].radius", r, "a radius > 0")
            if not (bool(point_in_polygon(centre, p)) and float(outline_distance(centre, p)) > r):
                raise InputError(f"holes[{k}]", [centre.tolist(), r],
                                 "a hole inside the outline (its whole disc)")
            for j, (other, ro) in enumerate(discs):
                if float(np.hypot(*(centre - other))) < r + ro:
                    raise InputError(f"holes[{k}]", [centre.tolist(), r],
                                     f"a hole that does not overlap hole {j}")
            discs.append((centre, float(r)))
        for k, w in enumerate(weights):
            pos = np.asarray(w.position)
            if not (bool(point_in_polygon(pos, p)) and
                    float(outline_distance(pos, p)) > max(w.radius, _REL_TOL * size)):
                raise InputError(f"weights[{k}]", list(w.position),
                                 "a weight on the part (its position, and its disc, inside "
                                 "the outline)")
        com, mass = mass_centre(p, rho, holes=holes, weights=tuple(weights))
        if not (math.isfinite(mass) and np.all(np.isfinite(com))):
            raise InputError("mass", mass, "masses and a density whose total and moments are "
                             "finite numbers")
        if not mass > 0:
            raise InputError("mass", mass, "a positive total mass (holes larger than the part?)")
        return cls(tuple(map(tuple, p)), (float(com[0]), float(com[1])), name, mass,
                   tuple(weights), tuple(holes), idx, mass_unit)

    @property
    def mass_kg(self) -> float:
        """The part's mass in kilograms (NaN when unknown)."""
        return self.mass * MASS_UNITS[self.mass_unit]

    @cached_property
    def vertices(self) -> FloatArray:
        """The outline, shape (n, 2), counter-clockwise (read-only; made once: every corner
        of a fine outline reads it)."""
        v = np.array(self.outline, dtype=float)
        v.flags.writeable = False
        return v

    @property
    def area(self) -> float:
        return float(signed_area(self.vertices))

    def interior_angles(self) -> FloatArray:
        """The interior angle at every vertex (radians, > π at reflex vertices), shape (n,)."""
        p = self.vertices
        to_next = np.roll(p, -1, axis=0) - p
        to_prev = np.roll(p, 1, axis=0) - p
        a = np.arctan2(cross2(to_next, to_prev), np.sum(to_next * to_prev, axis=1))
        return np.asarray(np.where(a <= 0, a + 2 * np.pi, a))

    def corners(self, finger_radius: float = 0.0) -> tuple[PartCorner, ...]:
        """Every convex vertex as a :class:`PartCorner` (for fingers of ``finger_radius``)."""
        r = check_finite("finger_radius", finger_radius)
        if r < 0:
            raise InputError("finger_radius", finger_radius, "a radius >= 0")
        ang = self.interior_angles()
        return self._corners(np.flatnonzero(ang < np.pi), r, ang)

    def corner(self, index: int, finger_radius: float = 0.0, *,
               source: bool = True) -> PartCorner:
        """The corner at the vertex ``index`` of the outline as given (a file's vertex list).

        This is the one public corner index (``docs/api.md``): the one of
        ``plan_push(corner=)``, :attr:`PushPlan.corner_index`, the ranking and
        :attr:`PartCorner.source_index`, before collinear vertices are dropped and a
        clockwise outline is reversed. ``source=False`` (deprecated) takes the position in
        :attr:`outline` instead; :meth:`corner_at` does so without the warning.
        """
        if not source:
            warnings.warn("Part.corner(i, source=False) is deprecated: Part.corner takes the "
                          "outline's index as given; use Part.corner_at for a position in "
                          "Part.outline", DeprecationWarning, stacklevel=2)
            return self.corner_at(index, finger_radius)
        if index not in self.source_index:
            raise InputError("corner", index, f"a vertex index of the outline (0 to "
                             f"{max(self.source_index)}, collinear vertices excluded)")
        return self._corner_checked(self.source_index.index(index), finger_radius, index)

    def corner_at(self, position: int, finger_radius: float = 0.0) -> PartCorner:
        """The corner at ``position`` in :attr:`outline` (the stored, counter-clockwise
        outline without collinear vertices; :attr:`PartCorner.index`)."""
        n = len(self.outline)
        if not (isinstance(position, int | np.integer) and 0 <= position < n):
            raise InputError("corner", position, f"a position in the outline from 0 to {n - 1}")
        return self._corner_checked(int(position), finger_radius, None)

    def _corner_checked(self, index: int, finger_radius: float,
                        shown: int | None) -> PartCorner:
        ang = self.interior_angles()
        if ang[index] >= np.pi:
            raise InputError("corner", index if shown is None else shown,
                             "a convex vertex (interior angle below 180 degrees; this one is "
                             f"{math.degrees(ang[index]):.1f})")
        r = check_finite("finger_radius", finger_radius)
        if r < 0:
            raise InputError("finger_radius", finger_radius, "a radius >= 0")
        return self._corner(index, r, ang)

    def _corner(self, i: int, r: float, ang: FloatArray) -> PartCorner:
        return self._corners(np.array([i]), r, ang)[0]

    def _corners(self, idx: NDArray[np.intp], r: float, ang: FloatArray,
                 ) -> tuple[PartCorner, ...]:
        """The corners at the outline positions ``idx``, their frames computed at once (a
        fine outline has thousands)."""
        p = self.vertices
        n = len(p)
        jm, jn = (idx + 1) % n, (idx - 1) % n
        c = p[idx]
        em, en = p[jm] - c, p[jn] - c
        phi = np.arctan2(em[:, 1], em[:, 0])
        t = rotate(np.asarray(self.com) - c, -phi)  # the CoM in each frame P
        lm, ln = np.hypot(em[:, 0], em[:, 1]), np.hypot(en[:, 0], en[:, 1])
        return tuple(
            PartCorner(
                index=i, source_index=self.source_index[i], vertex=(cx, cy), alpha=a,
                m_neighbour=m_, n_neighbour=n_, length_m=l_m, length_n=l_n,
                frame=Pose(cx, cy, f), com_p=(tx, ty), far_angle_m=a_m, far_angle_n=a_n,
                finger_radius=r)
            for i, cx, cy, a, m_, n_, l_m, l_n, f, tx, ty, a_m, a_n in zip(
                idx.tolist(), c[:, 0].tolist(), c[:, 1].tolist(), ang[idx].tolist(),
                jm.tolist(), jn.tolist(), lm.tolist(), ln.tolist(), phi.tolist(),
                t[:, 0].tolist(), t[:, 1].tolist(), ang[jm].tolist(), ang[jn].tolist(),
                strict=True))

    def width(self, direction: ArrayLike) -> FloatArray:
        """The part's extent along the unit vectors at the B angles ``direction``, shape (...)."""
        return hull_width(self.hull, direction)

    @cached_property
    def hull(self) -> FloatArray:
        """The outline's convex hull, counter-clockwise, shape (h, 2) (read-only)."""
        h = convex_hull(self.vertices)
        h.flags.writeable = False
        return h

    def radius(self) -> float:
        """The largest distance from the centre of mass to the outline (ρ)."""
        d = self.vertices - np.asarray(self.com)
        return float(np.max(np.hypot(d[:, 0], d[:, 1])))

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "outline_mm": [list(v) for v in self.outline],
            "com_mm": list(self.com),
        }
