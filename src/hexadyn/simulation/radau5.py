"""A compiled Radau IIA (order 5) integrator, generic over a compiled right-hand side.

E. Hairer and G. Wanner's RADAU5 (*Solving Ordinary Differential Equations II*, 2nd ed.,
Springer 1996, §IV.8; their Fortran code radau5.f, RADCOR and ESTRAD) for y' = f(t, y):
three-stage Radau IIA collocation, simplified Newton on the transformed stage system (one
real and one complex n × n LU), the embedded error estimate (second solve after a first or
rejected step), Gustafsson's predictive step control, Jacobian reuse while the Newton
contraction θ is small, continuous output by the collocation polynomial, and events located
on it by the Illinois method. (It replaced a port wired to the papers' model; on the
papers' scenarios it gave the same steps, bitwise, before that port was removed.)

The problem enters as numba first-class functions of explicit signatures
(:mod:`hexadyn.simulation.radau5_tableau`); :func:`radau5` is compiled once with an explicit
signature and cached on disk, so one compiled integrator serves every model. Each function
gets ``data`` (float64 (k,)), the model's packed parameters and inputs, untouched:

* ``RHS_SIG`` ``int64(t, y (n,), data, dydt (n,))``: fill dydt; return 0 or a failure code
  (passed through; in a Newton stage it halves the step, as radau5.f's IRTRN < 0);
* ``JAC_SIG`` ``int64(t, y, data, J (n, n))``: ∂f/∂y (J zeroed before each call); or
  radau5.f's forward differences (``fd_jac``);
* ``EVENT_SIG`` ``int64(t, y, data, g (n_events,))``: event k fires where g_k crosses zero
  in its direction (−1: from ≥ 0 to < 0, +1: from ≤ 0 to > 0, 0: either) within an
  accepted step; a terminal one ends the run there (a leg leaving its stroke), others are
  recorded. ``NO_EVENTS`` fills nothing.

Kept from the model port, as arguments: the Jacobian is reused while θ ≤ ``thet`` (0.1;
radau5.f 0.001, its advice for expensive Jacobians), and with ``fresh_exit`` Newton stops
after one iteration only with a fresh Jacobian; ``thet=0.001, fresh_exit=False`` gives
radau5.f's own steps and counts. Also: a Newton failure counts as a rejected step, f is
evaluated at the end point, NSOL counts the error estimate's solves too. ``fixed``: the
constant step h0 (the last one ends on t1), no error estimate, a new Jacobian when Newton
fails with an old one and FAILED_STEP when it fails with a fresh one.

:func:`solve_radau5` (:mod:`hexadyn.simulation.radau5_solve`) is the keyword-friendly entry.
"""

from __future__ import annotations

import math

import numpy as np

from hexadyn._jit import jit_sig
from hexadyn.simulation import radau5_tableau as _tab
from hexadyn.simulation.radau5_tableau import (  # noqa: F401 - the integrator's public names
    DONE,
    EVENT,
    EVENT_SIG,
    FAILED_RHS,
    FAILED_STEP,
    JAC_SIG,
    MAX_STEPS,
    NO_EVENTS,
    NO_JAC,
    RADAU5_ARGS,
    RHS_SIG,
    STATUS,
    dense_eval,
)

C1, C2, C1M1, C2M1, C1MC2 = _tab.C1, _tab.C2, _tab.C1M1, _tab.C2M1, _tab.C1MC2
DD1, DD2, DD3, U1, ALPH, BETA = _tab.DD1, _tab.DD2, _tab.DD3, _tab.U1, _tab.ALPH, _tab.BETA
T11, T12, T13, T21, T22, T23, T31 = (
    _tab.T11, _tab.T12, _tab.T13, _tab.T21, _tab.T22, _tab.T23, _tab.T31,
)  # fmt: skip
TI11, TI12, TI13, TI21, TI22, TI23, TI31, TI32, TI33 = (
    _tab.TI11, _tab.TI12, _tab.TI13, _tab.TI21, _tab.TI22, _tab.TI23, _tab.TI31, _tab.TI32,
    _tab.TI33,
)  # fmt: skip


