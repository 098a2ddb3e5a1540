"""A compiled Radau IIA (order 5) integrator for the papers' model (numba; Hairer's RADAU5).

The algorithm is E. Hairer and G. Wanner's RADAU5 (Solving Ordinary Differential Equations
II, 2nd ed., Springer 1996, §IV.8, and their Fortran code radau5.f, RADCOR/ESTRAD) for an
explicit ODE y' = f(t, y): three-stage Radau IIA collocation, simplified Newton on the
transformed stage system (one real and one complex n × n LU), the embedded error estimate
with its second solve after a rejected or first step, Gustafsson's predictive step-size
control, reuse of the Jacobian while the Newton contraction θ < 0.001, continuous output by
the collocation polynomial. State: the 19 model states plus the 2 energy states of
:func:`hexadyn.simulation.driver` (n = 21); the energy rows of the Jacobian are zero (quadrature
states: they feed nothing back, so simplified Newton converges on them exactly).

Everything runs in one compiled call: the rhs and the exact Jacobian are the kernels of
:mod:`hexadyn.dynamics.model_kernels`; a leg leaving its stroke stops the run at the crossing
(located on the collocation polynomial by the Illinois method to ~1e-14 s).
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import ijit as _ijit
from hexadyn._jit import jit as _jit
from hexadyn.dynamics import model_kernels as K

N = 21
_S6 = math.sqrt(6.0)
C1 = (4.0 - _S6) / 10.0
C2 = (4.0 + _S6) / 10.0
C1M1 = C1 - 1.0
C2M1 = C2 - 1.0
C1MC2 = C1 - C2
DD1 = -(13.0 + 7.0 * _S6) / 3.0
DD2 = (-13.0 + 7.0 * _S6) / 3.0
DD3 = -1.0 / 3.0
_U1 = (6.0 + 81.0 ** (1.0 / 3.0) - 9.0 ** (1.0 / 3.0)) / 30.0
_AL = (12.0 - 81.0 ** (1.0 / 3.0) + 9.0 ** (1.0 / 3.0)) / 60.0
_BE = (81.0 ** (1.0 / 3.0) + 9.0 ** (1.0 / 3.0)) * math.sqrt(3.0) / 60.0
_CNO = _AL * _AL + _BE * _BE
U1 = 1.0 / _U1
ALPH = _AL / _CNO
BETA = _BE / _CNO
T11, T12, T13 = 9.1232394870892942792e-02, -0.14125529502095420843, -3.0029194105147424492e-02
T21, T22, T23 = 0.24171793270710701896, 0.20412935229379993199, 0.38294211275726193779
T31 = 0.96604818261509293619
TI11, TI12, TI13 = 4.3255798900631553510, 0.33919925181580986954, 0.54177053993587487119
TI21, TI22, TI23 = -4.1787185915519047273, -0.32768282076106238708, 0.47662355450055045196
TI31, TI32, TI33 = -0.50287263494578687595, 2.5719269498556054292, -0.59603920482822492497

#: run status codes of :func:`radau5`
DONE, EVENT, FAILED_STEP, FAILED_RHS, MAX_STEPS = 0, 1, 2, 3, 4


@_ijit
def _lu(A, piv):
    """In-place LU with partial pivoting of a square (real or complex) matrix; False if
    singular."""
    n = A.shape[0]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            a = abs(A[i, k])
            if a > big:
                big = a
                p = i
        piv[k] = p
        if big == 0.0:
            return False
        if p != k:
            for j in range(n):
                tmp = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = tmp
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
    return True


@_ijit
def _lu_solve(A, piv, b):
    n = A.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        a = b[i]
        for k in range(i):
            a -= A[i, k] * b[k]
        b[i] = a
    for i in range(n - 1, -1, -1):
        a = b[i]
        for k in range(i + 1, n):
            a -= A[i, k] * b[k]
        b[i] = a / A[i, i]


@_ijit
def _f(t, y, u, b, p, prm, mode, out, ws):
    return K.rhs_aug(y, u, b, p, prm, mode, out, ws)  # y (21,): the rhs reads y[:19]


@_ijit
def _stroke_margin(y, b, p, stroke, R, legs):
    """min_i min(L_i − L_min,i, L_max,i − L_i) (m) and the leg (0-based) that sets it."""
    K._rot_from_quat(y[3:7], R)
    best = 1e300
    for i in range(6):
        qx = R[0, 0] * p[i, 0] + R[0, 1] * p[i, 1] + R[0, 2] * p[i, 2]
        qy = R[1, 0] * p[i, 0] + R[1, 1] * p[i, 1] + R[1, 2] * p[i, 2]
        qz = R[2, 0] * p[i, 0] + R[2, 1] * p[i, 1] + R[2, 2] * p[i, 2]
        Sx = qx + y[0] - b[i, 0]
        Sy = qy + y[1] - b[i, 1]
        Sz = qz + y[2] - b[i, 2]
        L = math.sqrt(Sx * Sx + Sy * Sy + Sz * Sz)
        m = min(L - stroke[i, 0], stroke[i, 1] - L)
        if m < best:
            best = m
            legs[0] = i
    return best


@_ijit
def _dense(cont, s_abs, x, hold, out):
    """The collocation polynomial of the last accepted step at time s_abs."""
    s = (s_abs - x) / hold
    for i in range(N):
        out[i] = cont[0, i] + s * (cont[1, i] + (s - C2M1) * (cont[2, i] + (s - C1M1) * cont[3, i]))


@_ijit
def _grow(a, n):
    shape = (max(2 * a.shape[0], n),) + a.shape[1:]
    out = np.empty(shape, dtype=a.dtype)
    out[: a.shape[0]] = a
    return out


@_jit
def radau5(
    y0,
    t0,
    t1,
    u,
    data,
    mode,
    rtol_in,
    atol_in,
    h0,
    hmax,
    stroke,
    use_stroke,
    max_steps,
    stats,
    Jio,
    have_jac,
):
    """Integrate y' = rhs_aug(y, u) (n = 21) from t0 to t1 with constant input u (6,);
    ``data`` the packed [b, p, prm] of :func:`hexadyn.dynamics.model_kernels.rhs_entry`.

    Returns (T (m,), Y (m, 21), CONT (m, 4, 21), ANCH (m, 2), status, event_leg). Row k
    ≥ 1 of CONT is the collocation polynomial of the step (T[k−1], T[k]], in :func:`_dense`
    form with x, hold = ANCH[k] (T[k] < x for an event row). ``stats`` (8,) receives nfev,
    njev, nsteps, naccept, nreject, ndec, nsol and the detail of a failure (rhs status);
    stats[8] the step size proposed for a continuation. ``Jio`` (21, 21): with ``have_jac``
    the Jacobian to start from (a continued run: no new Jacobian unless Newton converges
    slowly); on return it holds the last Jacobian.
    """
    # the kernels' packed data (as the Python entry points get it: the same compiled code)
    b, p, prm = K._unpack(data)
    uround = 1e-16
    nit = 7
    # tolerance transformation of radau5.f
    expm = 2.0 / 3.0
    quot = atol_in / rtol_in
    rtol = 0.1 * rtol_in**expm
    atol = rtol * quot
    fnewt = max(10.0 * uround / rtol, min(0.03, rtol**0.5))
    safe = 0.9
    facl = 5.0
    facr = 0.125
    thet = 0.1
    quot1 = 1.0
    quot2 = 1.2
    cfac = safe * (1 + 2 * nit)
    hmaxn = min(abs(hmax), abs(t1 - t0))

    info = np.zeros(K.N_WS)
    cap = 32
    T = np.empty(cap)
    Y = np.empty((cap, N))
    CONT = np.zeros((cap, 4, N))
    ANCH = np.zeros((cap, 2))
    m = 0
    T[0] = t0
    Y[0, :] = y0
    m = 1

    y = y0.copy()
    y0f = np.empty(N)  # f(t, y)
    scal = np.empty(N)
    Z1 = np.zeros(N)
    Z2 = np.zeros(N)
    Z3 = np.zeros(N)
    F1 = np.zeros(N)
    F2 = np.zeros(N)
    F3 = np.zeros(N)
    A1 = np.empty(N)
    A2 = np.empty(N)
    A3 = np.empty(N)
    cont = np.zeros((4, N))
    J = np.zeros((N, N))
    J19 = np.empty((19, 19))
    E1 = np.empty((N, N))
    E2 = np.empty((N, N), dtype=np.complex128)
    ip1 = np.empty(N, dtype=np.int64)
    ip2 = np.empty(N, dtype=np.int64)
    bc = np.empty(N, dtype=np.complex128)
    ytmp = np.empty(N)
    Rs = np.empty((3, 3))
    legs = np.zeros(1, dtype=np.int64)

    nfev = 0
    njev = 0
    nstep = 0
    nacc = 0
    nrej = 0
    ndec = 0
    nsol = 0

    st = _f(t0, y, u, b, p, prm, mode, y0f, info)
    nfev += 1
    if st != 0:
        stats[7] = st
        return T[:m], Y[:m], CONT[:m], ANCH[:m], FAILED_RHS, -1
    for i in range(N):
        scal[i] = atol + rtol * abs(y[i])
    # initial step
    h = h0
    if h <= 0.0:
        h = 1e-6
    h = min(h, hmaxn)
    x = t0
    hold = h
    last = False
    if x + h * 1.0001 - t1 >= 0.0:
        h = t1 - x
        last = True
    first = True
    reject = False
    caljac = False  # True while J is fresh (computed at the current y)
    theta = 1.0
    faccon = 1.0
    hacc = h
    erracc = 1.0
    thqold = 1.0
    status = DONE
    ev_leg = -1
    g_old = 0.0
    if use_stroke:
        g_old = _stroke_margin(y, b, p, stroke, Rs, legs)

    need_jac = True
    if have_jac:
        for i in range(N):
            for j in range(N):
                J[i, j] = Jio[i, j]
        need_jac = False
    need_dec = True
    hnext = h
    while True:
        if need_jac:
            st = K.jacobian(y[:19].copy(), u, b, p, prm, mode, J19, info)
            njev += 1
            if st != 0:
                stats[7] = st
                status = FAILED_RHS
                break
            for i in range(19):
                for j in range(19):
                    J[i, j] = J19[i, j]
            caljac = True
            need_jac = False
            need_dec = True
        if need_dec:
            fac1 = U1 / h
            alphn = ALPH / h
            betan = BETA / h
            for i in range(N):
                for j in range(N):
                    E1[i, j] = -J[i, j]
                    E2[i, j] = -J[i, j]
                E1[i, i] += fac1
                E2[i, i] += complex(alphn, betan)
            ok1 = _lu(E1, ip1)
            ok2 = _lu(E2, ip2)
            ndec += 1
            need_dec = False
            if not (ok1 and ok2):
                # singular iteration matrix: halve the step
                h *= 0.5
                reject = True
                last = False
                need_dec = True
                if abs(h) < 1e-14 * max(1.0, abs(x)):
                    status = FAILED_STEP
                    break
                continue
        nstep += 1
        if nstep > max_steps:
            status = MAX_STEPS
            break
        if abs(h) * 0.1 <= abs(x) * uround:
            status = FAILED_STEP
            break
        xph = t1 if last else x + h
        # starting values of the Newton iteration
        if first or nacc == 0:
            for i in range(N):
                Z1[i] = 0.0
                Z2[i] = 0.0
                Z3[i] = 0.0
                F1[i] = 0.0
                F2[i] = 0.0
                F3[i] = 0.0
        else:
            c3q = h / hold
            c1q = C1 * c3q
            c2q = C2 * c3q
            for i in range(N):
                ak1 = cont[1, i]
                ak2 = cont[2, i]
                ak3 = cont[3, i]
                z1i = c1q * (ak1 + (c1q - C2M1) * (ak2 + (c1q - C1M1) * ak3))
                z2i = c2q * (ak1 + (c2q - C2M1) * (ak2 + (c2q - C1M1) * ak3))
                z3i = c3q * (ak1 + (c3q - C2M1) * (ak2 + (c3q - C1M1) * ak3))
                Z1[i] = z1i
                Z2[i] = z2i
                Z3[i] = z3i
                F1[i] = TI11 * z1i + TI12 * z2i + TI13 * z3i
                F2[i] = TI21 * z1i + TI22 * z2i + TI23 * z3i
                F3[i] = TI31 * z1i + TI32 * z2i + TI33 * z3i
        # simplified Newton
        faccon = max(faccon, uround) ** 0.8
        theta = abs(thet)
        newt = 0
        dynold = 1.0
        newton_ok = True
        restart = False
        while True:
            if newt >= nit:
                newton_ok = False
                break
            for i in range(N):
                ytmp[i] = y[i] + Z1[i]
            st = _f(x + C1 * h, ytmp, u, b, p, prm, mode, A1, info)
            if st == 0:
                for i in range(N):
                    ytmp[i] = y[i] + Z2[i]
                st = _f(x + C2 * h, ytmp, u, b, p, prm, mode, A2, info)
            if st == 0:
                for i in range(N):
                    ytmp[i] = y[i] + Z3[i]
                st = _f(xph, ytmp, u, b, p, prm, mode, A3, info)
            nfev += 3
            if st != 0:
                # the stage left the model's domain: treat as a Newton failure
                newton_ok = False
                break
            newt += 1
            fac1 = U1 / h
            alphn = ALPH / h
            betan = BETA / h
            for i in range(N):
                a1, a2, a3 = A1[i], A2[i], A3[i]
                g1 = TI11 * a1 + TI12 * a2 + TI13 * a3
                g2 = TI21 * a1 + TI22 * a2 + TI23 * a3
                g3 = TI31 * a1 + TI32 * a2 + TI33 * a3
                A1[i] = g1 - F1[i] * fac1
                s2 = -F2[i]
                s3 = -F3[i]
                A2[i] = g2 + s2 * alphn - s3 * betan
                A3[i] = g3 + s3 * alphn + s2 * betan
            _lu_solve(E1, ip1, A1)
            for i in range(N):
                bc[i] = complex(A2[i], A3[i])
            _lu_solve(E2, ip2, bc)
            for i in range(N):
                A2[i] = bc[i].real
                A3[i] = bc[i].imag
            nsol += 1
            dyno = 0.0
            for i in range(N):
                dyno += (A1[i] / scal[i]) ** 2 + (A2[i] / scal[i]) ** 2 + (A3[i] / scal[i]) ** 2
            dyno = math.sqrt(dyno / (3 * N))
            if newt > 1 and newt < nit:
                thq = dyno / dynold
                if newt == 2:
                    theta = thq
                else:
                    theta = math.sqrt(thq * thqold)
                thqold = thq
                if theta < 0.99:
                    faccon = theta / (1.0 - theta)
                    dyth = faccon * dyno * theta ** (nit - 1 - newt) / fnewt
                    if dyth >= 1.0:
                        qnewt = max(1e-4, min(20.0, dyth))
                        hhfac = 0.8 * qnewt ** (-1.0 / (4.0 + nit - 1 - newt))
                        h *= hhfac
                        reject = True
                        last = False
                        restart = True
                        break
                else:
                    newton_ok = False
                    break
            dynold = max(dyno, uround)
            for i in range(N):
                F1[i] += A1[i]
                F2[i] += A2[i]
                F3[i] += A3[i]
                Z1[i] = T11 * F1[i] + T12 * F2[i] + T13 * F3[i]
                Z2[i] = T21 * F1[i] + T22 * F2[i] + T23 * F3[i]
                Z3[i] = T31 * F1[i] + F2[i]
            # converged; with a Jacobian from an earlier step (theta ≤ thet reuses it) the
            # contraction of *this* step must be measured (≥ 2 iterations) before the
            # carried-over faccon is trusted: radau5.f's one-iteration exit assumes a fresh J
            if faccon * dyno <= fnewt and (newt >= 2 or caljac):
                break
        if restart:
            if caljac:
                need_dec = True
            else:
                need_jac = True
            continue
        if not newton_ok:
            # unexpected step rejection
            nrej += 1
            h *= 0.5
            reject = True
            last = False
            if caljac:
                need_dec = True
            else:
                need_jac = True
            if abs(h) < 1e-14 * max(1.0, abs(x)):
                stats[7] = st
                status = FAILED_STEP
                break
            continue
        # error estimate (ESTRAD)
        hee1 = DD1 / h
        hee2 = DD2 / h
        hee3 = DD3 / h
        for i in range(N):
            f2 = hee1 * Z1[i] + hee2 * Z2[i] + hee3 * Z3[i]
            A2[i] = f2
            A1[i] = f2 + y0f[i]
        _lu_solve(E1, ip1, A1)
        nsol += 1
        err = 0.0
        for i in range(N):
            err += (A1[i] / scal[i]) ** 2
        err = max(math.sqrt(err / N), 1e-10)
        if err >= 1.0 and (first or reject):
            for i in range(N):
                ytmp[i] = y[i] + A1[i]
            st = _f(x, ytmp, u, b, p, prm, mode, A3, info)
            nfev += 1
            if st == 0:
                for i in range(N):
                    A1[i] = A3[i] + A2[i]
                _lu_solve(E1, ip1, A1)
                nsol += 1
                err = 0.0
                for i in range(N):
                    err += (A1[i] / scal[i]) ** 2
                err = max(math.sqrt(err / N), 1e-10)
        # new step size
        fac = min(safe, cfac / (newt + 2 * nit))
        quot = max(facr, min(facl, err**0.25 / fac))
        hnew = h / quot
        if err < 1.0:
            # ---- step accepted
            first = False
            nacc += 1
            if nacc > 1:
                facgus = (hacc / h) * (err * err / erracc) ** 0.25 / safe
                facgus = max(facr, min(facl, facgus))
                quot = max(quot, facgus)
                hnew = h / quot
            hacc = h
            erracc = max(1e-2, err)
            xold = x
            hold = h
            x = xph
            for i in range(N):
                y[i] += Z3[i]
                z2i = Z2[i]
                z1i = Z1[i]
                cont[1, i] = (z2i - Z3[i]) / C2M1
                ak = (z1i - z2i) / C1MC2
                acont3 = z1i / C1
                acont3 = (ak - acont3) / C2
                cont[2, i] = (ak - cont[1, i]) / C1M1
                cont[3, i] = cont[2, i] - acont3
                cont[0, i] = y[i]
            # stroke event on the collocation polynomial
            if use_stroke:
                g_new = _stroke_margin(y, b, p, stroke, Rs, legs)
                if g_new < 0.0 and g_old >= 0.0:
                    ta, tb = xold, x
                    ga, gb = g_old, g_new
                    side = 0
                    for _ in range(200):
                        tc = tb - gb * (tb - ta) / (gb - ga)
                        if not (ta < tc < tb):
                            tc = 0.5 * (ta + tb)
                        _dense(cont, tc, x, hold, ytmp)
                        gc = _stroke_margin(ytmp, b, p, stroke, Rs, legs)
                        if gc >= 0.0:
                            ta, ga = tc, gc
                            if side == -1:
                                gb *= 0.5
                            side = -1
                        else:
                            tb, gb = tc, gc
                            if side == 1:
                                ga *= 0.5
                            side = 1
                        if tb - ta <= 1e-14 * max(1.0, abs(tb)):
                            break
                    _dense(cont, tb, x, hold, ytmp)
                    _stroke_margin(ytmp, b, p, stroke, Rs, legs)
                    ev_leg = legs[0]
                    if m >= T.shape[0]:
                        T = _grow(T, m + 1)
                        Y = _grow(Y, m + 1)
                        CONT = _grow(CONT, m + 1)
                        ANCH = _grow(ANCH, m + 1)
                    T[m] = tb
                    Y[m, :] = ytmp
                    CONT[m, :, :] = cont
                    ANCH[m, 0] = x
                    ANCH[m, 1] = hold
                    m += 1
                    stats[7] = 0
                    status = EVENT
                    break
                g_old = g_new
            if m >= T.shape[0]:
                T = _grow(T, m + 1)
                Y = _grow(Y, m + 1)
                CONT = _grow(CONT, m + 1)
                ANCH = _grow(ANCH, m + 1)
            T[m] = x
            Y[m, :] = y
            CONT[m, :, :] = cont
            ANCH[m, 0] = x
            ANCH[m, 1] = hold
            m += 1
            for i in range(N):
                scal[i] = atol + rtol * abs(y[i])
            st = _f(x, y, u, b, p, prm, mode, y0f, info)
            nfev += 1
            if st != 0:
                stats[7] = st
                status = FAILED_RHS
                break
            hnew = min(abs(hnew), hmaxn)
            if reject:
                hnew = min(abs(hnew), abs(h))
            reject = False
            if last:
                hnext = hnew
                status = DONE
                break
            caljac = False
            if x + hnew / quot1 - t1 >= 0.0:
                h = t1 - x  # the last step ends on t1 (radau5.f: new LU for it)
                last = True
            else:
                qt = hnew / h
                if theta <= thet and qt >= quot1 and qt <= quot2:
                    continue  # same h, same LU, same J
                h = hnew
            if theta <= thet:
                need_dec = True
            else:
                need_jac = True
        else:
            # ---- step rejected
            reject = True
            last = False
            if first:
                h *= 0.1
            else:
                h = hnew
            if nacc >= 1:
                nrej += 1
            if caljac:
                need_dec = True
            else:
                need_jac = True
    stats[0] = nfev
    stats[1] = njev
    stats[2] = nstep
    stats[3] = nacc
    stats[4] = nrej
    stats[5] = ndec
    stats[6] = nsol
    stats[8] = hnext
    for i in range(N):
        for j in range(N):
            Jio[i, j] = J[i, j]
    return T[:m], Y[:m], CONT[:m], ANCH[:m], status, ev_leg
