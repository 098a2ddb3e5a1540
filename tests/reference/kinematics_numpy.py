"""Independent numpy formulation of the kinematics, to check the kernels of
hexadyn.kinematics (ik_kernels, fk_kernels) and hexadyn.legs against.

Vectorised numpy over a leading batch axis, LAPACK's dgesv for the Newton step and a
separately written Rodrigues formula: the implementation the package used before its
kinematics became numba kernels, kept here only for the tests.
"""

from __future__ import annotations

from math import cos, isfinite, sin, sqrt
from types import SimpleNamespace

import numpy as np
from scipy.linalg.lapack import dgesv

import hexadyn as hd

#: status codes, the same meaning as hexadyn.kinematics.fk_kernels
FK_OK, FK_UNREACHABLE_GUESS, FK_SINGULAR, FK_LINE_SEARCH, FK_MAX_ITER = range(5)


def ups_actuator(b, P):
    """Leg lengths L (..., 6), unit vectors s (..., 6, 3), reach (..., 6) ([Y08] eqs. 5–7)."""
    S = P - b
    L = np.sqrt(np.einsum("...i,...i->...", S, S))
    ok = L > 0
    s = S / np.where(ok, L, 1.0)[..., None]
    return L, s, s, ok


def pss_actuator(e, c, b, P):
    """Slider Δl (..., 6), gradient a = u/(u·e), rod unit vectors u, reach (docs/orthogonal.md)."""
    w = P - b
    ew = np.einsum("...ki,ki->...k", w, e)
    D = c**2 - (np.einsum("...i,...i->...", w, w) - ew**2)
    ok = D > 0
    root = np.sqrt(np.where(ok, D, np.nan))
    dl = ew - root
    u = (w - dl[..., None] * e) / c[:, None]
    grad = u / (root / c)[..., None]
    return dl, grad, u, ok


def leg_state(legs, b, p, t, R):
    """The leg state of one pose or a batch: coords, lengths, unit, S, q, P, base, grad, ok."""
    q = p @ np.swapaxes(R, -1, -2)
    P = q + np.asarray(t)[..., None, :]
    if isinstance(legs, hd.UPSLegs):
        coords, grad, unit, ok = ups_actuator(b, P)
        base = np.broadcast_to(b, P.shape)
        lengths = coords
    else:
        coords, grad, unit, ok = pss_actuator(legs.axes, legs.rod_lengths, b, P)
        base = b + coords[..., None] * legs.axes
        lengths = np.broadcast_to(legs.rod_lengths, coords.shape)
    return SimpleNamespace(
        coords=coords, lengths=lengths, unit=unit, S=P - base, q=q, P=P, base=base,
        grad=grad, ok=ok,
    )  # fmt: skip


def jacobian_rows(q, grad):
    """Rows [(q_i × a_i)ᵀ, a_iᵀ] (..., 6, 6) ([Y08] eq. 11)."""
    return np.concatenate([np.cross(q, grad), grad], axis=-1)


def angular_jacobian(q, s, L):
    """K^θ_i = (1/L_i)[(s_i·q_i)E − q_i s_iᵀ, [s_i]×] (..., 6, 3, 6) ([Y08] eq. 12)."""
    sq = np.einsum("...i,...i->...", s, q)
    K = np.zeros(s.shape[:-1] + (3, 6))
    K[..., :, :3] = sq[..., None, None] * np.eye(3) - q[..., :, None] * s[..., None, :]
    K[..., 0, 4] = -s[..., 2]
    K[..., 0, 5] = s[..., 1]
    K[..., 1, 3] = s[..., 2]
    K[..., 1, 5] = -s[..., 0]
    K[..., 2, 3] = -s[..., 1]
    K[..., 2, 4] = s[..., 0]
    return K / L[..., None, None]


def rodrigues(phi, scale=1.0):
    """exp([cφ]×) for a rotation vector φ (3,) scaled by c."""
    x, y, z = (scale * v for v in np.asarray(phi, dtype=float).tolist())
    th2 = x * x + y * y + z * z
    if th2 < 1e-8:
        a, bb = 1.0 - th2 / 6.0, 0.5 - th2 / 24.0
    else:
        th = sqrt(th2)
        a, bb = sin(th) / th, (1.0 - cos(th)) / th2
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + a * K + bb * (K @ K)


def newton_fk(legs, b, p, target, t0, R0, *, tol=1e-12, max_iter=50, polish=True):
    """The damped Newton FK on SE(3) of hexadyn.kinematics.fk.newton_fk, in numpy.

    Returns (status, iterations, residual, t, R) like the kernel.
    """
    b, p = np.asarray(b, dtype=float), np.asarray(p, dtype=float)
    t, R = np.array(t0, dtype=float), np.array(R0, dtype=float)

    def evaluate(t, R):
        st = leg_state(legs, b, p, t, R)
        if not np.all(st.ok):
            return None
        return st.coords, (lambda: jacobian_rows(st.q, st.grad))

    ev = evaluate(t, R)
    if ev is None:
        return FK_UNREACHABLE_GUESS, 0, float("nan"), t, R
    rho, jac = ev
    r = rho - target
    merit = float(r @ r)
    for it in range(max_iter + 1):
        if merit < tol * tol:
            if polish and merit > 0.0:
                _, _, dx, info = dgesv(jac(), r)
                if info == 0 and isfinite(float(dx @ dx)):
                    t_new, R_new = t - dx[3:], rodrigues(dx[:3], -1.0) @ R
                    ev = evaluate(t_new, R_new)
                    if ev is not None:
                        r_new = ev[0] - target
                        if float(r_new @ r_new) < merit:
                            t, R, merit = t_new, R_new, float(r_new @ r_new)
            return FK_OK, it, sqrt(merit), t, 1.5 * R - 0.5 * (R @ (R.T @ R))
        if it == max_iter:
            break
        _, _, dx, info = dgesv(jac(), r)
        if info != 0 or not isfinite(float(dx @ dx)):
            return FK_SINGULAR, it, sqrt(merit), t, R
        lam = 1.0
        while True:
            R_new = rodrigues(dx[:3], -lam) @ R
            t_new = t - lam * dx[3:]
            ev = evaluate(t_new, R_new)
            if ev is not None:
                r_new = ev[0] - target
                merit_new = float(r_new @ r_new)
                if merit_new < merit or merit < 1e-18:
                    break
            lam *= 0.5
            if lam < 1e-6:
                return FK_LINE_SEARCH, it, sqrt(merit), t, R
        t, R, jac, r, merit = t_new, R_new, ev[1], r_new, merit_new
    return FK_MAX_ITER, max_iter, sqrt(merit), t, R
