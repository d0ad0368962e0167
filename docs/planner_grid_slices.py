"""The README's figure of corner slices of the planner grid (docs/planner-grid-slices.png).

    python docs/planner_grid_slices.py MF52_DIR MF_SIMPLE_DIR OUT.png

Each DIR is the --out folder of `gggv sweep --model ... --v 10:90:9 --gz 4.9:34.3:7
--ax -30:20:26`; the figure reads its gggv.csv (needs matplotlib).
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SLICES = [(10, 4.9), (10, 34.3), (50, 19.6), (90, 4.9), (90, 34.3)]


def rows(folder):
    with open(f"{folder}/gggv.csv") as f:
        return list(csv.DictReader(f))


def main(mf52, mfs, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, (name, folder) in zip(axes, [("ocd-mf52", mf52), ("ocd-mf-simple", mfs)]):
        runs = rows(folder)
        for v, gz in SLICES:
            pts = sorted(
                (float(r["ax_mps2"]), float(r["ay_max_mps2"]), r["status"])
                for r in runs
                if abs(float(r["v_mps"]) - v) < 1e-9
                and abs(float(r["gz_mps2"]) - gz) < 1e-9
                and r["status"] in ("understeer", "oversteer")
            )
            if not pts:
                continue
            (line,) = ax.plot([p[1] for p in pts], [p[0] for p in pts], ".-",
                              label=f"v {v} m/s, g̃ {gz} m/s²")
            over = [p for p in pts if p[2] == "oversteer"]
            ax.plot([p[1] for p in over], [p[0] for p in over], "x",
                    color=line.get_color(), ms=7)
        ax.set_title(f"{name}: planner-grid corner slices (x: oversteer)", fontsize=11)
        ax.set_xlabel("a_y,max = a_y cosβ − a_x sinβ [m/s²]")
        ax.set_ylabel("a_x [m/s²]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    main(*sys.argv[1:4])
