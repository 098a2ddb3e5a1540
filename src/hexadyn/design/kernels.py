"""numba kernels of the design analyses (docs/design.md).

* :func:`stiffness_kernel` — the Cartesian stiffness of a platform on axial spring legs at a
  pose, in the twist coordinates [ω; ṫ] of the model (ω in the base frame): the Hessian of
  the potential U = Σ_i ½ k_i (ρ_i − ρ⁰_i)² + joint springs + V_grav at a static equilibrium,

      K = Σ_i k_i K_iᵀ K_i + Σ_i [k_b,i K^θ_iᵀ K^θ_i + k_p,i (Ω − K^θ_i)ᵀ P_i (Ω − K^θ_i)]
          − Σ_i F_i H_i + H_grav,

  with K_i = [(q_i × a_i)ᵀ, a_iᵀ] the actuator Jacobian rows
  (:func:`hexadyn.kinematics.ik_kernels.jacobian_kernel`), K^θ_i the leg angular-velocity
  Jacobian ([Y08] eq. 12), Ω = [E₃ 0], P_i = E₃ − s_i s_iᵀ, F_i the static leg forces
  (positive extends the leg), H_i the Hessian of the actuator coordinate ρ_i on the pose
  (exponential coordinates R = exp([φ]×) R⁰, t = t⁰ + δt):

      H_i = A_iᵀ G_i A_i + blockdiag(½(a_i q_iᵀ + q_i a_iᵀ) − (a_i·q_i) E₃, 0),
      A_i = [−[q_i]×, E₃]  (δP_i = A_i [φ; δt] to first order),

  G_i the Hessian of ρ_i on the platform joint P_i: (E₃ − s_i s_iᵀ)/L_i for UPS legs
  (ρ = |P − b|), (E₃ − a_i e_iᵀ)(E₃ − e_i a_iᵀ)/(c_i u_i·e_i) for PSS legs (slider Δl with
  |P − C⁰ − Δl e| = c), and H_grav = −m [½(g c′ᵀ + c′ gᵀ) − (g·c′) E₃] the Hessian of the
  weight of a body of mass m whose COM is at c′ = R c from the platform origin (gravity g).
* :func:`hadamard_batch` — the model's singularity measure |det K^L| / Π_i |K^L_i| over a
  batch (:func:`hexadyn.dynamics.model_kernels.kl_status`).
"""

from __future__ import annotations

import numpy as np

from hexadyn._jit import ijit, jit
from hexadyn.dynamics.model_kernels import kl_status
from hexadyn.kinematics.ik_kernels import (
    UPS,
    angular_jacobian_kernel,
    jacobian_kernel,
    legs_kernel,
)

#: stiffness_kernel status codes
STIFF_OK, STIFF_UNREACHABLE = 0, 1


@ijit
def _coordinate_hessian(kind, q, s, a, e, L, G, H):
    """H (6, 6) ← the Hessian of one actuator coordinate on [φ; δt] (module docstring) from
    the arm q (3,), leg/rod unit vector s (3,), gradient a (3,), drive axis e (3,) and the
    leg or rod length L; G (3, 3) is scratch."""
    if kind == UPS:
        for r in range(3):
            for k in range(3):
                G[r, k] = -s[r] * s[k] / L
            G[r, r] += 1.0 / L
    else:
        ue = s[0] * e[0] + s[1] * e[1] + s[2] * e[2]
        # (E − a eᵀ)(E − e aᵀ) = E − a eᵀ − e aᵀ + (e·e) a aᵀ
        ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
        for r in range(3):
            for k in range(3):
                G[r, k] = (-a[r] * e[k] - e[r] * a[k] + ee * a[r] * a[k]) / (L * ue)
            G[r, r] += 1.0 / (L * ue)
    # A = [−[q]×, E]: columns 0..2 map φ to φ × q = −[q]× φ, columns 3..5 the identity
    A = np.zeros((3, 6))
    A[0, 1], A[0, 2] = q[2], -q[1]
    A[1, 0], A[1, 2] = -q[2], q[0]
    A[2, 0], A[2, 1] = q[1], -q[0]
    A[0, 3] = A[1, 4] = A[2, 5] = 1.0
    GA = np.zeros((3, 6))
    for r in range(3):
        for c in range(6):
            acc = 0.0
            for k in range(3):
                acc += G[r, k] * A[k, c]
            GA[r, c] = acc
    for r in range(6):
        for c in range(6):
            acc = 0.0
            for k in range(3):
                acc += A[k, r] * GA[k, c]
            H[r, c] = acc
    aq = a[0] * q[0] + a[1] * q[1] + a[2] * q[2]
    for r in range(3):
        for c in range(3):
            H[r, c] += 0.5 * (a[r] * q[c] + q[r] * a[c])
        H[r, r] -= aq


