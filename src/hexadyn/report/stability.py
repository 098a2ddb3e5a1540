"""The ``hexadyn reproduce`` section on stability: the papers' Table 1 beside the model, the
roots figure ([Y12] Fig. 11), workspace maps and the honest stability statement
(docs/model.md §11).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hexadyn.analysis.eigen import eigen_analysis, format_eigenvalue, potential_hessian
from hexadyn.analysis.scan import stability_grid
from hexadyn.analysis.table1 import TABLE1_NAMES, table1_comparison
from hexadyn.dynamics.model import BondGraphModel
from hexadyn.geometry.presets import preset
from hexadyn.plotting.stability import plot_roots, plot_table1_ranks, plot_workspace_maps

__all__ = ["report_section"]


def report_section(out_dir: str | Path, *, preset_name: str = "yildiz2012") -> str:
    """The ``hexadyn reproduce`` section: Table 1 against the papers, the roots figure, the
    workspace maps and the honest stability statement (hook ``section(out_dir) -> str`` of
    :data:`hexadyn.report.document.REPORT_SECTIONS`). Writes ``stability_*.png`` and
    ``stability_table1.csv`` into ``out_dir`` and returns Markdown."""
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = BondGraphModel(preset(preset_name))
    comp = table1_comparison(model)
    comp.to_csv(out / "stability_table1.csv")
    fig, _ = plot_roots(comp, labels=list(TABLE1_NAMES), paper=True, full=True)
    fig.savefig(out / "stability_roots.png", dpi=90)
    plt.close(fig)
    fig, _ = plot_table1_ranks(comp)
    fig.savefig(out / "stability_table1_ranks.png", dpi=90)
    axis = np.linspace(-0.1, 0.1, 41)
    grid_xy = stability_grid(model, x=axis, y=axis, full=True)
    fig, _ = plot_workspace_maps(grid_xy)
    fig.savefig(out / "stability_map_xy.png", dpi=90)
    plt.close(fig)
    grid_xz = stability_grid(model, x=axis, z=np.linspace(0.33, 0.47, 36), full=True)
    fig, _ = plot_workspace_maps(grid_xz)
    fig.savefig(out / "stability_map_xz.png", dpi=90)
    plt.close(fig)

    rows = []
    fev = comp.scan.full_eigenvalues
    for k, r in enumerate(comp.rows):
        pe = comp.paper_electrical[k]
        el = comp.electrical[k]
        rows.append(
            "| {} | ({:+.3f}, {:+.3f}, {:.3f}) | {} | {} ({}) | {:.3f} | {:.1f} … {:.1f}{} | {} |"
            .format(
                r.name,
                *r.position,
                " ".join(f"{v:.2f}" for v in comp.mechanical[k]),
                " ".join(f"{v:.2f}" for v in comp.paper_mechanical[k]),
                r.confidence,
                float(np.abs(comp.log_ratio[k]).max()),
                el.max(),
                el.min(),
                "" if pe is None else f" (paper {pe.max():.1f} … {pe.min():.1f})",
                " ".join(format_eigenvalue(v) for v in fev[k, :4]),
            )
        )  # fmt: skip
    home = eigen_analysis(model, model.platform.home)
    damped = BondGraphModel(preset("yildiz2012_damped"))
    dres = eigen_analysis(damped, damped.platform.home)
    H = np.linalg.eigvalsh(potential_hessian(model, model.platform.home))
    el_err = comp.electrical_rel_error()
    n_ws = len(grid_xy) + len(grid_xz)
    n_unst = int(np.sum(~grid_xy.open_loop_stable) + np.sum(~grid_xz.open_loop_stable))
    n_phi = int(np.sum(grid_xy.stable) + np.sum(grid_xz.stable))
    um = ", ".join(f"{format_eigenvalue(ev)} ({lab})" for ev, lab in home.unstable_modes)
    dum = ", ".join(f"{format_eigenvalue(ev)} ({lab})" for ev, lab in dres.unstable_modes)
    text = [
        "## Stability: Table 1, Fig. 11 and the open-loop saddle ([Y12] §2.3.4)",
        "",
        f"Preset `{preset_name}`. Φ is the papers' 12×12 state matrix over [ω, ṫ, i] at rest, "
        "pose frozen ([Y12] eq. 52, motor equation corrected; docs/model.md §11.1); the full "
        "linearisation adds the pose, [δt, δφ, ω, ṫ, i], at the holding equilibrium with "
        "constant holding voltages. Roots are sorted by magnitude and compared rank by rank "
        "with the papers' Table 1 (reconstruction and confidence: docs/model.md §13 item 19). "
        "Eigenvalues in s⁻¹.",
        "",
        "| pt | (x, y, z) m | model mechanical roots | paper (confidence) | max \\|log ratio\\| "
        "| model electrical | full linearisation, 4 largest |",
        "|---|---|---|---|---|---|---|",
        *rows,
        "",
        f"Mechanical roots: rms log(model/paper) = **{comp.rms_log_ratio:.4f}** over 84 roots, "
        f"max \\|log\\| = {comp.max_abs_log_ratio:.4f} (criteria: each ≤ 0.08, rms ≤ 0.035). "
        f"Electrical roots: max relative error {float(el_err.max()):.1e} at the "
        f"{int(el_err.count())} roots the papers print legibly (criterion 1 %). All 12 roots "
        "are real at every point (counted with multiplicity: P5 and P6 have exact doublets).",
        "",
        "![roots of Φ at the 14 points, with the papers' values and the full linearisation's "
        "pose modes](stability_roots.png)",
        "",
        "![model against Table 1, rank by rank, with the ±5 % band](stability_table1_ranks.png)",
        "",
        "**The honest stability statement.** The papers call the mechanism stable because Φ's "
        "eigenvalues are all negative. " + home.statement(),
        "",
        f"* At home the unstable modes of the full linearisation are {um} s⁻¹ (docs/model.md "
        "§11.3: +4.4 ×2 lateral sway, +2.8 yaw, +0.12 heave).",
        "* Why: the Hessian of U = V_grav − Σ F_i L_i at constant leg forces has eigenvalues "
        + ", ".join(f"{v:+.3g}" for v in H)
        + " (N/m for translations, N·m/rad for rotations, mixed here): six compressed legs "
        "under constant force buckle; back-EMF only damps the motion.",
        f"* `yildiz2012_damped` (R_θ = 1.719 N·m·s/rad) slows but does not remove it: {dum} "
        "s⁻¹ at home.",
        f"* Over the workspace maps below ({n_ws} reachable poses in two slices), Φ is stable at "
        f"{n_phi} and the full linearisation is unstable at {n_unst}. The papers' claim that "
        "the system 'goes to zero on both x and y axis from any start point' does not hold for "
        "a kinematically consistent model at constant voltage (docs/model.md §13 item 17).",
        "",
        "![workspace map, x–y slice at z = 0.4 m](stability_map_xy.png)",
        "",
        "![workspace map, x–z slice at y = 0](stability_map_xz.png)",
        "",
        "Data: `stability_table1.csv` (per point and rank: model, paper, log ratio). "
        "`hexadyn eig yildiz2012 --out DIR` reproduces this section's numbers.",
    ]
    return "\n".join(text)
