"""``hd.identify``: the model's parameters from measured runs (docs/identification.md).

The two steps: (1) weighted least squares on the inverse dynamics
(:mod:`hexadyn.identification.inverse_ls`), with the identifiability analysis; (2) output-error
refinement of the identifiable parameters by replaying the runs through the compiled model
(:mod:`hexadyn.identification.output_error`), from step 1's estimate. The result
(:class:`~hexadyn.identification.result.IdentificationResult`) carries the estimates, 95 %
intervals, the unidentifiable combinations, residuals per leg, a validation on held-out runs
and the model with the estimates.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from hexadyn.errors import ParameterError, StateError
from hexadyn.identification.filtering import DEFAULT_CUTOFF, filter_run
from hexadyn.identification.inverse_ls import (
    MEMBER_WEIGHT,
    RANK_TOL,
    canonical_exact,
    identifiable_sets,
    inverse_dynamics_ls,
    merge_directions,
    weak_directions,
)
from hexadyn.identification.measurement import Measurement, as_measurement
from hexadyn.identification.output_error import output_error, replay_residuals
from hexadyn.identification.parameters import ParameterSpace, unit_of
from hexadyn.identification.result import IdentificationResult, describe_null

__all__ = ["identify"]

#: the two-sided 95 % quantile of the normal distribution
Z95 = 1.959963984540054


def _masks(model, runs, filtered):
    stroke = model.platform.stroke
    masks, flags = [], []
    for r, f in zip(runs, filtered, strict=True):
        m = f.valid.copy()
        if stroke is not None:
            inside = np.all(
                (r.leg_lengths >= stroke[:, 0]) & (r.leg_lengths <= stroke[:, 1]), axis=1
            )
            m &= inside
        masks.append(m)
        flags += r.flags(stroke)
    return masks, flags


def identify(
    model,
    runs: Sequence[Measurement | str] | Measurement | str,
    params: Sequence[str],
    *,
    method: str = "output-error",
    validation: Sequence[Measurement | str] | Measurement | str | None = None,
    cutoff: float = DEFAULT_CUTOFF,
    segment: float = 0.5,
    fixed_step: bool = True,
    rtol: float = 1e-8,
    max_iterations: int = 20,
    workers: int | None = None,
) -> IdentificationResult:
    """Estimate ``params`` of ``model`` from measured runs.

    Parameters
    ----------
    model : BondGraphModel
        The rig's model: geometry, and the values of every parameter not estimated (and the
        starting values of those estimated).
    runs : Measurement or CSV path, or a sequence of them
        Columns ``t, V1..V6 | F1..F6, L1..L6[, i1..i6]`` (:class:`Measurement`).
    params : names (:mod:`hexadyn.identification.parameters`), e.g. ``["m_p", "I_P", "Ra"]``
    method : "output-error" (steps 1 and 2, default) or "inverse-dynamics" (step 1 only)
    validation : held-out runs, replayed with the estimates (not used in the fit)
    cutoff : Hz, the zero-phase filter's cutoff (:mod:`hexadyn.identification.filtering`)
    segment : s, the length of the replayed segments of step 2
    fixed_step : the validation replays take fixed Radau IIA steps (one per sample, four
        with held inputs; default) or adaptive steps to ``rtol``; step 2's own replays are
        always fixed-step (its sensitivities follow those steps)
    max_iterations : the most Levenberg–Marquardt iterations of step 2
    workers : threads of step 2, each replaying a group of segments (default: the CPU
        count, at most 8)

    Returns
    -------
    IdentificationResult

    Raises
    ------
    ParameterError
        Unknown parameter names or method.
    StateError
        Runs without usable samples, bad files.
    """
    if method not in ("output-error", "inverse-dynamics"):
        raise ParameterError(f"method must be 'output-error' or 'inverse-dynamics', got {method!r}")
    if not (np.isfinite(segment) and segment > 0):
        raise ParameterError(f"segment = {segment!r} s must be a positive duration")
    space = ParameterSpace(model, params)
    runs = [as_measurement(r) for r in ([runs] if isinstance(runs, (str, Measurement)) else runs)]
    if not runs:
        raise StateError("give at least one measured run")
    if model.params.Kt is None or model.params.Ra is None or model.params.La is None:
        volt = [r.name for r in runs if r.mode == "voltage"]
        if volt:
            raise StateError(
                f"{volt[0]}: voltage inputs, but this rig has no DC motor constants (La, Ra, "
                "Kt); give the leg forces (F1..F6)"
            )
    filtered = [filter_run(model.platform, r, cutoff) for r in runs]
    masks, flags = _masks(model, runs, filtered)
    for f in flags:
        warnings.warn(f, stacklevel=2)
    step1 = inverse_dynamics_ls(space, model, runs, filtered, masks)
    values, cov, ident, est = (
        step1.values, step1.covariance, step1.identifiable, step1.estimable,
    )  # fmt: skip
    null, strength = list(step1.null), list(step1.null_strength)
    residuals = {"force" if k == "mech" else "voltage": v for k, v in step1.residual_rms.items()}
    step2 = None
    if method == "output-error" and est.any():
        start = values.copy()
        for v, sv in zip(null, strength, strict=True):
            if sv > RANK_TOL:  # a nearly open direction: its members start from the model
                members = np.abs(v) >= MEMBER_WEIGHT * np.abs(v).max()
                start[members] = space.start()[members]
        step2 = output_error(
            space, model, runs, filtered, masks, est, start, segment=segment,
            fixed=fixed_step, rtol=rtol, max_iterations=max_iterations, workers=workers,
        )  # fmt: skip
        values, cov = step2.values, step2.covariance
        residuals = {"L": step2.residual_rms["L"], "i": step2.residual_rms["i"]}
        # the replay's own rank test: directions the data leave open in step 2 as well
        sub = cov[np.ix_(est, est)]
        if not np.all(np.isfinite(sub)):
            ident = ident & ~est
    # the final covariance's own test: directions nearly open there as well (step 2 can find
    # one that step 1's noisier regressors hid)
    rel = space.scales(space.start())
    weak, weak_sv = weak_directions(cov / np.outer(rel, rel), est)
    null, strength = merge_directions(null, strength, weak, [max(v, 2 * RANK_TOL) for v in weak_sv])
    null = canonical_exact(null, strength)
    ident = ident & identifiable_sets(null, len(space.names), strength)[0]
    std = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    names = space.names
    unident = [
        describe_null(v, names, space.start(), sv) for v, sv in zip(null, strength, strict=True)
    ]
    # an interval wider than the parameter's own size: not determined, not even its sign
    # (the linearisation behind the interval does not hold that far either)
    size = rel
    for k, n in enumerate(names):
        if ident[k] and np.isfinite(std[k]) and Z95 * std[k] > size[k]:
            ident[k] = False
            unident.append(
                f"{n} (not determined: the 95 % half-width {Z95 * std[k]:.3g} {unit_of(n)} "
                f"exceeds its size {size[k]:.3g} {unit_of(n)})"
            )
    estimates = {n: float(v) for n, v in zip(names, values, strict=True)}
    intervals = {}
    for k, n in enumerate(names):
        if ident[k] and np.isfinite(std[k]):
            intervals[n] = (float(values[k] - Z95 * std[k]), float(values[k] + Z95 * std[k]))
        else:
            intervals[n] = (-np.inf, np.inf)
    ident2, _ = identifiable_sets(null, len(names), strength)
    unidentifiable_names = [n for n, ok in zip(names, ident2 & ident, strict=True) if not ok]
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(std, std)
    try:
        fitted = space.build(values)
    except ParameterError as exc:
        warnings.warn(f"the estimates leave a parameter's physical range: {exc}", stacklevel=2)
        fitted = None
    validation_rms = None
    if validation is not None:
        vruns = [
            as_measurement(r)
            for r in ([validation] if isinstance(validation, (str, Measurement)) else validation)
        ]
        vfilt = [filter_run(model.platform, r, cutoff) for r in vruns]
        vmasks, vflags = _masks(model, vruns, vfilt)
        flags += vflags
        validation_rms = {
            "estimated": replay_residuals(
                space, model, vruns, vfilt, vmasks, values, segment=segment, fixed=fixed_step
            ),
            "start": replay_residuals(
                space,
                model,
                vruns,
                vfilt,
                vmasks,
                space.start(),
                segment=segment,
                fixed=fixed_step,
            ),  # fmt: skip
        }
    return IdentificationResult(
        names=names,
        start=space.start(),
        values=values,
        covariance=cov,
        correlation=corr,
        estimates=estimates,
        intervals=intervals,
        identifiable=dict(zip(names, ident & ident2, strict=True)),
        unidentifiable=unident,
        unidentifiable_names=unidentifiable_names,
        step1=step1,
        step2=step2,
        residuals=residuals,
        validation=validation_rms,
        flags=flags,
        model=fitted,
        runs=runs,
        filtered=filtered,
        masks=masks,
        method=method,
    )
