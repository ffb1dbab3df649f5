"""One step of the quasi-static simulator (:mod:`pushplan.sim.quasistatic`): the
incremental equilibrium of the part between the support and the fingers, its residual and
exact Jacobian with the contact geometry at the end of the step, Newton's method with a
line search, the warm start, the wiggling fingers' vertical travel, and the active-set
iteration over the contact modes (``docs/simulator.md``, "One step").
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import FloatArray
from ..polygon import Edges, nearest_on_boundary
from ._qs_contact import _OFF, _ON, _STICK, _mode_changes
from ._qs_model import SimSettings, _Batch, _fingers_world

#: Newton stops when the dimensionless squared residual falls below this.
MERIT_TOLERANCE = 1e-14
#: Newton evaluates all rows while more than this fraction is unconverged, else a subset.
SUBSET_FRACTION = 0.2
#: Below this merit Newton's last step needs no further evaluation.
NEWTON_FINAL = 1e-8
#: Step lengths tried by the line search (2^-1 … 2^-LINE_SEARCH).
LINE_SEARCH = 12
#: The last exponent of each group of step lengths the line search tries in one call.
LINE_GROUPS = (3, LINE_SEARCH)


def _solve3(a: FloatArray, r: FloatArray) -> FloatArray:
    """Solve the batched linear systems a x = r, a (m, n, n), r (m, n)."""
    try:
        return np.asarray(np.linalg.solve(a, r[..., None])[..., 0])
    except np.linalg.LinAlgError:
        out = np.zeros_like(r)
        for j in range(a.shape[0]):
            out[j] = np.linalg.lstsq(a[j], r[j], rcond=None)[0]
        return out


class _Step:
    """One step for a subset of pushes: the data, the contact geometry at the end of the
    step, the residual of the equilibrium and its Newton solve.

    Per contact k (axis 1 of the (m, 2) arrays) the wrench of a unit normal force is
    A = (n_x, n_y, a2) and that of a unit tangential force T = (t_x, t_y, t2), with the
    outward normal n, the tangent t = (−n_y, n_x) and ω̃ = L Δθ as the third coordinate.
    """

    #: Attributes fixed during the step (the rest is the geometry at the current iterate).
    STATIC = ("ca", "cb", "dprev", "size", "c", "th", "h", "mu_s", "mu_c", "wiggle", "z",
              "eps2", "jx", "jy", "pw", "prb", "s_inv", "ux", "uy", "fw", "com_b", "rgeom",
              "e_start", "e_vec", "e_len2", "e_normal", "e_normal0", "e_normal1")

    def __init__(self, b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray,
                 travel: FloatArray, h: FloatArray, z: FloatArray, settings: SimSettings,
                 dprev: FloatArray, omega: FloatArray, geometry: bool = True) -> None:
        """The data of the step of the pushes ``idx``, and (with ``geometry``) the contact
        geometry at zero displacement (the compiled step computes it itself)."""
        size = b.size[idx]
        # BDF2 with the step ratio ω = h/h_prev (ω = 0: implicit Euler).
        self.ca = (1.0 + 2.0 * omega) / (1.0 + omega)
        self.cb = omega * omega / (1.0 + omega)
        self.dprev = dprev
        self.size = size
        self.c = c
        self.th = th
        self.h = h
        self.mu_s = b.mu_s[idx]
        self.mu_c = b.mu_c[idx]
        self.wiggle = b.amp[idx] > 0
        self.z = z
        self.eps2 = (settings.smoothing * h) ** 2
        prb = b.pr[idx]
        self.prb = prb  # pressure points about the CoM, body frame
        cs, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        px = cs * prb[..., 0] - sn * prb[..., 1]
        py = sn * prb[..., 0] + cs * prb[..., 1]
        self.jx = -py / size[:, None]
        self.jy = px / size[:, None]
        self.pw = b.pw[idx]
        self.s_inv = b.s_inv[idx]
        self.ux = b.u[idx, 0]
        self.uy = b.u[idx, 1]
        self.fw = _fingers_world(b, idx, travel + h)  # the fingers at the end of the step
        self.com_b = b.com_b[idx]
        self.rgeom = b.radius_geom[idx]
        ed = b.edges
        self.e_start, self.e_vec, self.e_len2 = ed.start[idx], ed.vec[idx], ed.length2[idx]
        self.e_normal, self.e_normal0 = ed.normal[idx], ed.normal0[idx]
        self.e_normal1 = ed.normal1[idx]
        if geometry:
            self.geometry(np.zeros((idx.size, 3)))

    def geometry(self, q: FloatArray) -> None:
        """Contact data at the end of the step for the displacement ``q``.

        The gap, normal and contact point are taken where the part would be after the step
        (an implicit step: the restoring moment of stage 3 comes from this geometry, and an
        explicit one would make large steps oscillate). The gap is linearised about ``q``:
        ``A·q' − b`` is minus the gap at ``q' = q``. ``g`` gives the turn of the normal,
        ∂n/∂q_j = t g_j: with the part on a flat facet (g = (0, 0, 1/L)), towards the finger
        at a rounded vertex (g = −(t_x, t_y, t·(k × r)/L)/ρ); it makes the geometric
        stiffness of the Jacobian.
        """
        size = self.size[:, None]
        th_end = self.th + q[:, 2] / self.size
        cs, sn = np.cos(th_end)[:, None], np.sin(th_end)[:, None]
        dx = self.fw[..., 0] - (self.c[:, 0] + q[:, 0])[:, None]  # finger from the CoM
        dy = self.fw[..., 1] - (self.c[:, 1] + q[:, 1])[:, None]
        pb = np.empty(self.fw.shape)
        pb[..., 0] = cs * dx + sn * dy + self.com_b[:, 0:1]
        pb[..., 1] = -sn * dx + cs * dy + self.com_b[:, 1:2]
        sd, near, nb, edge, vert = nearest_on_boundary(
            pb, Edges(self.e_start, self.e_vec, self.e_len2, self.e_normal, self.e_normal0,
                      self.e_normal1))
        nx = cs * nb[..., 0] - sn * nb[..., 1]
        ny = sn * nb[..., 0] + cs * nb[..., 1]
        rbx = near[..., 0] - self.com_b[:, 0:1]
        rby = near[..., 1] - self.com_b[:, 1:2]
        rx = cs * rbx - sn * rby  # contact point from the CoM, world
        ry = sn * rbx + cs * rby
        fxn = dx * ny - dy * nx
        fxt = dx * nx + dy * ny  # (f − c) × t with t = (−n_y, n_x)
        gap = sd - self.rgeom[:, None]
        self.nx, self.ny = nx, ny
        self.a2 = fxn / size
        self.t2 = (fxt - sd) / size
        self.fxn, self.fxt = fxn, fxt
        self.gap_end = gap
        self.edge = edge
        self.rbx, self.rby = rbx, rby
        self.b = gap + nx * q[:, 0:1] + ny * q[:, 1:2] + self.a2 * q[:, 2:3]
        un = self.ux[:, None] * nx + self.uy[:, None] * ny
        self.un = un
        self.e = self.h[:, None] * (-self.ux[:, None] * ny + self.uy[:, None] * nx)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_rho = np.where(vert, 1.0 / np.maximum(sd, 1e-12 * size), 0.0)
        kxr_t = (ry * ny + rx * nx) / size  # t·(k × r) / L
        self.g0 = ny * inv_rho
        self.g1 = -nx * inv_rho
        self.g2 = np.where(vert, -kxr_t * inv_rho, 1.0 / size)

    def velocity(self, q: FloatArray) -> FloatArray:
        """The part's velocity × h for the displacement ``q``: ``q`` for the implicit Euler
        step, ``ca q − cb d_prev`` for the second-order BDF step (variable step ratio)."""
        return np.asarray(self.ca[:, None] * q - self.cb[:, None] * self.dprev)

    def slip(self, q: FloatArray) -> FloatArray:
        """Tangential slip of the part against each finger over the step, (m, 2)."""
        return np.asarray(-self.ny * q[:, 0:1] + self.nx * q[:, 1:2] + self.t2 * q[:, 2:3]
                          - self.e)

    def weights(self, lam: FloatArray, chi_z: FloatArray) -> FloatArray:
        """Pressure weights with the load shift of the fingers' vertical friction."""
        w: FloatArray = self.pw
        if not self.wiggle.any():
            return w
        fz = self.mu_c[:, None] * lam * chi_z  # upward force on the part (units of m g)
        a = -fz.sum(axis=1)
        mom_x = -np.sum(fz * self.rbx, axis=1)
        mom_y = -np.sum(fz * self.rby, axis=1)
        bx = self.s_inv[:, 0, 0] * mom_x + self.s_inv[:, 0, 1] * mom_y
        by = self.s_inv[:, 1, 0] * mom_x + self.s_inv[:, 1, 1] * mom_y
        shift = 1.0 + a[:, None] + bx[:, None] * self.prb[..., 0] + \
            by[:, None] * self.prb[..., 1]
        return np.asarray(np.where(self.wiggle[:, None], w * np.maximum(shift, 0.0), w))

    def residual(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 jac: bool) -> tuple[FloatArray, FloatArray | None]:
        m = x.shape[0]
        q = x[:, :3]
        lam = x[:, [3, 5]]
        phi = x[:, [4, 6]]
        qe = self.velocity(q)
        wig = self.wiggle[:, None]
        s = self.slip(q)
        sv = self.slip(qe)
        zf = np.where(wig, self.z[:, None], 1.0)
        rho_s = np.sqrt(sv * sv + zf * zf)
        chi = sv / rho_s
        fric = np.where(wig, chi, sigma)
        chi_z = np.where(wig, zf / rho_s, 0.0)
        w = self.weights(np.maximum(lam, 0.0), chi_z) * self.mu_s[:, None]
        vx = qe[:, 0:1] + qe[:, 2:3] * self.jx
        vy = qe[:, 1:2] + qe[:, 2:3] * self.jy
        rho = np.sqrt(vx * vx + vy * vy + self.eps2[:, None])
        wr = w / rho
        wux, wuy = wr * vx, wr * vy
        nx, ny = self.nx, self.ny
        res = np.empty((m, 7))
        res[:, 0] = wux.sum(axis=1) + np.sum(lam * nx + phi * ny, axis=1)
        res[:, 1] = wuy.sum(axis=1) + np.sum(lam * ny - phi * nx, axis=1)
        res[:, 2] = np.sum(wux * self.jx + wuy * self.jy, axis=1) + \
            np.sum(lam * self.a2 - phi * self.t2, axis=1)
        aq = nx * q[:, 0:1] + ny * q[:, 1:2] + self.a2 * q[:, 2:3] - self.b
        mu = self.mu_c[:, None]
        on = mode == _ON
        st = mode == _STICK
        off = mode == _OFF
        r1 = np.where(off, lam, aq)
        r2 = np.where(off, phi, np.where(st, s, phi + mu * lam * fric))
        res[:, 3] = r1[:, 0]
        res[:, 4] = r2[:, 0]
        res[:, 5] = r1[:, 1]
        res[:, 6] = r2[:, 1]
        if not jac:
            return res, None
        ux, uy = vx / rho, vy / rho
        wa = wr * self.ca[:, None]  # ∂(velocity)/∂q = ca
        p11 = wa * (1.0 - ux * ux)
        p12 = -wa * ux * uy
        p22 = wa * (1.0 - uy * uy)
        h02 = p11 * self.jx + p12 * self.jy
        h12 = p12 * self.jx + p22 * self.jy
        jm = np.zeros((7, 7, m))  # filled row by row with contiguous writes
        jm[0, 0] = p11.sum(axis=1)
        jm[0, 1] = jm[1, 0] = p12.sum(axis=1)
        jm[1, 1] = p22.sum(axis=1)
        jm[0, 2] = jm[2, 0] = h02.sum(axis=1)
        jm[1, 2] = jm[2, 1] = h12.sum(axis=1)
        jm[2, 2] = np.sum(h02 * self.jx + h12 * self.jy, axis=1)
        # Geometric stiffness: Σ_k (λ ∂A + φ ∂(−T)) = Σ_k c_k ⊗ g_k plus two terms of row 2.
        size = self.size[:, None]
        c0 = -lam * ny + phi * nx
        c1 = lam * nx + phi * ny
        c2 = (lam * self.fxt + phi * self.fxn) / size
        g = (self.g0, self.g1, self.g2)
        for i, ci in enumerate((c0, c1, c2)):
            for j in range(3):
                jm[i, j] += np.sum(ci * g[j], axis=1)
        jm[2, 0] += np.sum(c0 / size, axis=1)
        jm[2, 1] += np.sum(c1 / size, axis=1)
        # ∂(slip)/∂q = T + (b·q + h u·n) g + (−n_x q₂/L, −n_y q₂/L, 0).
        beta = -nx * q[:, 0:1] - ny * q[:, 1:2] - self.a2 * q[:, 2:3] + \
            self.h[:, None] * self.un
        q2l = q[:, 2:3] / size
        ds = (-ny + beta * self.g0 - nx * q2l, nx + beta * self.g1 - ny * q2l,
              self.t2 + beta * self.g2)
        # The same for the slip velocity T·qe − e (qe = ca q − cb d_prev).
        ca = self.ca[:, None]
        beta_v = -nx * qe[:, 0:1] - ny * qe[:, 1:2] - self.a2 * qe[:, 2:3] + \
            self.h[:, None] * self.un
        qe2l = qe[:, 2:3] / size
        dsv = (-ca * ny + beta_v * self.g0 - nx * qe2l, ca * nx + beta_v * self.g1 - ny * qe2l,
               ca * self.t2 + beta_v * self.g2)
        dchi = zf * zf / rho_s**3
        tang_v = np.where(on & wig & ~off, mu * lam * dchi, 0.0)
        tang = np.where(st & ~off, 1.0, 0.0)
        normal = np.where(off, 0.0, 1.0)
        fr = np.where(on, mu * fric, 0.0)
        for k in range(2):
            cl, cp = 3 + 2 * k, 4 + 2 * k
            nk, ak = normal[:, k], self.a2[:, k]
            jm[0, cl], jm[1, cl], jm[2, cl] = nx[:, k], ny[:, k], ak
            jm[0, cp], jm[1, cp], jm[2, cp] = ny[:, k], -nx[:, k], -self.t2[:, k]
            jm[cl, 0], jm[cl, 1], jm[cl, 2] = nk * nx[:, k], nk * ny[:, k], nk * ak
            jm[cl, cl] = 1.0 - nk
            tk, tv = tang[:, k], tang_v[:, k]
            for j in range(3):
                jm[cp, j] = tk * ds[j][:, k] + tv * dsv[j][:, k]
            jm[cp, cl] = fr[:, k]
            jm[cp, cp] = np.where(st[:, k], 0.0, 1.0)
        return res, np.ascontiguousarray(jm.transpose(2, 0, 1))

    def merit(self, res: FloatArray, mode: np.ndarray) -> FloatArray:
        """Squared norm of the residual with each row made dimensionless (forces by μ_s,
        lengths by h), shape (m,)."""
        fs = self.mu_s[:, None]
        hs = self.h[:, None]
        normal = np.where(mode == _OFF, fs, hs)
        tangent = np.where(mode == _STICK, hs, fs)
        r0 = res[:, :3] / fs
        r1 = res[:, [3, 5]] / normal
        r2 = res[:, [4, 6]] / tangent
        return np.asarray(np.sum(r0 * r0, axis=1) + np.sum(r1 * r1, axis=1)
                          + np.sum(r2 * r2, axis=1))

    def evaluate(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 ) -> tuple[FloatArray, ...]:
        """Geometry at ``x``, then the residual, its Jacobian, the merit, and the gaps,
        slip velocities (× h) and contact normals at the end of the step."""
        self.geometry(x[:, :3])
        res, jac = self.residual(x, mode, sigma, True)
        assert jac is not None
        nrm = np.stack([self.nx, self.ny], axis=-1)
        sv = self.slip(self.velocity(x[:, :3]))
        amat = np.stack([self.nx, self.ny, self.a2], axis=-1)
        tmat = np.stack([-self.ny, self.nx, self.t2], axis=-1)
        return res, jac, self.merit(res, mode), self.gap_end, sv, nrm, amat, tmat

    def newton(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
               iterations: int) -> tuple[FloatArray, ...]:
        """Newton's method with a backtracking line search on :meth:`merit`.

        While many rows are unconverged an iteration evaluates all of them at once
        (converged rows stay put; one call on many rows costs little more than on a part),
        then only the rest; the rows whose full step does not lower the merit enough are
        backtracked on their own. The evaluation at a trial point also gives the next
        Newton step; a row whose merit is already below ``NEWTON_FINAL`` takes its last,
        quadratically convergent step without another evaluation (its gaps and slips
        updated to first order). Returns the solution, the gaps, slip velocities and
        normals there, and the merit.
        """
        x = x.copy()
        res, jac, f, gap, slip, nrm, amat, tmat = self.evaluate(x, mode, sigma)
        out = [x, res, jac, f, gap, slip, nrm, amat, tmat]

        def take(dst: np.ndarray, src: np.ndarray, vals: tuple[FloatArray, ...]) -> None:
            for arr, v in zip(out, vals, strict=True):
                arr[dst] = v[src]

        todo = np.flatnonzero(f > MERIT_TOLERANCE)
        for _ in range(iterations):
            if todo.size == 0:
                break
            dx = _solve3(jac[todo], -res[todo])
            # Keep a Newton step within a few step lengths.
            big = np.max(np.abs(dx[:, :3]), axis=1) / (4.0 * self.h[todo])
            dx *= (1.0 / np.maximum(big, 1.0))[:, None]
            last = (f[todo] < NEWTON_FINAL) & (big <= 1.0)
            if last.any():
                rows, d = todo[last], dx[last]
                dq = d[:, :3]
                x[rows] += d
                gap[rows] -= np.einsum("rkj,rj->rk", amat[rows], dq)
                slip[rows] += np.einsum("rkj,rj->rk", tmat[rows], dq) * self.ca[rows, None]
                f[rows] = 0.0
                todo, dx = todo[~last], dx[~last]
                if todo.size == 0:
                    break
            t = np.ones(todo.size)
            if todo.size > SUBSET_FRACTION * x.shape[0]:
                xt = x.copy()
                xt[todo] += dx
                vals = (xt, *self.evaluate(xt, mode, sigma))
                sel = todo
            else:
                xt = x[todo] + dx
                vals = (xt, *self._subset(todo).evaluate(xt, mode[todo], sigma[todo]))
                sel = np.arange(todo.size)
            ok = vals[3][sel] <= (1.0 - 1e-4) * f[todo]
            take(todo[ok], sel[ok], vals)
            pend = np.flatnonzero(~ok)
            if pend.size:
                # Backtrack the rest: each row takes the longest of the step lengths
                # 2^-1 … 2^-LINE_SEARCH that lowers its merit enough. They are tried in
                # groups (one call per group, for the rows still without one): most rows
                # find theirs in the first.
                t[pend] = 0.0
                lo = 1
                for hi in LINE_GROUPS:
                    if pend.size == 0:
                        break
                    rows = todo[pend]
                    nt_ = hi - lo + 1
                    ts = 0.5 ** np.arange(lo, hi + 1)
                    rr = np.tile(rows, nt_)
                    tt = np.repeat(ts, rows.size)
                    xs = x[rr] + tt[:, None] * np.tile(dx[pend], (nt_, 1))
                    vals = (xs, *self._subset(rr).evaluate(xs, mode[rr], sigma[rr]))
                    good = (vals[3] <= (1.0 - 1e-4 * tt) * f[rr]).reshape(nt_, rows.size)
                    first = np.argmax(good, axis=0)
                    found = good[first, np.arange(rows.size)]
                    pick = first * rows.size + np.arange(rows.size)
                    take(rows[found], pick[found], vals)
                    t[pend[found]] = ts[first[found]]
                    pend = pend[~found]
                    lo = hi + 1
            small = np.max(np.abs(t[:, None] * dx[:, :3]), axis=1) < 1e-12 * self.h[todo]
            todo = todo[(f[todo] > MERIT_TOLERANCE) & ~small]
        return x, gap, slip, nrm, f

    def _subset(self, rows: np.ndarray) -> _Step:
        sub = object.__new__(_Step)
        for key in self.STATIC:
            setattr(sub, key, getattr(self, key)[rows])
        return sub


