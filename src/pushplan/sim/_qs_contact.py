"""The contacts of the quasi-static simulator (:mod:`pushplan.sim.quasistatic`): the
contact modes of a finger (``none``, ``slide``, ``stick``), the contact geometry of fingers
N and M against the part, and the active set's rules by which a finger joins, leaves,
starts to slide or sticks.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..geometry import FloatArray
from ..polygon import nearest_on_boundary
from ._qs_model import _Batch, _fingers_world, _rot

__all__ = ["CONTACT_MODES"]

#: Contact modes in the order of their codes.
CONTACT_MODES = ("none", "slide", "stick")
_OFF, _ON, _STICK = 0, 1, 2


class _Contacts(NamedTuple):
    """Contact data of fingers N and M (axis 1) for m pushes, in the world frame."""

    gap: FloatArray  #: (m, 2) distance between finger and part, minus the radius
    r: FloatArray  #: (m, 2, 2) contact point on the part, from the CoM
    n: FloatArray  #: (m, 2, 2) outward normal of the part at the contact
    edge: np.ndarray  #: (m, 2) the edge touched
    fc: FloatArray  #: (m, 2, 2) finger centre, from the CoM
    vertex: np.ndarray  #: (m, 2) the nearest point is a vertex
    rho: FloatArray  #: (m, 2) signed distance of the finger centre from the part


def _contacts(b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray, travel: FloatArray,
              ) -> _Contacts:
    """The contact data of fingers N and M for the part at (c, θ) and the given travel."""
    fw = _fingers_world(b, idx, travel)
    d = fw - c[:, None, :]
    db = _rot(d, -th[:, None]) + b.com_b[idx, None, :]
    ed = b.edges
    sub = type(ed)(*(arr[idx] for arr in ed))
    sd, near, nrm, edge, vert = nearest_on_boundary(db, sub)
    radius = b.radius_geom[idx, None]
    r_w = _rot(near - b.com_b[idx, None, :], th[:, None])
    n_w = _rot(nrm, th[:, None])
    return _Contacts(sd - radius, r_w, n_w, edge, d, vert, sd)


def _joining(mu: FloatArray, wiggle: np.ndarray) -> np.ndarray:
    """The mode of a finger that comes into contact: ``stick`` with friction (μ_c > 0) and
    no wiggle, else ``slide``."""
    return np.asarray(np.where(mu > 0, np.where(wiggle, _ON, _STICK), _ON))


def _mode_changes(mode: np.ndarray, sigma: FloatArray, x: FloatArray, gap: FloatArray,
                  slip: FloatArray, mu_c: FloatArray, wiggle: np.ndarray, h: FloatArray,
                  tiny: FloatArray) -> np.ndarray:
    """The contact modes (r, 2) after a solve with the modes ``mode``: one pivot of the
    active set on the violations of the solution ``x`` (r, 7), its gaps and slip velocities
    (× h) at the end of the step.

    A free finger whose gap would close joins (:func:`_joining`), a contact with λ < 0
    leaves, a sticking contact whose force leaves the friction cone slides (its slip sign
    in ``sigma`` set, in place, so that the force is on the cone's edge), a sliding contact
    whose slip reverses sticks.
    """
    lam = x[:, [3, 5]]
    phi = x[:, [4, 6]]
    mu = mu_c[:, None]
    stuck_wig = wiggle[:, None]
    join = (mode == _OFF) & (gap < -tiny[:, None])
    leave = (mode != _OFF) & (lam < -1e-12)
    slips = (mode == _STICK) & (np.abs(phi) > mu * np.maximum(lam, 0) * (1 + 1e-9) + 1e-14)
    sticks = ((mode == _ON) & (mu > 0) & ~stuck_wig & (sigma * slip < -1e-12 * h[:, None]))
    new = mode.copy()
    new[join] = np.broadcast_to(_joining(mu, stuck_wig), mode.shape)[join]
    new[leave] = _OFF
    new[slips] = _ON
    new[sticks] = _STICK
    sigma[slips] = -np.sign(phi[slips])
    return new