@jit_sig(RADAU5_ARGS)
def radau5(
    fun, jac, events, t0, t1, y0, data, rtol_in, atol_in, h0, hmax, max_steps,
    ev_dir, ev_term, jac0, have_jac, thet, fresh_exit, fd_jac, fixed,
):  # fmt: skip
    """Integrate y' = fun(t, y, data) from t0 to t1 > t0 (Hairer & Wanner 1996, §IV.8).

    Parameters
    ----------
    fun, jac, events : compiled functions of :data:`RHS_SIG`, :data:`JAC_SIG`,
        :data:`EVENT_SIG` (:data:`NO_EVENTS` for none; any JAC_SIG function with fd_jac)
    t0, t1 : the interval; y0 (n,) the initial state; data (k,) passed to the functions
    rtol_in, atol_in : scalar tolerances as radau5.f's RTOL, ATOL (transformed as there)
    h0 : initial step (≤ 0: 1e-6); with ``fixed`` the constant step
    hmax : the largest step; max_steps : the most step attempts
    ev_dir, ev_term : (n_events,) direction (−1, 0, +1) and terminal flag (0/1) per event
    jac0, have_jac : with have_jac the Jacobian (n, n) to start from (a continued run)
    thet : reuse the Jacobian while the Newton contraction θ ≤ thet (radau5.f WORK(3))
    fresh_exit : Newton stops after one iteration only with a fresh Jacobian
    fd_jac : forward-difference Jacobian (jac unused); fixed : constant step h0

    Returns
    -------
    status : DONE, EVENT, FAILED_STEP, FAILED_RHS or MAX_STEPS
    T (m,), Y (m, n) : t0 and the accepted step ends (a terminal event's row last)
    CONT (m, 4, n), ANCH (m, 2) : row k ≥ 1 the collocation polynomial of (T[k−1], T[k]],
        to evaluate with x, hold = ANCH[k] (:func:`dense_eval`)
    TE (q,), YE (q, n), IE (q,) : the events found, in time order (a terminal one last)
    counts (8,) : NFCN, NJAC, NDEC, NACCPT, NREJCT, NSTEP, NSOL and the failing status
    h_next : the step proposed for a continuation; J (n, n) : the last Jacobian
    """
    n = y0.shape[0]
    n_ev = ev_dir.shape[0]
    nit = _tab.NIT
    uround = _tab.UROUND
    # tolerance transformation of radau5.f
    expm = 2.0 / 3.0
    quot = atol_in / rtol_in
    rtol = 0.1 * rtol_in**expm
    atol = rtol * quot
    fnewt = max(10.0 * uround / rtol, min(0.03, rtol**0.5))
    safe = _tab.SAFE
    facl = _tab.FACL
    facr = _tab.FACR
    quot1 = _tab.QUOT1
    quot2 = _tab.QUOT2
    cfac = safe * (1 + 2 * nit)
    hmaxn = min(abs(hmax), abs(t1 - t0))

    cap = 32
    T = np.empty(cap)
    Y = np.empty((cap, n))
    CONT = np.zeros((cap, 4, n))
    ANCH = np.zeros((cap, 2))
    T[0] = t0
    _tab.set_row(Y, 0, y0)
    m = 1
    TE = np.empty(4)
    YE = np.empty((4, n))
    IE = np.empty(4, dtype=np.int64)
    q = 0
    counts = np.zeros(8, dtype=np.int64)

    y = y0.copy()
    y0f = np.empty(n)  # f(x, y)
    scal = np.empty(n)
    Z1 = np.zeros(n)
    Z2 = np.zeros(n)
    Z3 = np.zeros(n)
    F1 = np.zeros(n)
    F2 = np.zeros(n)
    F3 = np.zeros(n)
    A1 = np.empty(n)
    A2 = np.empty(n)
    A3 = np.empty(n)
    cont = np.zeros((4, n))
    J = np.zeros((n, n))
    E1 = np.empty((n, n))
    E2 = np.empty((n, n), dtype=np.complex128)
    ip1 = np.empty(n, dtype=np.int64)
    ip2 = np.empty(n, dtype=np.int64)
    bc = np.empty(n, dtype=np.complex128)
    ytmp = np.empty(n)
    g_old = np.zeros(n_ev)
    g_new = np.zeros(n_ev)
    gtmp = np.zeros(n_ev)
    cand_t = np.empty(n_ev)
    cand_k = np.empty(n_ev, dtype=np.int64)

    nfev = 0
    njev = 0
    nstep = 0
    nacc = 0
    nrej = 0
    ndec = 0
    nsol = 0

    st = fun(t0, y, data, y0f)
    nfev += 1
    if st == 0 and n_ev > 0:
        st = events(t0, y, data, g_old)
    if st != 0:
        counts[0] = nfev
        counts[7] = st
        return FAILED_RHS, T[:m], Y[:m], CONT[:m], ANCH[:m], TE[:q], YE[:q], IE[:q], counts, h0, J
    for i in range(n):
        scal[i] = atol + rtol * abs(y[i])
    # initial step
    h = h0
    if h <= 0.0:
        h = 1e-6
    hfix = h
    if not fixed:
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
    h_dec = -1.0  # the h of the current LU (fixed mode)

    need_jac = True
    if have_jac:
        for i in range(n):
            for j in range(n):
                J[i, j] = jac0[i, j]
        need_jac = False
    need_dec = True
    hnext = h
    while True:
        if need_jac:
            if fd_jac:
                st = _tab.fd_jacobian(fun, x, y, data, y0f, J, ytmp)
                nfev += n
            else:
                for i in range(n):
                    for j in range(n):
                        J[i, j] = 0.0
                st = jac(x, y, data, J)
            njev += 1
            if st != 0:
                counts[7] = st
                status = FAILED_RHS
                break
            caljac = True
            need_jac = False
            need_dec = True
        if need_dec:
            fac1 = U1 / h
            alphn = ALPH / h
            betan = BETA / h
            for i in range(n):
                for j in range(n):
                    E1[i, j] = -J[i, j]
                    E2[i, j] = -J[i, j]
                E1[i, i] += fac1
                E2[i, i] += complex(alphn, betan)
            ok1 = _tab.lu_factor(E1, ip1)
            ok2 = _tab.lu_factor(E2, ip2)
            ndec += 1
            need_dec = False
            h_dec = h
            if not (ok1 and ok2):
                # singular iteration matrix: halve the step
                h *= 0.5
                reject = True
                last = False
                need_dec = True
                if fixed or abs(h) < 1e-14 * max(1.0, abs(x)):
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
            for i in range(n):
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
            for i in range(n):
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
        hhfac = 1.0
        while True:
            if newt >= nit:
                newton_ok = False
                break
            for i in range(n):
                ytmp[i] = y[i] + Z1[i]
            st = fun(x + C1 * h, ytmp, data, A1)
            if st == 0:
                for i in range(n):
                    ytmp[i] = y[i] + Z2[i]
                st = fun(x + C2 * h, ytmp, data, A2)
            if st == 0:
                for i in range(n):
                    ytmp[i] = y[i] + Z3[i]
                st = fun(xph, ytmp, data, A3)
            nfev += 3
            if st != 0:
                # a stage left the rhs's domain: treat as a Newton failure
                newton_ok = False
                break
            newt += 1
            fac1 = U1 / h
            alphn = ALPH / h
            betan = BETA / h
            for i in range(n):
                a1, a2, a3 = A1[i], A2[i], A3[i]
                g1 = TI11 * a1 + TI12 * a2 + TI13 * a3
                g2 = TI21 * a1 + TI22 * a2 + TI23 * a3
                g3 = TI31 * a1 + TI32 * a2 + TI33 * a3
                A1[i] = g1 - F1[i] * fac1
                s2 = -F2[i]
                s3 = -F3[i]
                A2[i] = g2 + s2 * alphn - s3 * betan
                A3[i] = g3 + s3 * alphn + s2 * betan
            _tab.lu_solve(E1, ip1, A1)
            for i in range(n):
                bc[i] = complex(A2[i], A3[i])
            _tab.lu_solve(E2, ip2, bc)
            for i in range(n):
                A2[i] = bc[i].real
                A3[i] = bc[i].imag
            nsol += 1
            dyno = 0.0
            for i in range(n):
                dyno += (A1[i] / scal[i]) ** 2 + (A2[i] / scal[i]) ** 2 + (A3[i] / scal[i]) ** 2
            dyno = math.sqrt(dyno / (3 * n))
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
                    if dyth >= 1.0 and not fixed:  # too slow: a smaller h (not fixed)
                        qnewt = max(1e-4, min(20.0, dyth))
                        hhfac = 0.8 * qnewt ** (-1.0 / (4.0 + nit - 1 - newt))
                        restart = True
                        break
                else:
                    newton_ok = False
                    break
            dynold = max(dyno, uround)
            for i in range(n):
                F1[i] += A1[i]
                F2[i] += A2[i]
                F3[i] += A3[i]
                Z1[i] = T11 * F1[i] + T12 * F2[i] + T13 * F3[i]
                Z2[i] = T21 * F1[i] + T22 * F2[i] + T23 * F3[i]
                Z3[i] = T31 * F1[i] + F2[i]
            # with a Jacobian from an earlier step the contraction of this step is measured
            # (≥ 2 iterations) before the carried-over faccon is trusted (fresh_exit)
            if faccon * dyno <= fnewt and (newt >= 2 or caljac or not fresh_exit):
                break
        if fixed and not newton_ok:
            if caljac:
                counts[7] = st
                status = FAILED_STEP
                break
            need_jac = True  # retry the step with a fresh Jacobian
            continue
        if restart:
            h *= hhfac
            reject = True
            last = False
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
                counts[7] = st
                status = FAILED_STEP
                break
            continue
        err = 0.0
        if not fixed:
            # error estimate (ESTRAD)
            hee1 = DD1 / h
            hee2 = DD2 / h
            hee3 = DD3 / h
            for i in range(n):
                f2 = hee1 * Z1[i] + hee2 * Z2[i] + hee3 * Z3[i]
                A2[i] = f2
                A1[i] = f2 + y0f[i]
            _tab.lu_solve(E1, ip1, A1)
            nsol += 1
            for i in range(n):
                err += (A1[i] / scal[i]) ** 2
            err = max(math.sqrt(err / n), 1e-10)
            if err >= 1.0 and (first or reject):
                for i in range(n):
                    ytmp[i] = y[i] + A1[i]
                st = fun(x, ytmp, data, A3)
                nfev += 1
                if st == 0:
                    for i in range(n):
                        A1[i] = A3[i] + A2[i]
                    _tab.lu_solve(E1, ip1, A1)
                    nsol += 1
                    err = 0.0
                    for i in range(n):
                        err += (A1[i] / scal[i]) ** 2
                    err = max(math.sqrt(err / n), 1e-10)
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
            for i in range(n):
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
            if n_ev > 0:
                # events on the collocation polynomial of this step
                st = events(x, y, data, g_new)
                if st != 0:
                    counts[7] = st
                    status = FAILED_RHS
                    break
                nc, st = _tab.locate_events(
                    events, data, ev_dir, g_old, g_new, xold, x, hold, cont, ytmp, gtmp,
                    cand_t, cand_k,
                )  # fmt: skip
                if st != 0:
                    counts[7] = st
                    status = FAILED_RHS
                    break
                for c in range(nc):
                    if q >= TE.shape[0]:
                        TE = _tab.grow(TE, q + 1)
                        YE = _tab.grow(YE, q + 1)
                        IE = _tab.grow(IE, q + 1)
                    TE[q] = cand_t[c]
                    IE[q] = cand_k[c]
                    _tab.dense_point(cont, cand_t[c], x, hold, ytmp)
                    _tab.set_row(YE, q, ytmp)
                    q += 1
                    if ev_term[cand_k[c]] != 0:
                        status = EVENT
                        break
                if status == EVENT:
                    T, Y, CONT, ANCH = _tab.grow_steps(T, Y, CONT, ANCH, m)
                    T[m] = TE[q - 1]
                    _tab.set_row(Y, m, YE[q - 1])
                    _tab.set_block(CONT, m, cont)
                    ANCH[m, 0] = x
                    ANCH[m, 1] = hold
                    m += 1
                    counts[7] = 0
                    break
                for k in range(n_ev):
                    g_old[k] = g_new[k]
            T, Y, CONT, ANCH = _tab.grow_steps(T, Y, CONT, ANCH, m)
            T[m] = x
            _tab.set_row(Y, m, y)
            _tab.set_block(CONT, m, cont)
            ANCH[m, 0] = x
            ANCH[m, 1] = hold
            m += 1
            for i in range(n):
                scal[i] = atol + rtol * abs(y[i])
            st = fun(x, y, data, y0f)
            nfev += 1
            if st != 0:
                counts[7] = st
                status = FAILED_RHS
                break
            if fixed:
                if last:
                    hnext = hfix
                    status = DONE
                    break
                caljac = False
                if x + hfix * 1.0001 - t1 >= 0.0:
                    h = t1 - x
                    last = True
                else:
                    h = hfix
                if theta > thet:
                    need_jac = True
                elif h != h_dec:
                    need_dec = True
                continue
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
    counts[0] = nfev
    counts[1] = njev
    counts[2] = ndec
    counts[3] = nacc
    counts[4] = nrej
    counts[5] = nstep
    counts[6] = nsol
    return status, T[:m], Y[:m], CONT[:m], ANCH[:m], TE[:q], YE[:q], IE[:q], counts, hnext, J