def _start_guess(st: _Step, x: FloatArray, mode: np.ndarray, fresh: np.ndarray) -> None:
    """Where the warm start has no motion, or the contact modes have just changed, and a
    contact is active, start from moving with the tool, corrected by the smallest
    displacement that closes the active contacts' gaps (in place).

    The support's dissipation has its kink at zero motion, where Newton's model of it is
    useless; and the last step's motion after a change of contacts can push a finger deep
    into the part near a vertex, where the nearest facet is the wrong one.
    """
    on = mode != _OFF
    still = np.max(np.abs(x[:, :3]), axis=1) < 1e-3 * st.h
    rows = np.flatnonzero((still | fresh) & on.any(axis=1))
    if rows.size == 0:
        return
    a = np.stack([st.nx[rows], st.ny[rows], st.a2[rows]], axis=-1) * on[rows, :, None]
    b = st.b[rows] * on[rows]
    aat = np.einsum("rki,rli->rkl", a, a) + np.where(on[rows], 0.0, 1.0)[:, :, None] * \
        np.eye(2)[None]
    # Move with the tool, plus the smallest correction that closes the gaps.
    base = np.zeros((rows.size, 3))
    base[:, 0] = st.h[rows] * st.ux[rows]
    base[:, 1] = st.h[rows] * st.uy[rows]
    b = b - np.einsum("rki,ri->rk", a, base)
    # Two active contacts with the same constraint row (a facet flat against both fingers)
    # make aat singular: then the least-squares correction.
    y = _solve3(aat, b)
    x[rows, :3] = base + np.einsum("rki,rk->ri", a, y)


