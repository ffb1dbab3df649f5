"""The options of :func:`~pushplan.path.robot_path`: the push speed, the clearance and the
heights, their defaults scaled with the part's size L, each checked in turn.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..errors import InputError
from ..geometry import check_finite
from ..tool import Wiggle

if TYPE_CHECKING:  # pragma: no cover

    from ..part import Part

#: The part's height assumed when none is given, as a fraction of its largest extent.
PART_HEIGHT_FRACTION = 0.25
#: The push speed assumed when none is given: this fraction of the part's largest extent
#: per second.
SPEED_FRACTION = 0.1


class _PathOptions(NamedTuple):
    """The options of :func:`robot_path` checked, the defaults filled in from the part's
    size L (its largest extent)."""

    size: float
    speed: float
    clearance: float
    part_height: float
    part_height_assumed: bool
    push_height: float
    approach_height: float
    transit_height: float


def _path_options(part: Part, wiggle: Wiggle | None, speed: float | None,
                  clearance: float | None, part_height: float | None,
                  push_height: float | None, approach_height: float | None,
                  transit_height: float | None) -> _PathOptions:
    """The push speed, the clearance and the heights of :func:`robot_path`, each checked in
    turn (InputError naming the option); the support, the push, the approach and the
    transit heights in order."""
    size = float(np.max(np.ptp(part.vertices, axis=0)))
    v_speed = SPEED_FRACTION * size if speed is None else check_finite("speed", speed)
    if v_speed <= 0:
        raise InputError("speed", speed, "a push speed > 0")
    gap = 0.1 * size if clearance is None else check_finite("clearance", clearance)
    if gap <= 0:
        raise InputError("clearance", clearance, "a clearance > 0")
    height_assumed = part_height is None
    h_part = PART_HEIGHT_FRACTION * size if part_height is None else \
        check_finite("part_height", part_height)
    if h_part <= 0:
        raise InputError("part_height", part_height, "the part's height above the support > 0")
    amp = 0.0 if wiggle is None else wiggle.amplitude
    h_push = amp if push_height is None else check_finite("push_height", push_height)
    if h_push < amp:
        raise InputError("push_height", push_height,
                         f"a height >= the wiggle's amplitude {amp:g} (the fingers must not "
                         "go below the support)")
    if h_push >= h_part:
        raise InputError("push_height", h_push, f"a height below the part's height {h_part:g}")
    h_approach = h_part + gap if approach_height is None else \
        check_finite("approach_height", approach_height)
    h_transit = h_part + 2 * gap if transit_height is None else \
        check_finite("transit_height", transit_height)
    if h_transit < h_part + gap * (1 - 1e-9):
        raise InputError("transit_height", h_transit,
                         f"a height >= the part's height + the clearance ({h_part + gap:g}): "
                         "the tool turns at the transit height")
    if not h_push <= h_approach <= h_transit:
        raise InputError("approach_height", h_approach,
                         f"a height between the push height {h_push:g} and the transit "
                         f"height {h_transit:g}")
    return _PathOptions(size, v_speed, gap, h_part, height_assumed, h_push, h_approach,
                        h_transit)

