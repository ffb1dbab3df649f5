"""Rendering a MuJoCo push offscreen to PNG frames or a GIF (:mod:`pushplan.sim.mujoco`)."""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError, MissingExtraError, PushplanError
from ..geometry import check_finite
from ._mujoco_model import MujocoPush, MujocoSettings, _mujoco, build_push
from ._mujoco_run import simulate
from .scene import PushScene

__all__ = [
    "RenderUnavailableError",
    "render_push",
]

class RenderUnavailableError(PushplanError, RuntimeError):
    """No OpenGL context for offscreen rendering could be made on this machine."""


def _render_child(args: tuple[Any, ...]) -> list[Path]:
    scene, out, settings, rate, w, h, duration, force = args
    return render_push(scene, out, settings=settings, fps=rate, width=w, height=h,
                       duration=duration, force=force)


def _render_elsewhere(first: Exception, scene: PushScene, out: Path,
                      settings: MujocoSettings | None, rate: float, w: int, h: int,
                      duration: float | None, force: bool) -> list[Path]:
    """Render in a fresh process with each headless OpenGL platform in turn."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    errors = [f"in this process (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r}): {first}"]
    saved = {k: os.environ.get(k) for k in ("MUJOCO_GL", "PYOPENGL_PLATFORM",
                                            "_PUSHPLAN_RENDER_CHILD")}
    for backend in ("egl", "osmesa"):
        os.environ["MUJOCO_GL"] = backend
        os.environ["PYOPENGL_PLATFORM"] = backend
        os.environ["_PUSHPLAN_RENDER_CHILD"] = "1"
        try:
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(1, mp_context=ctx) as pool:
                return pool.submit(_render_child, (scene, out, settings, rate, w, h,
                                                   duration, force)).result()
        except PushplanError:
            raise
        except Exception as exc:
            errors.append(f"MUJOCO_GL={backend}: {exc}")
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
    raise RenderUnavailableError(
        "offscreen rendering needs an OpenGL context and none could be made ("
        + "; ".join(errors) + "). Install libEGL (Debian: libegl1 libgl1-mesa-dri) for "
        "MUJOCO_GL=egl, or libOSMesa (libosmesa6) for MUJOCO_GL=osmesa")


def _camera(push: MujocoPush, mj: Any) -> Any:
    """A fixed camera looking down on the whole path of the part and the fingers."""
    sc = push.scene
    pts = [push.part_pose().apply(np.asarray(sc.outline, dtype=float))]
    pts.append(sc.fingers_world(0.0))
    end = sc.fingers_world(sc.push_distance)
    pts.append(end)
    # The part ends ahead of the fingers: add the outline carried along the path.
    psi = sc.push_direction
    carried = pts[0] + sc.push_distance * np.array([math.cos(psi), math.sin(psi)])
    pts.append(carried)
    allp = np.vstack(pts) * push.scale
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    cam = mj.MjvCamera()
    cam.type = mj.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0]
    cam.distance = 1.1 * float(np.max(hi - lo)) + 0.2 * push.settings.size
    cam.elevation = -80.0
    cam.azimuth = math.degrees(psi) + 180.0
    return cam


def _check_frames(width: int, height: int, fps: float) -> tuple[int, int, float]:
    """The frame size in pixels and the frame rate, checked."""
    w = int(width)
    h = int(height)
    if not (16 <= w <= 1920 and 16 <= h <= 1440):
        raise InputError("size", (width, height), "a width in [16, 1920] and a height in "
                         "[16, 1440] pixels")
    rate = check_finite("fps", fps)
    if rate <= 0:
        raise InputError("fps", fps, "frames per second > 0")
    return w, h, rate


def _check_output(out: Path, force: bool) -> tuple[bool, Any]:
    """Whether ``out`` is a GIF, and Pillow's ``Image``; checks where the output goes."""
    from ..output import check_output_path, check_parent_folder

    gif = out.suffix.lower() == ".gif"
    if gif:
        try:
            from PIL import Image
        except ImportError:
            raise MissingExtraError("plot", "pillow") from None
        check_output_path(out, force=force)
    else:
        from PIL import Image  # noqa: F811 - Pillow also writes the PNG frames

        check_parent_folder(out, field="path")  # the frames' folder may be new, its parent not
    return gif, Image