@jit
def stiffness_kernel(kind, b, p, e, c, t, R, k, kb, kp, F, weight, com, Kout):
    """Kout (6, 6) ← the stiffness of the module docstring at the pose (t (3,), R (3, 3)).

    Parameters: leg-type code ``kind`` and the kinematics arrays b, p, e (6, 3), c (6,) of
    :mod:`hexadyn.kinematics.ik_kernels` (m); axial leg stiffness k (6,), N/m; base and
    platform joint bending stiffness kb, kp (6,), N·m/rad (UPS legs only; zeros else); static
    leg forces F (6,), N (zeros: no load-dependent term); ``weight`` = m g (3,), N, and
    ``com`` (3,), m, platform frame: the weight whose Hessian enters (zeros: none).
    Returns :data:`STIFF_OK` or :data:`STIFF_UNREACHABLE` (a leg cannot reach its joint).
    """
    q = np.empty((6, 3))
    P = np.empty((6, 3))
    coords = np.empty(6)
    unit = np.empty((6, 3))
    grad = np.empty((6, 3))
    ok = np.empty(6, dtype=np.bool_)
    if not legs_kernel(kind, b, p, e, c, t, R, q, P, coords, unit, grad, ok):
        return STIFF_UNREACHABLE
    KL = np.empty((6, 6))
    jacobian_kernel(q, grad, KL)
    H = np.empty((6, 6))
    G = np.empty((3, 3))
    lengths = np.empty(6)
    for i in range(6):
        lengths[i] = coords[i] if kind == UPS else c[i]
    for r in range(6):
        for col in range(6):
            Kout[r, col] = 0.0
    for i in range(6):
        for r in range(6):
            for col in range(6):
                Kout[r, col] += k[i] * KL[i, r] * KL[i, col]
        if F[i] != 0.0:
            _coordinate_hessian(kind, q[i], unit[i], grad[i], e[i], lengths[i], G, H)
            for r in range(6):
                for col in range(6):
                    Kout[r, col] -= F[i] * H[r, col]
    if kind == UPS:
        Kt = np.empty((6, 3, 6))
        angular_jacobian_kernel(q, unit, lengths, Kt)
        D = np.empty((3, 6))
        for i in range(6):
            if kb[i] != 0.0:
                for r in range(6):
                    for col in range(6):
                        acc = 0.0
                        for m in range(3):
                            acc += Kt[i, m, r] * Kt[i, m, col]
                        Kout[r, col] += kb[i] * acc
            if kp[i] != 0.0:
                # D = P Ω − K^θ (K^θ v is already perpendicular to s)
                for m in range(3):
                    for col in range(6):
                        D[m, col] = -Kt[i, m, col]
                    for col in range(3):
                        D[m, col] += (1.0 if m == col else 0.0) - unit[i, m] * unit[i, col]
                for r in range(6):
                    for col in range(6):
                        acc = 0.0
                        for m in range(3):
                            acc += D[m, r] * D[m, col]
                        Kout[r, col] += kp[i] * acc
    # weight of a body with its COM at c' = R com: H = −[½(w c'ᵀ + c' wᵀ) − (w·c') E]
    cw = np.empty(3)
    for r in range(3):
        cw[r] = R[r, 0] * com[0] + R[r, 1] * com[1] + R[r, 2] * com[2]
    wc = weight[0] * cw[0] + weight[1] * cw[1] + weight[2] * cw[2]
    for r in range(3):
        for col in range(3):
            Kout[r, col] -= 0.5 * (weight[r] * cw[col] + cw[r] * weight[col])
        Kout[r, r] += wc
    # exact symmetry (the sum is symmetric up to round-off)
    for r in range(6):
        for col in range(r + 1, 6):
            s = 0.5 * (Kout[r, col] + Kout[col, r])
            Kout[r, col] = s
            Kout[col, r] = s
    return STIFF_OK


@jit
def hadamard_batch(KL, out):
    """out (N,) ← |det K^L| / Π_i |K^L_i| of Jacobians KL (N, 6, 6), the ratio the model's
    singularity test compares with its threshold (1 for orthogonal rows, 0 when singular)."""
    ws = np.empty(1)
    for n in range(KL.shape[0]):
        kl_status(KL[n], ws)
        out[n] = ws[0]
