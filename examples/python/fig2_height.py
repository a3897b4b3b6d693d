"""Fig. 2 of the paper from Python: the asymptotic filling height h_inf against the mesh
size l, log-log, with the power-law fit h_inf ~ l^alpha (paper: alpha = 0.327).

    pip install ./python matplotlib
    python examples/python/fig2_height.py                 # writes runs/fig2_python/fig2_height.png

It runs the small sweep examples/python/fig2_sweep.ron with crumble.sweep (finished runs
are skipped on a second call), fits it with crumble.analyse (which returns analysis.json
as a dict: h_inf per run from the exponential relaxation of each run's height, the mean
over seeds per mesh, and crumble's fit of alpha), and draws it with matplotlib. The
straight line is a second, independent fit done here with numpy (least squares of
log h_inf on log l over the per-mesh means), which must agree with crumble's alpha.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed: the figure goes to a PNG
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import crumble  # noqa: E402

HERE = Path(__file__).resolve().parent
PAPER_ALPHA = 0.327


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sweep", type=Path, default=HERE / "fig2_sweep.ron")
    ap.add_argument("--out", type=Path, default=Path("runs/fig2_python"))
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()

    done = crumble.sweep(args.sweep, args.out, jobs=args.jobs)
    print(f"sweep: {len(done['ran'])} runs done, {len(done['skipped'])} finished already")
    a = crumble.analyse(args.out)["offlattice"]

    per_mesh = [m for m in a["per_mesh"] if m["h_inf"]["value"] is not None]
    l = np.array([m["mesh"] for m in per_mesh])
    h = np.array([m["h_inf"]["value"] for m in per_mesh])
    se = np.array([m["h_inf"]["se"] or 0.0 for m in per_mesh])
    runs = [(r["mesh"], r["h_inf"]) for r in a["runs"] if r.get("h_inf") is not None]

    # The independent fit: ordinary least squares on the logs of the per-mesh means.
    slope, intercept = np.polyfit(np.log(l), np.log(h), 1)
    alpha = a["quantities"]["alpha"]
    print(f"alpha (numpy fit, per-mesh means): {slope:.3f}")
    print(f"alpha (crumble analyse): {alpha['value']:.3f} ± {alpha['se']:.3f} ({alpha['fit_range']})")
    print(f"alpha (paper): {PAPER_ALPHA}")

    fig, ax = plt.subplots(figsize=(5.5, 4.2), dpi=120)
    ax.scatter(*zip(*runs), s=12, color="0.6", label="runs (each seed)", zorder=2)
    ax.errorbar(l, h, yerr=se, fmt="o", color="C0", capsize=3,
                label="mean over seeds ± se", zorder=3)
    ll = np.geomspace(l.min() / 1.2, l.max() * 1.2, 50)
    ax.plot(ll, np.exp(intercept) * ll ** slope, color="C1",
            label=f"fit: α = {slope:.3f} (crumble: {alpha['value']:.3f})")
    # The paper's slope, through the geometric mean of the points (it gives no prefactor).
    centre_l, centre_h = np.exp(np.log(l).mean()), np.exp(np.log(h).mean())
    ax.plot(ll, centre_h * (ll / centre_l) ** PAPER_ALPHA, color="k", ls="--", lw=1, label=f"paper: α = {PAPER_ALPHA} (slope only)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mesh size l (mean radii)")
    ax.set_ylabel("h∞ (mean radii)")
    ax.set_title(f"Fig. 2: asymptotic filling height\n{a['system']}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = args.out / "fig2_height.png"
    fig.savefig(png)
    print(f"figure: {png}")


if __name__ == "__main__":
    main()
