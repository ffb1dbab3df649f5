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

__version__ = "0.1.0"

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