def _no_screen_for_glfw(child: bool) -> bool:
    """MuJoCo was imported without a headless OpenGL platform and there is no screen."""
    return not child and sys.platform.startswith("linux") and not os.environ.get("MUJOCO_GL") \
        and not os.environ.get("DISPLAY")


def _record(push: MujocoPush, renderer: Any, mj: Any, rate: float,
            duration: float | None) -> list[Any]:
    """Simulate the push and grab evenly spaced frames (see :func:`render_push`'s
    ``duration``); closes ``renderer``."""
    show = duration if duration is not None else min(push.duration, 10.0)
    nframes = max(2, int(round(show * rate)))
    dt = float(push.model.opt.timestep)
    every = max(1, int(push.duration / dt / (nframes - 1)))
    cam = _camera(push, mj)
    frames: list[Any] = []

    def grab(p: MujocoPush, t: float) -> None:
        renderer.update_scene(p.data, camera=cam)
        frames.append(renderer.render().copy())

    try:
        simulate(push, grab, every=every)
    finally:
        renderer.close()
    return frames


def _write(frames: list[Any], out: Path, *, gif: bool, image: Any, rate: float,
           force: bool) -> list[Path]:
    """Write ``frames`` as one animated GIF ``out``, or as PNG files in the folder ``out``."""
    from ..output import write_with

    images = [image.fromarray(f) for f in frames]
    if gif:
        def write_gif(tmp: Path) -> None:
            images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                           duration=int(round(1000 / rate)), loop=0)

        return [write_with(out, write_gif, force=force)]
    out.mkdir(exist_ok=True)
    written = []
    for i, im in enumerate(images):
        def write_png(tmp: Path, im: Any = im) -> None:
            im.save(tmp, format="PNG")

        written.append(write_with(out / f"frame_{i:04d}.png", write_png, force=force))
    return written


def render_push(scene: PushScene, path: str | os.PathLike[str], *,
                settings: MujocoSettings | None = None, fps: float = 20.0,
                width: int = 640, height: int = 480, duration: float | None = None,
                force: bool = False) -> list[Path]:
    """Render a MuJoCo push offscreen to PNG frames or an animated GIF.

    Parameters
    ----------
    scene : PushScene
    path : path
        ``….gif``: one animated GIF (needs Pillow, the ``plot`` extra); any other path: a
        folder (created if missing) that receives ``frame_0000.png``, ….
    settings : MujocoSettings, optional
    fps : float
        Frames per second of the output.
    width, height : int
        Frame size in pixels.
    duration : float, optional
        Length of the output in seconds; None shows one frame per ``fps``-th of the push's
        own time, but at most 10 s of frames (the push is sped up to fit).
    force : bool
        Overwrite existing output files.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    RenderUnavailableError
        Where no OpenGL context can be made (set ``MUJOCO_GL=egl`` with libEGL, or
        ``MUJOCO_GL=osmesa`` with libOSMesa, before MuJoCo is imported).
    """
    mj = _mujoco()
    w, h, rate = _check_frames(width, height, fps)
    out = Path(path)
    gif, image = _check_output(out, force)
    push = build_push(scene, settings)
    child = bool(os.environ.get("_PUSHPLAN_RENDER_CHILD"))
    if _no_screen_for_glfw(child):
        # MuJoCo chose its OpenGL platform when it was first imported, before pushplan could
        # pick a headless one, and there is no screen: GLFW cannot work here (and may abort
        # the process off the main thread), so render in a fresh process.
        return _render_elsewhere(RuntimeError("MuJoCo was imported without MUJOCO_GL and "
                                              "there is no screen"), scene, out, settings,
                                 rate, w, h, duration, force)
    try:
        renderer = mj.Renderer(push.model, height=h, width=w)
    except Exception as exc:  # mujoco raises FatalError or RuntimeError subclasses
        if child:
            raise
        return _render_elsewhere(exc, scene, out, settings, rate, w, h, duration, force)
    frames = _record(push, renderer, mj, rate, duration)
    return _write(frames, out, gif=gif, image=image, rate=rate, force=force)
