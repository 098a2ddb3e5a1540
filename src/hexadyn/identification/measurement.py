"""Measured runs: the leg lengths, the inputs (voltages or leg forces) and the currents.

A :class:`Measurement` holds one run sampled at times t (N,): the measured leg lengths
L (N, 6), m, the armature voltages V (N, 6), V, or the leg forces F (N, 6), N, and the
currents i (N, 6), A, where they were measured. A CSV file with the columns
``t, V1..V6 | F1..F6, L1..L6[, i1..i6]`` (the layout ``hexadyn simulate`` writes) is accepted
wherever a Measurement is (:func:`as_measurement`). Where a file has both V and F columns the
voltages are the input (``hexadyn simulate`` writes F = Kt i beside them).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hexadyn.errors import StateError
from hexadyn.identification.hold import detect_hold
from hexadyn.output_files import atomic_open

__all__ = ["Measurement", "as_measurement"]

#: samples at the run's largest |V| in a row that count as a saturated command
SATURATION_RUN = 5


def _array(name: str, value: ArrayLike, n: int | None) -> NDArray[np.float64]:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StateError(f"{name} must be numeric: {exc}") from exc
    if n is None:
        if a.ndim != 1:
            raise StateError(f"{name} must be a vector of sample times (N,), got {a.shape}")
    elif a.shape != (n, 6):
        raise StateError(f"{name} must have shape ({n}, 6) (N samples, six legs), got {a.shape}")
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        raise StateError(f"{name}: sample {bad[0][0]} is not finite")
    a.setflags(write=False)
    return a


class Measurement:
    """One measured run.

    Parameters
    ----------
    t : (N,) s, strictly increasing, N ≥ 20
    leg_lengths : (N, 6) m
    voltages : (N, 6) V, optional; or forces : (N, 6) N (exactly one of the two)
    currents : (N, 6) A, optional (voltage mode)
    name : a label for messages and tables
    hold : how the inputs act between two samples: "auto" (default: told from the currents'
        response, :func:`hexadyn.identification.hold.detect_hold`; "linear" where it cannot
        be told), "linear" (interpolated) or "zoh" (each sample held until the next, as a
        digital drive's command). ``hold_note`` says what was decided and why.

    Raises
    ------
    StateError
        Wrong shapes, non-finite samples, times not strictly increasing, neither or both
        input kinds, currents with force inputs.
    """

    def __init__(
        self,
        t: ArrayLike,
        leg_lengths: ArrayLike,
        voltages: ArrayLike | None = None,
        forces: ArrayLike | None = None,
        currents: ArrayLike | None = None,
        *,
        name: str = "run",
        hold: str = "auto",
    ) -> None:
        self.name = str(name)
        if hold not in ("auto", "linear", "zoh"):
            raise StateError(f"hold must be 'auto', 'linear' or 'zoh', got {hold!r}")
        self.t = _array("t", t, None)
        n = self.t.size
        if n < 20:
            raise StateError(f"{self.name}: a run needs at least 20 samples, got {n}")
        dt = np.diff(self.t)
        if not np.all(dt > 0):
            k = int(np.flatnonzero(dt <= 0)[0])
            raise StateError(
                f"{self.name}: times must increase strictly, t[{k + 1}] = {self.t[k + 1]} s "
                f"after t[{k}] = {self.t[k]} s"
            )
        self.leg_lengths = _array("leg_lengths", leg_lengths, n)
        if (voltages is None) == (forces is None):
            raise StateError(f"{self.name}: give the voltages or the leg forces (exactly one)")
        self.voltages = None if voltages is None else _array("voltages", voltages, n)
        self.forces = None if forces is None else _array("forces", forces, n)
        if currents is not None and forces is not None:
            raise StateError(f"{self.name}: currents go with voltage inputs, not with leg forces")
        self.currents = None if currents is None else _array("currents", currents, n)
        if hold == "auto":
            found = detect_hold(self.t, self.leg_lengths, self.voltages, self.currents)
            self.hold = found.hold or "linear"
            self.hold_note = found.note + ("" if found.hold else "; linear assumed")
        else:
            self.hold = hold
            self.hold_note = (
                f"inputs {'held' if hold == 'zoh' else 'linear'} between samples (given)"
            )

    # ------------------------------------------------------------------ properties
    @property
    def mode(self) -> str:
        """The input kind: "voltage" or "force"."""
        return "voltage" if self.voltages is not None else "force"

    @property
    def inputs(self) -> NDArray[np.float64]:
        """(N, 6) the voltages (V) or leg forces (N)."""
        return self.voltages if self.voltages is not None else self.forces

    @property
    def duration(self) -> float:
        """s."""
        return float(self.t[-1] - self.t[0])

    @property
    def sample_period(self) -> float:
        """The median sample period, s."""
        return float(np.median(np.diff(self.t)))

    def __len__(self) -> int:
        return int(self.t.size)

    def __repr__(self) -> str:
        extra = ", currents" if self.currents is not None else ""
        return (
            f"Measurement({self.name!r}, {len(self)} samples over {self.duration:.4g} s, "
            f"{self.mode} inputs{extra})"
        )

    def window(self, start: int, stop: int, name: str | None = None) -> Measurement:
        """The samples [start, stop) as a new Measurement."""
        sl = slice(start, stop)
        return Measurement(
            self.t[sl],
            self.leg_lengths[sl],
            None if self.voltages is None else self.voltages[sl],
            None if self.forces is None else self.forces[sl],
            None if self.currents is None else self.currents[sl],
            name=name or f"{self.name}[{start}:{stop}]",
            hold=self.hold,
        )

    # ------------------------------------------------------------------ checks
    def flags(self, stroke: NDArray[np.float64] | None) -> list[str]:
        """What makes this run unfit for the model: samples outside the legs' strokes
        (``stroke`` (6, 2) m, inclusive) and a saturated input (the largest |u| of a leg held
        for :data:`SATURATION_RUN` samples or more in a row). One sentence each."""
        out = []
        if stroke is not None:
            lo, hi = stroke[:, 0], stroke[:, 1]
            outside = (self.leg_lengths < lo) | (self.leg_lengths > hi)
            if outside.any():
                k, leg = (int(v) for v in np.argwhere(outside)[0])
                n_out = int(outside.any(axis=1).sum())
                out.append(
                    f"{self.name}: leg {leg + 1} leaves its stroke "
                    f"[{lo[leg]:.6g}, {hi[leg]:.6g}] m at t = {self.t[k]:.6g} s "
                    f"({n_out} samples outside, not used)"
                )
        u = np.abs(self.inputs)
        unit = "V" if self.mode == "voltage" else "N"
        for leg in range(6):
            top = u[:, leg].max()
            if top == 0.0:
                continue
            at = u[:, leg] >= top * (1.0 - 1e-9)
            run = _longest_run(at)
            if run >= SATURATION_RUN:
                out.append(
                    f"{self.name}: the input of leg {leg + 1} stays at its largest magnitude "
                    f"{top:.6g} {unit} for {run} samples: saturated"
                )
        return out

    # ------------------------------------------------------------------ files
    @classmethod
    def from_csv(cls, path: str | Path, *, hold: str = "auto") -> Measurement:
        """Read ``t, V1..V6 | F1..F6, L1..L6[, i1..i6]`` (a header row; extra columns are
        ignored). Raises StateError naming the file and the missing columns."""
        p = Path(path)
        try:
            with p.open(newline="", encoding="utf-8-sig") as fh:
                rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
        except OSError as exc:
            raise StateError(f"cannot read measurement file {str(path)!r}: {exc.strerror}") from exc
        except UnicodeDecodeError as exc:
            raise StateError(
                f"{path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start})"
            ) from exc
        except csv.Error as exc:
            raise StateError(f"{path}: not a CSV table ({exc})") from exc
        if len(rows) < 2:
            raise StateError(f"{path}: needs a header row and data rows")
        header = [h.strip() for h in rows[0]]
        twice = sorted({h for h in header if h and header.count(h) > 1})
        if twice:
            raise StateError(f"{path}: column(s) {', '.join(twice)} appear more than once")
        col = {h: k for k, h in enumerate(header)}

        def group(prefix: str) -> list[str]:
            return [f"{prefix}{i}" for i in range(1, 7)]

        has = {p_: all(c in col for c in group(p_)) for p_ in ("V", "F", "L", "i")}
        missing = [c for c in ["t", *group("L")] if c not in col]
        if missing or not (has["V"] or has["F"]):
            need = missing + ([] if has["V"] or has["F"] else ["V1..V6 or F1..F6"])
            raise StateError(
                f"{path}: missing column(s) {', '.join(need)} (expected t, V1..V6 | F1..F6, "
                "L1..L6[, i1..i6])"
            )
        names = ["t", *group("L"), *group("V" if has["V"] else "F")]
        if has["V"] and has["i"]:
            names += group("i")
        idx = [col[c] for c in names]
        try:
            a = np.array([[float(r[j]) for j in idx] for r in rows[1:]])
        except (IndexError, ValueError) as exc:
            raise StateError(f"{path}: a data row is not numeric or too short ({exc})") from exc
        kw: dict[str, Any] = {"voltages" if has["V"] else "forces": a[:, 7:13]}
        if has["V"] and has["i"]:
            kw["currents"] = a[:, 13:19]
        return cls(a[:, 0], a[:, 1:7], name=p.stem, hold=hold, **kw)

    def to_csv(self, path: str | Path) -> Path:
        """Write the run as ``t, L1..L6, V1..V6 | F1..F6[, i1..i6]`` (atomic)."""
        head = ["t", *(f"L{i}" for i in range(1, 7))]
        head += [f"{'V' if self.mode == 'voltage' else 'F'}{i}" for i in range(1, 7)]
        cols = [self.t[:, None], self.leg_lengths, self.inputs]
        if self.currents is not None:
            head += [f"i{i}" for i in range(1, 7)]
            cols.append(self.currents)
        data = np.hstack(cols)
        with atomic_open(Path(path)) as fh:
            w = csv.writer(fh)
            w.writerow(head)
            for row in data:
                w.writerow([repr(float(v)) for v in row])
        return Path(path)


def _longest_run(mask: NDArray[np.bool_]) -> int:
    best = cur = 0
    for m in mask:
        cur = cur + 1 if m else 0
        best = max(best, cur)
    return best


def as_measurement(run: Measurement | str | Path) -> Measurement:
    """A Measurement, or one read from a CSV path (:meth:`Measurement.from_csv`)."""
    if isinstance(run, Measurement):
        return run
    if isinstance(run, (str, Path)):
        return Measurement.from_csv(run)
    raise StateError(f"a run must be a hexadyn.Measurement or a CSV path, got {type(run).__name__}")
