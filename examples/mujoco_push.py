"""Push the part of Table I, row 5 (Fig. 14) in MuJoCo and save an animation of it.

Run: ``python examples/mujoco_push.py [OUT.gif]`` (needs the ``sim`` and ``plot`` extras).
"""

from __future__ import annotations

import math
import sys

from pushplan import Corner, Tool, best_tool_rotation
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_push import corner_push
from pushplan.sim.mujoco import render_push, run_push


def main() -> None:
    out = sys.argv[1] if len(sys.argv) > 1 else "mujoco_push.gif"
    row = TABLE_I[4]
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    tool0 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, finger_radius=0.5)
    tool = tool0.with_rotation(best_tool_rotation(corner, tool0).gamma)
    scene = corner_push(corner, tool, math.radians(23.0), push_distance=200.0,
                         mu_contact=0.3, speed=50.0, gap=2.0)
    outcome = run_push(scene)
    print(f"final orientation {math.degrees(outcome.final_pose.theta):.2f} deg, "
          f"success {outcome.success}, settled after {outcome.settle_distance:.0f} mm")
    for path in render_push(scene, out, fps=10, duration=4.0, force=True):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
