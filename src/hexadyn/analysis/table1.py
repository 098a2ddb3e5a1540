"""The papers' Table 1 ([Y12] Table 1, Figs. 10–11) as data and the model beside it.

:func:`table1_rows` holds the 14 workspace points P1 … P14 with the papers' printed roots
(reconstructed from a garbled PDF extraction; docs/model.md §13 item 19 says how the roots
were read); :func:`table1_comparison` computes Φ's eigenvalues and the full linearisation
at those points and compares rank by rank.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hexadyn.analysis.eigen import format_eigenvalue, stability_statement
from hexadyn.analysis.scan import StabilityScan, stability_scan
from hexadyn.pose import Pose

__all__ = [
    "TABLE1_NAMES",
    "Table1Comparison",
    "Table1Row",
    "table1_comparison",
    "table1_points",
    "table1_poses",
    "table1_rows",
]

#: the papers' point names, in Table 1 order
TABLE1_NAMES: tuple[str, ...] = tuple(f"P{k}" for k in range(1, 15))


@dataclass(frozen=True)
class Table1Row:
    """One row of the papers' Table 1 ([Y12] Table 1; how it was read: docs/model.md §13
    item 19).

    Attributes
    ----------
    name : str
        "P1" … "P14".
    position : tuple of 3 float
        Platform COM (x, y, z), m; R = E at every point.
    mechanical : tuple of 6 float
        The paper's six slow (mechanical) roots, s⁻¹, sorted by increasing magnitude.
    electrical : tuple of 6 float or None
        The paper's six fast (electrical) roots, s⁻¹, by increasing magnitude; None where the
        garbled table does not give them.
    confidence : str
        "high", "medium" or "low": how sure the reconstruction of the row is.
    """

    name: str
    position: tuple[float, float, float]
    mechanical: tuple[float, ...]
    electrical: tuple[float, ...] | None
    confidence: str


_M1 = (-2.76, -2.78, -12.56, -26.03, -27.08, -28.37)
_M2 = (-2.59, -2.61, -12.56, -25.76, -27.37, -28.36)
_M3 = (-2.56, -2.73, -12.56, -25.57, -27.59, -28.34)
_M5 = (-2.23, -2.23, -10.68, -26.74, -26.74, -29.37)
_M6 = (-3.41, -3.41, -15.47, -26.46, -26.71, -26.71)
_M7 = (-2.29, -2.30, -11.16, -26.28, -27.07, -29.13)
_M8 = (-2.38, -2.39, -11.16, -26.13, -27.21, -29.12)
_M11 = (-3.06, -3.24, -14.47, -26.02, -27.03, -27.32)
_M12 = (-3.08, -3.22, -14.46, -25.83, -27.13, -27.41)

_TABLE1: tuple[Table1Row, ...] = (
    Table1Row(
        "P1",
        (0.05, 0.0, 0.40),
        _M1,
        (-6638.3, -6639.6, -6641.2, -6654.1, -6663.9, -6664.1),
        "low",
    ),
    Table1Row("P2", (0.0, 0.05, 0.40), _M2, None, "low"),
    Table1Row("P3", (-0.05, 0.0, 0.40), _M3, None, "low"),
    Table1Row("P4", (0.0, -0.05, 0.40), _M2, None, "low"),
    Table1Row(
        "P5",
        (0.0, 0.0, 0.45),
        _M5,
        (-6637.3, -6640.2, -6640.2, -6656.0, -6664.4, -6664.4),
        "high",
    ),
    Table1Row(
        "P6",
        (0.0, 0.0, 0.35),
        _M6,
        (-6640.2, -6640.2, -6640.2, -6651.2, -6663.2, -6663.2),
        "medium",
    ),
    Table1Row(
        "P7",
        (0.025, 0.025, 0.435),
        _M7,
        (-6637.5, -6639.7, -6640.8, -6655.5, -6664.3, -6664.3),
        "medium",
    ),
    Table1Row(
        "P8",
        (-0.025, 0.025, 0.435),
        _M8,
        (-6637.5, -6639.9, -6640.6, -6655.5, -6664.3, -6664.4),
        "medium",
    ),
    Table1Row("P9", (-0.025, -0.025, 0.435), _M8, None, "medium"),
    Table1Row("P10", (0.025, -0.025, 0.435), _M7, None, "medium"),
    Table1Row(
        "P11",
        (0.025, 0.025, 0.365),
        _M11,
        (-6639.4, -6639.8, -6640.9, -6652.2, -6663.6, -6663.6),
        "medium",
    ),
    Table1Row(
        "P12",
        (-0.025, 0.025, 0.365),
        _M12,
        (-6639.5, -6639.6, -6641.1, -6652.2, -6663.4, -6663.4),
        "medium",
    ),
    Table1Row("P13", (-0.025, -0.025, 0.365), _M12, None, "medium"),
    Table1Row("P14", (0.025, -0.025, 0.365), _M11, None, "medium"),
)


def table1_rows() -> tuple[Table1Row, ...]:
    """The papers' Table 1 as data: 14 rows with positions and the printed roots.

    The table is reconstructed from a garbled PDF extraction; ``confidence`` says how sure
    each row is. It is mirror-symmetric about y → −y (P7 = P10, P8 = P9, P11 = P14,
    P12 = P13), and the papers' electrical roots are only legible at seven points.
    """
    return _TABLE1


def table1_points() -> NDArray[np.float64]:
    """Positions (14, 3), m, of the papers' Table 1 points P1 … P14 (R = E).

    Examples
    --------
    >>> table1_points()[4]
    array([0.  , 0.  , 0.45])
    >>> table1_points().shape
    (14, 3)
    """
    return np.array([r.position for r in _TABLE1], dtype=float)


def table1_poses() -> Pose:
    """The 14 Table 1 points as a batched :class:`~hexadyn.Pose` (R = E)."""
    return Pose.identity(table1_points())


# --------------------------------------------------------------------------- comparison


@dataclass(frozen=True, eq=False)
class Table1Comparison:
    """The model's Table 1 beside the papers' (rows P1 … P14).

    Attributes
    ----------
    rows : tuple of Table1Row
    scan : StabilityScan, with the full linearisation
    mechanical : (14, 6) ndarray, the model's mechanical roots by increasing magnitude, s⁻¹
    paper_mechanical : (14, 6) ndarray
    log_ratio : (14, 6) ndarray, log(|model| / |paper|) same-rank
    electrical : (14, 6) ndarray, the model's electrical roots by increasing magnitude
    paper_electrical : list of (6,) ndarray or None
    """

    rows: tuple[Table1Row, ...]
    scan: StabilityScan
    mechanical: NDArray[np.float64]
    paper_mechanical: NDArray[np.float64]
    log_ratio: NDArray[np.float64]
    electrical: NDArray[np.float64]
    paper_electrical: list[NDArray[np.float64] | None]

    @property
    def rms_log_ratio(self) -> float:
        """rms of log(|model|/|paper|) over all 84 mechanical roots."""
        return float(np.sqrt(np.mean(self.log_ratio**2)))

    @property
    def max_abs_log_ratio(self) -> float:
        """Largest |log(|model|/|paper|)| over the 84 mechanical roots."""
        return float(np.abs(self.log_ratio).max())

    def electrical_rel_error(self) -> NDArray[np.float64]:
        """(14, 6) |model/paper − 1| of the electrical roots (masked where the paper has none)."""
        out = np.ma.masked_all((len(self.rows), 6))
        for k, pe in enumerate(self.paper_electrical):
            if pe is not None:
                out[k] = np.abs(self.electrical[k] / pe - 1.0)
        return out

    def table(self) -> str:
        """Text table: per point the model's and the papers' roots, log-ratios and the full
        linearisation's largest four eigenvalues."""
        lines = [
            "Table 1 ([Y12]): eigenvalues of Φ (pose frozen) at the 14 workspace points, "
            "model vs paper, s⁻¹",
            f"{'pt':<4} {'(x, y, z) m':<22} {'':<6} {'mechanical roots':<50} electrical roots",
        ]
        fev = self.scan.full_eigenvalues
        for k, r in enumerate(self.rows):
            pos = "({:+.3f}, {:+.3f}, {:.3f})".format(*r.position)
            m = " ".join(f"{v:7.2f}" for v in self.mechanical[k])
            e = " ".join(f"{v:8.1f}" for v in self.electrical[k])
            lines.append(f"{r.name:<4} {pos:<22} {'model':<6} {m:<50} {e}")
            pm = " ".join(f"{v:7.2f}" for v in self.paper_mechanical[k])
            pe = self.paper_electrical[k]
            pes = " ".join(f"{v:8.1f}" for v in pe) if pe is not None else "(not legible)"
            lines.append(f"{'':<4} {'(' + r.confidence + ')':<22} {'paper':<6} {pm:<50} {pes}")
            lr = " ".join(f"{v:+7.3f}" for v in self.log_ratio[k])
            top = " ".join(format_eigenvalue(v) for v in fev[k, :4]) if fev is not None else ""
            lines.append(f"{'':<4} {'':<22} {'log':<6} {lr:<50} full lin. top 4: {top}")
        el = self.electrical_rel_error()
        lines.append(
            f"mechanical: rms log(model/paper) = {self.rms_log_ratio:.4f}, max |log| = "
            f"{self.max_abs_log_ratio:.4f} (84 roots); electrical: max relative error "
            f"{float(el.max()):.2e} ({int(el.count())} roots with paper values)"
        )
        out = [r.name for r, ok in zip(self.rows, self.scan.in_workspace, strict=True) if not ok]
        if out:
            lines.append(f"outside this platform's workspace (strokes): {', '.join(out)}")
        lines.append(stability_statement(self.scan))
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> Path:
        """One row per point and root rank: model, paper, log-ratio (mechanical and
        electrical)."""
        path = Path(path)
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(
                ["point", "x", "y", "z", "cluster", "rank", "model", "paper", "log_ratio",
                 "confidence"]
            )  # fmt: skip
            for k, r in enumerate(self.rows):
                for j in range(6):
                    w.writerow(
                        [r.name, *r.position, "mechanical", j + 1,
                         f"{self.mechanical[k, j]:.6f}", f"{self.paper_mechanical[k, j]:.2f}",
                         f"{self.log_ratio[k, j]:.6f}", r.confidence]
                    )  # fmt: skip
                pe = self.paper_electrical[k]
                for j in range(6):
                    pv = "" if pe is None else f"{pe[j]:.1f}"
                    lr = "" if pe is None else f"{math.log(self.electrical[k, j] / pe[j]):.6e}"
                    w.writerow(
                        [r.name, *r.position, "electrical", j + 1,
                         f"{self.electrical[k, j]:.4f}", pv, lr, r.confidence]
                    )  # fmt: skip
        return path


def table1_comparison(model: Any) -> Table1Comparison:
    """Compute Φ's eigenvalues at the 14 Table 1 points and compare with the papers' values
    rank by rank (roots sorted by magnitude; docs/model.md §13 item 19)."""
    rows = table1_rows()
    scan = stability_scan(model, table1_poses(), full=True)
    mech = np.sort(np.abs(scan.mechanical_eigenvalues.real), axis=-1) * -1.0
    elec = np.sort(np.abs(scan.electrical_eigenvalues.real), axis=-1) * -1.0
    pm = np.array([r.mechanical for r in rows])
    pm = -np.sort(np.abs(pm), axis=-1)
    pe = [None if r.electrical is None else -np.sort(np.abs(np.array(r.electrical))) for r in rows]
    return Table1Comparison(
        rows=rows,
        scan=scan,
        mechanical=mech,
        paper_mechanical=pm,
        log_ratio=np.log(mech / pm),
        electrical=elec,
        paper_electrical=pe,
    )
