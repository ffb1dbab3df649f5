"""MuJoCo as the independent physics engine for a push (the ``sim`` extra).

:func:`run_push` builds a MuJoCo model from a :class:`~pushplan.sim.scene.PushScene`, drives
the two fingers along the tool's straight path, and returns a
:class:`~pushplan.sim.scene.PushOutcome` with ``engine="mujoco"``.

The model (``docs/mujoco.md`` gives the derivations and the measurements behind every
choice):

* The part is a thin prism over its outline, cut into convex pieces for a non-convex outline
  (:func:`pushplan.polygon.convex_pieces`). Its mass is a light uniform body plus a heavy
  insert (like the paper's 50 g weight, §III) placed so that the body's centre of mass is
  the scene's; :func:`check_com` compares MuJoCo's own CoM with the scene's.
* The support, two models (``MujocoSettings.support``):

  - ``"planar"`` (default): the part is held in the plane by slide x, slide y and hinge z
    joints, and the support's Coulomb friction μ_s (conditions 2–4 of §II) is applied at the
    support points of the scene's :class:`~pushplan.sim.scene.SupportPressure`, each loaded
    with its share of the weight. Vertical finger forces (wiggling, §II-C) shift that load
    as a rigid plate on a compliant floor would.
  - ``"free"``: a free body standing on small spheres at the support points, on a floor with
    MuJoCo contacts; the load on each point is whatever the soft contacts make of it.

* The fingers are vertical cylinders that never reach the floor, on a heavy tool body with a
  slide joint along the push direction y_G and a vertical slide joint. Both joints are driven
  kinematically: before each step their position *and velocity* are set to the prescribed
  path, so the contact solver sees the fingers' real velocity (friction opposes the relative
  velocity, vertical wiggling included, Fig. 12), which a mocap body would hide.

The module imports ``mujoco`` only when it is used; ``import pushplan`` never does. The
code lives in three private modules: the model (``_mujoco_model``: settings, support,
:func:`build_push`), running it (``_mujoco_run``: :func:`simulate`, :func:`run_pushes`)
and rendering (``_mujoco_render``: :func:`render_push`).
"""

from __future__ import annotations

from ._mujoco_model import GRAVITY as GRAVITY
from ._mujoco_model import (
    ComMismatchError,
    MujocoPush,
    MujocoSettings,
    build_push,
    check_com,
    support_pressure,
)
from ._mujoco_model import _mujoco as _mujoco
from ._mujoco_render import RenderUnavailableError, render_push
from ._mujoco_run import default_workers, run_push, run_pushes, simulate

__all__ = [
    "MujocoSettings",
    "MujocoPush",
    "build_push",
    "check_com",
    "run_push",
    "simulate",
    "run_pushes",
    "default_workers",
    "support_pressure",
    "ComMismatchError",
    "RenderUnavailableError",
    "render_push",
]