def _wiggle_z(b: _Batch, idx: np.ndarray, t0: FloatArray, h: FloatArray, n: int,
              ) -> FloatArray:
    """Vertical finger travel over the step, from the mid-step vertical speed.

    The speed is floored at sin(π/n) of its amplitude (the smallest value at the mid-step
    phases of n steps per period), so that the friction law stays smooth.
    """
    f = b.freq[idx]
    a = b.amp[idx]
    dt = h / b.speed[idx]
    w = 2 * np.pi * f
    vz = a * w * np.cos(w * (t0 + dt / 2))
    floor = a * w * math.sin(math.pi / n)
    vz = np.where(np.abs(vz) < floor, np.where(vz < 0, -floor, floor), vz)
    return np.asarray(np.where(a > 0, vz * dt, 0.0))


def _solve_modes(st: _Step, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 n_start: FloatArray, cfg: SimSettings, tiny: FloatArray,
                 ) -> tuple[FloatArray, FloatArray]:
    """The step's solution for its pushes: Newton's method for the contact modes, then the
    active set's pivots (:func:`_mode_changes`) until the modes stay, at most
    ``cfg.mode_iterations`` rounds.

    ``x`` (m, 7), the warm start, becomes the solution, and ``mode`` and ``sigma`` (m, 2)
    the contact modes and slip signs (all in place). Returns the merit of each solution and
    the contact normals at the end of the step (``n_start``, at its start, where a row was
    not solved).
    """
    merit = np.zeros(x.shape[0])
    n_end = n_start.copy()
    todo = np.arange(x.shape[0])
    for _ in range(cfg.mode_iterations):
        if todo.size == 0:
            break
        # (The first round solves every row: no copy of the step's data for that.)
        sub = st if todo.size == x.shape[0] else st._subset(todo)
        xs, after, slip, nrm, fm = sub.newton(x[todo], mode[todo], sigma[todo],
                                              cfg.newton_iterations)
        x[todo] = xs
        merit[todo] = fm
        n_end[todo] = nrm
        mt = mode[todo]
        sgt = sigma[todo]
        new = _mode_changes(mt, sgt, xs, after, slip, sub.mu_c, sub.wiggle, sub.h, tiny[todo])
        sigma[todo] = sgt
        changed = np.any(new != mt, axis=1)
        mode[todo] = new
        todo = todo[changed]
    return merit, n_end
