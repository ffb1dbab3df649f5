"""pushplan: plan and check sensorless two-finger pushing operations.

The method is that of Z. Balorda and T. Bajd, "Reducing positioning uncertainty of objects
by robot pushing", IEEE Trans. Robotics and Automation, 1994. The Python API works in
radians and in the part's own length unit; files and the command line in mm and degrees.

Examples
--------
>>> import math, pushplan
>>> r = pushplan.analyze_stage3(pushplan.Corner(math.radians(90), (39.6, 30.2)),
...                             pushplan.Tool((-28.5, -2.5), (29.4, -2.5)))
>>> r.status
<Stage3Status.STABLE: 'stable'>
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import _display
from ._version import __version__

if TYPE_CHECKING:
    from .corner import Corner
    from .errors import (
        FileFormatError,
        InputError,
        MissingExtraError,
        OutputExistsError,
        PushplanError,
    )
    from .geometry import Pose
    from .mechanics.friction import AmbiguityStatus, FrictionAmbiguity, friction_ambiguity
    from .mechanics.stage3 import (
        DomainEnd,
        Stage3Result,
        Stage3Status,
        analyze_stage3,
        com_height,
        com_path,
        final_orientation,
        orientation_domain,
        push_direction,
        vertex_position,
    )
    from .mechanics.symmetry import (
        RotationStatus,
        ToolRotationResult,
        best_tool_rotation,
        signed_symmetry,
    )
    from .tool import Tool

#: Where each name of the package lives. The modules are imported on first use (PEP 562), so
#: that ``import pushplan.cli`` and ``pushplan --help`` do not load numpy.
_EXPORTS = {
    "Corner": "corner", "Tool": "tool", "Pose": "geometry",
    "FileFormatError": "errors", "InputError": "errors", "MissingExtraError": "errors",
    "OutputExistsError": "errors", "PushplanError": "errors",
    "AmbiguityStatus": "mechanics.friction", "FrictionAmbiguity": "mechanics.friction",
    "friction_ambiguity": "mechanics.friction",
    **dict.fromkeys(["DomainEnd", "Stage3Result", "Stage3Status", "analyze_stage3",
                     "com_height", "com_path", "final_orientation", "orientation_domain",
                     "push_direction", "vertex_position"], "mechanics.stage3"),
    **dict.fromkeys(["RotationStatus", "ToolRotationResult", "best_tool_rotation",
                     "signed_symmetry"], "mechanics.symmetry"),
}


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'pushplan' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))


def _register_display_hooks() -> None:
    """Register the presentation layer's ``.plot()``, ``_repr_png_`` and ``_repr_html_``
    (:mod:`pushplan._display`); runs at the first hook call, so import stays light."""
    from . import plotting, report

    plotting.register_hooks()
    report.register_hooks()


_display.add_loader(_register_display_hooks)


__all__ = [
    "Corner",
    "Tool",
    "Pose",
    "analyze_stage3",
    "final_orientation",
    "vertex_position",
    "com_path",
    "com_height",
    "orientation_domain",
    "push_direction",
    "best_tool_rotation",
    "friction_ambiguity",
    "FrictionAmbiguity",
    "AmbiguityStatus",
    "signed_symmetry",
    "Stage3Result",
    "Stage3Status",
    "DomainEnd",
    "ToolRotationResult",
    "RotationStatus",
    "PushplanError",
    "InputError",
    "FileFormatError",
    "OutputExistsError",
    "MissingExtraError",
    "__version__",
]
