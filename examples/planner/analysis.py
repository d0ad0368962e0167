"""Analysis, figures and report of the planner pipeline (called by pipeline.py). Every number
in report.md and laptimes.csv is computed here from the files the pipeline wrote."""
import csv
import math
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G_EARTH = 9.81


def polar_xy(alpha, rho):
    return rho * np.cos(alpha), rho * np.sin(alpha)  # (a_y, a_x)


def diamond_curve(P, dia_fn, p, axmin, axmax, aymax):
    al = np.linspace(-np.pi / 2, np.pi / 2, 181)
    r = np.array([dia_fn(a, p, axmin, axmax, aymax) for a in al])
    ay, ax = r * np.cos(al), r * np.sin(al)
    return np.concatenate([ay, -ay[::-1]]), np.concatenate([ax, ax[::-1]])


def sweep_points(rows, v, g):
    pts = [(float(r["ax_mps2"]), float(r["ay_max_mps2"]), r["status"]) for r in rows
           if abs(float(r["v_mps"]) - v) < 1e-9 and abs(float(r["gz_mps2"]) - g) < 1e-9
           and r["status"] in ("understeer", "oversteer")]
    return pts


def rel_paths(text, out, root):
    """The report names files in OUT_DIR relative to it (the report lies there) and the
    repository's files relative to the repository root, never by a machine's absolute paths:
    every occurrence of OUT_DIR/ and of the repository root/ in `text` is dropped, and a gggv
    built elsewhere is named by $CARGO_TARGET_DIR (the longest base first: OUT_DIR may lie
    inside the repository)."""
    bases = {os.path.abspath(out): "", os.path.abspath(root): ""}
    if os.environ.get("CARGO_TARGET_DIR"):
        bases.setdefault(os.path.abspath(os.environ["CARGO_TARGET_DIR"]), "$CARGO_TARGET_DIR" + os.sep)
    for base in sorted(bases, key=len, reverse=True):
        text = text.replace(base + os.sep, bases[base])
    return text


def interp_alpha(alpha, rho, a):
    return float(np.interp(a, alpha, rho))


def analyse(cfg, out, copy, veh, caps, diagrams, lines, tracks, track_csv, sweep_dir, sweep_cmd,
            sweep_summary, fixes, steps, versions, t_start, t_analysis, quick_ratio_bound, module):
    M = module
    D = {k: M.Diagram(copy, p, k) for k, p in diagrams.items()}
    ours = D["gggv"]
    rows = M.read_sweep(sweep_dir)
    figs = []

    # -- the sweep ------------------------------------------------------------------------
    status_count = {}
    for r in rows:
        status_count[r["status"]] = status_count.get(r["status"], 0) + 1
    failed = [r for r in rows if r["status"] == "failed"]

    # -- lines against the envelopes ------------------------------------------------------
    L = {}
    track_info = {}
    failed_lines = {k: v for k, v in lines.items() if not v.get("csv")}
    for (d, t), res in lines.items():
        if not res.get("csv"):
            continue
        tr, df, smp = M.line_samples(copy, track_csv[t], res["csv"], veh["h"])
        rat = {k: M.ratios(smp, D[k]) for k in D}
        L[(d, t)] = dict(res=res, df=df, smp=smp, rat=rat)
        if t not in track_info:
            length = float(tr.s[-1])
            wmax = float(max(np.max(tr.w_tr_left), np.max(-tr.w_tr_right)))
            kmax = float(np.max(np.abs(tr.Omega_z)))
            phimax = float(np.max(np.abs(tr.phi)))
            track_info[t] = dict(tr=tr, length=length, wmax=wmax, kmax=kmax, phimax=phimax, ds=float(tr.ds),
                                 n=len(tr.s))

    # physical lap-time range of a line on our diagram (see report)
    lap_range = {}
    for t, ti in track_info.items():
        vmax = float(ours.gg.V_max)
        tmin = (ti["length"] - 2 * math.pi * ti["wmax"]) / vmax
        g_low = G_EARTH * math.cos(ti["phimax"])
        ay_lim = min(ours.diamond_at(v, g_low)[3] for v in list(ours.V))
        a_net = ay_lim - G_EARTH * math.sin(ti["phimax"])
        vc = min(vmax, math.sqrt(max(a_net, 1e-6) / ti["kmax"])) if a_net > 0 else float("nan")
        tmax = (ti["length"] + 2 * math.pi * ti["wmax"]) / vc if vc == vc else float("inf")
        lap_range[t] = dict(tmin=tmin, tmax=tmax, vmax=vmax, g_low=g_low, ay_lim=ay_lim, vc=vc)

    # -- laptimes.csv --------------------------------------------------------------------
    with open(os.path.join(out, "laptimes.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["diagram", "track", "lap_time_s", "max_envelope_ratio"])
        for (d, t), res in lines.items():
            if d not in ("gggv", "tumrt"):
                continue
            if (d, t) in L:
                x = L[(d, t)]
                w.writerow([d, t, f"{x['res']['lap']:.4f}", f"{np.max(x['rat']['gggv'][:, 0]):.4f}"])
            else:
                w.writerow([d, t, "nan", "nan"])

    # -- envelope comparison -------------------------------------------------------------
    comp = []
    if "tumrt" in D:
        T = D["tumrt"]
        U = D.get("gggv-nopower")
        same = np.allclose(T.V, ours.V) and np.allclose(T.g, ours.g) and np.allclose(T.alpha, ours.alpha)
        assert same, "the two diagrams are not on the same grid"
        al = ours.alpha
        for i, v in enumerate(ours.V):
            for j, g in enumerate(ours.g):
                rg, rt = ours.rho[i, j], T.rho[i, j]
                ru = U.rho[i, j] if U is not None else rg
                def at(r, a):
                    return interp_alpha(al, r, a)
                exc = rt - rg
                k = int(np.argmax(exc))
                area_g = 0.5 * np.trapz(rg ** 2, al)
                area_t = 0.5 * np.trapz(rt ** 2, al)
                comp.append(dict(v=v, g=g,
                                 brake_g=at(rg, -np.pi / 2), brake_t=at(rt, -np.pi / 2),
                                 trac_g=at(rg, np.pi / 2), trac_u=at(ru, np.pi / 2), trac_t=at(rt, np.pi / 2),
                                 corn_g=at(rg, 0.0), corn_t=at(rt, 0.0),
                                 exc=float(exc[k]), exc_alpha=float(al[k]), area_ratio=area_t / area_g if area_g > 0 else math.inf,
                                 exc_side=M.side_of(math.sin(al[k]), math.cos(al[k]))))

    # -- figures -------------------------------------------------------------------------
    # 1. envelopes at a few (v, g̃)
    V, Gs = list(ours.V), list(ours.g)
    vsel = sorted(set([V[len(V) // 2], V[-2] if len(V) > 2 else V[0], V[-1]]))
    gsel = sorted(set([Gs[1] if len(Gs) > 2 else Gs[0], Gs[len(Gs) // 2]]))
    sel = [(v, g) for g in gsel for v in vsel]
    nc = len(vsel)
    fig, axs = plt.subplots(len(gsel), nc, figsize=(4.2 * nc, 4.2 * len(gsel)), squeeze=False)
    for n_, (v, g) in enumerate(sel):
        ax = axs[n_ // nc][n_ % nc]
        i, j = V.index(v), Gs.index(g)
        for k, dd, st in [("gggv", ours, "C0-"), ("gggv-nopower", D.get("gggv-nopower"), "C0:"), ("tumrt", D.get("tumrt"), "C3-")]:
            if dd is None:
                continue
            y, x = polar_xy(dd.alpha, dd.rho[i, j])
            lab = {"gggv": "gggv (power-capped)", "gggv-nopower": "gggv, no power cap", "tumrt": "TUMRT NLP"}[k]
            ax.plot(y, x, st, lw=1.4, label=lab)
            if k != "gggv-nopower":
                dy, dx = diamond_curve(None, M.diamond_radius, dd.p[i, j], dd.axmin[i, j], dd.axmax[i, j], dd.aymax[i, j])
                ax.plot(dy, dx, st[:2] + "--", lw=0.8, label=lab + " diamond")
        pts = sweep_points(rows, v, g)
        for ax_, ay_, stt in pts:
            mk = "v" if stt == "oversteer" else "o"
            ax.plot([ay_, -ay_], [ax_, ax_], "k" + mk, ms=3, ls="none")
        ax.set_title(f"v = {v:g} m/s, g̃ = {g:.2f} m/s²", fontsize=9)
        ax.set_xlabel("a_y [m/s²]")
        ax.set_ylabel("a_x [m/s²]")
        ax.axhline(0, color="0.8", lw=0.5)
        ax.axvline(0, color="0.8", lw=0.5)
        ax.set_aspect("equal", "datalim")
        if n_ == 0:
            ax.legend(fontsize=6, loc="lower left")
    fig.suptitle("AV21: gggv's open-loop-stable envelope (black: QSS limits, ○ understeer, ▽ oversteer) and TUMRT's", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "envelopes.png"), dpi=110)
    plt.close(fig)
    figs.append("envelopes.png")

    # 2. line samples over each envelope, normalised: each sample at ratio·(cos α, sin α),
    #    so the envelope at the sample's own (v, g̃) is the unit circle
    for t in tracks:
        dl = [d for d in ("gggv", "tumrt") if (d, t) in L]
        if not dl:
            continue
        env_names = [k for k in ("gggv", "tumrt") if k in D]
        fig, axs = plt.subplots(len(dl), len(env_names) + 1, figsize=(4.2 * (len(env_names) + 1), 4.0 * len(dl)), squeeze=False)
        for a_, d in enumerate(dl):
            x = L[(d, t)]
            smp = x["smp"]
            al = np.arctan2(smp[:, 3], smp[:, 4])
            for b_, k in enumerate(env_names):
                ax = axs[a_][b_]
                r = x["rat"][k][:, 0]
                sc = ax.scatter(r * np.cos(al), r * np.sin(al), c=smp[:, 1], s=5, cmap="viridis",
                                vmin=0.0, vmax=float(ours.gg.V_max))
                th = np.linspace(0, 2 * np.pi, 361)
                ax.plot(np.cos(th), np.sin(th), "k-", lw=0.8)
                ax.set_aspect("equal")
                ax.set_xlim(-1.25, 1.25)
                ax.set_ylim(-1.25, 1.25)
                ax.set_title(f"line on {d} / {k} ρ (max {np.max(r):.3f})", fontsize=8)
                ax.set_xlabel("ã_y / ρ(v, g̃, α)")
                ax.set_ylabel("ã_x / ρ(v, g̃, α)")
                plt.colorbar(sc, ax=ax, label="v [m/s]")
            ax = axs[a_][len(env_names)]
            for k, c in zip(env_names, ("C0", "C3")):
                ax.plot(smp[:, 0], x["rat"][k][:, 0], c, lw=0.8, label=f"/ {k} ρ")
            ax.plot(smp[:, 0], x["rat"][d][:, 1], "k:", lw=0.8, label=f"/ {d} diamond (planned)")
            ax.axhline(1.0, color="0.5", lw=0.5)
            ax.set_xlabel("s [m]")
            ax.set_ylabel("|ã| / limit")
            ax.set_title(f"line on {d}'s diagram along the track", fontsize=8)
            ax.legend(fontsize=6)
        fig.tight_layout()
        fn = f"line-samples-{t}.png"
        fig.savefig(os.path.join(out, fn), dpi=110)
        plt.close(fig)
        figs.append(fn)

    # 3. where the lines differ
    for t in tracks:
        dl = [d for d in ("gggv", "tumrt") if (d, t) in L]
        if not dl:
            continue
        tr = track_info[t]["tr"]
        fig = plt.figure(figsize=(12, 7))
        axm = fig.add_subplot(1, 2, 1)
        left, right = tr.get_track_bounds()
        axm.plot(left[0], left[1], "0.6", lw=0.6)
        axm.plot(right[0], right[1], "0.6", lw=0.6)
        for d, c in zip(dl, ("C0", "C3")):
            df = L[(d, t)]["df"]
            xyz = tr.sn2cartesian(df["s_opt"].to_numpy(), df["n_opt"].to_numpy())
            axm.plot(xyz[:, 0], xyz[:, 1], c, lw=0.9, label=f"line on {d} ({L[(d, t)]['res']['lap']:.3f} s)")
        axm.set_aspect("equal")
        axm.legend(fontsize=7)
        axm.set_title(track_info_title(t), fontsize=9)
        ax1 = fig.add_subplot(3, 2, 2)
        ax2 = fig.add_subplot(3, 2, 4)
        ax3 = fig.add_subplot(3, 2, 6)
        for d, c in zip(dl, ("C0", "C3")):
            df = L[(d, t)]["df"]
            ax1.plot(df["s_opt"], df["v_opt"], c, lw=0.9, label=d)
            ax2.plot(df["s_opt"], df["n_opt"], c, lw=0.9, label=d)
        if len(dl) == 2:
            a, b = L[(dl[0], t)]["df"], L[(dl[1], t)]["df"]
            ax3.plot(a["s_opt"], b["v_opt"] - a["v_opt"], "k", lw=0.8, label="Δv = v_tumrt − v_gggv [m/s]")
            ax3.plot(a["s_opt"], b["n_opt"] - a["n_opt"], "C2", lw=0.8, label="Δn = n_tumrt − n_gggv [m]")
            ax3.legend(fontsize=6)
        ax1.set_ylabel("v [m/s]")
        ax2.set_ylabel("n [m] (left +)")
        ax3.set_xlabel("s [m]")
        ax1.legend(fontsize=6)
        fig.tight_layout()
        fn = f"lines-{t}.png"
        fig.savefig(os.path.join(out, fn), dpi=110)
        plt.close(fig)
        figs.append(fn)

    # -- quick checks --------------------------------------------------------------------
    fails = []
    for t in tracks:
        if ("gggv", t) not in L:
            fails.append(f"planner on gggv's diagram ({t}) gave no line: {lines[('gggv', t)]['exit']}")
            continue
        x = L[("gggv", t)]
        lap = x["res"]["lap"]
        lr = lap_range[t]
        if not x["res"]["converged"]:
            fails.append(f"planner on gggv's diagram ({t}) did not converge: IPOPT EXIT: {x['res']['exit']}")
        if not (math.isfinite(lap) and lr["tmin"] <= lap <= lr["tmax"]):
            fails.append(f"lap time on gggv's diagram ({t}) {lap} s outside [{lr['tmin']:.3f}, {lr['tmax']:.3f}] s")
        mr = float(np.max(x["rat"]["gggv"][:, 0]))
        if not mr <= quick_ratio_bound:
            fails.append(f"line on gggv's diagram ({t}) reaches {mr:.4f} of our envelope (bound {quick_ratio_bound})")

    write_report(**locals())
    return dict(quick_failures=fails)


def track_info_title(t):
    return {"lvms": "Las Vegas Motor Speedway", "mount_panorama": "Mount Panorama"}.get(t, t)


def fmt(x, n=3):
    return f"{x:.{n}f}"


def write_report(cfg, out, veh, caps, D, ours, rows, status_count, failed, L, failed_lines, track_info, lap_range, comp,
                 figs, fails, steps, versions, fixes, sweep_cmd, sweep_summary, t_start, t_analysis,
                 quick_ratio_bound, M, tracks, **_):
    import time
    steps_rows = list(steps.rows) + [("analysis, figures, report", time.time() - t_analysis)]
    total = sum(s for _, s in steps_rows)
    o = []
    o.append(f"# From diagram to lap: the AV21 in TUMRT's global racing-line planner ({cfg['name']} run)\n")
    o.append("Written by `examples/planner/run`; every number below is computed by it from the files in this folder.\n")
    o.append("## Lap times\n")
    o.append("| diagram | track | lap time [s] | IPOPT | iterations | max ratio of the line to gggv's envelope ρ | max ratio to its own diamond |")
    o.append("|---|---|---|---|---|---|---|")
    for (d, t), x in L.items():
        o.append(f"| {d} | {t} | {x['res']['lap']:.3f} | {x['res']['exit']} | {x['res']['iterations']} | "
                 f"{np.max(x['rat']['gggv'][:, 0]):.4f} | {np.max(x['rat'][d if d in x['rat'] else 'gggv'][:, 1]):.4f} |")
    for (d, t), res in failed_lines.items():
        o.append(f"| {d} | {t} | — | {res['exit']} | — | — | — |")
    o.append("")
    o.append("`gggv` is our sweep's export with the AV21's power limit applied (below); `gggv-nopower` (full run "
             "only, not in laptimes.csv) is the export as gggv wrote it (no power limit, gggv's own diamond fit), to show what the power limit is worth; "
             "`tumrt` is TUMRT's own diagram (gen_gg_diagrams.py) of the same car on the same grid. All lines use "
             "TUMRT's racing-line settings unchanged (diamond mode, gg_margin 0, its IPOPT options, its neglect flags).\n")
    for t in tracks:
        if t not in track_info:
            continue
        ti, lr = track_info[t], lap_range[t]
        o.append(f"**Physical lap-time range ({t})**: track length L = {ti['length']:.1f} m (reference line), "
                 f"{ti['n']} points {ti['ds']:.3f} m apart, half-width at most w = {ti['wmax']:.2f} m, largest curvature "
                 f"κ = {ti['kmax']:.5f} 1/m, largest bank |φ| = {math.degrees(ti['phimax']):.1f}°. Any closed line inside "
                 f"the bounds is between L − 2πw and L + 2πw long, and the planner bounds v ≤ V_max = {lr['vmax']:g} m/s, "
                 f"so T ≥ (L − 2πw)/V_max = {lr['tmin']:.3f} s. A lap at constant speed v_c on the reference line is "
                 f"feasible for the planner if v_c²κ + g sin|φ| ≤ a_y,max of our diamond at g̃ = g cos|φ| "
                 f"({lr['ay_lim']:.2f} m/s², the smallest over the grid's speeds): v_c = {lr['vc']:.2f} m/s, so the "
                 f"optimum satisfies T ≤ (L + 2πw)/v_c = {lr['tmax']:.3f} s.\n")
    o.append("## Time per step\n")
    o.append("| step | wall [s] |")
    o.append("|---|---|")
    for n, s in steps_rows:
        o.append(f"| {n} | {s:.1f} |")
    o.append(f"| **total** (sum of the steps) | {total:.1f} |")
    o.append(f"\n{versions.get('cores')} cores, shared with other work; heavy steps run one at a time.\n")

    o.append("## Grid and our sweep\n")
    o.append(f"- v: {', '.join(f'{x:g}' for x in ours.V)} m/s; g̃: {', '.join(f'{x:.4g}' for x in ours.g)} m/s² "
             f"({'TUMRT' + chr(39) + 's ranges, 10..90 m/s and 0.5..3.5 g, at 5 values each instead of 20' if cfg['name'] == 'full' else 'a coarse 3 × 3 subset of TUMRT' + chr(39) + 's ranges'}); "
             f"TUMRT's NLP at {cfg['n_alpha'] or '—'} polar angles (instead of 250); both sets give ρ on "
             f"linspace(−π, π, {len(ours.alpha)}).")
    root = M.ROOT
    o.append(f"- `{rel_paths(' '.join(sweep_cmd), out, root)}` (paths in the repository relative to its root, "
             "paths in this folder relative to it)")
    o.append(f"- {rel_paths(sweep_summary, out, root)}")
    o.append(f"- statuses: {', '.join(f'{k} {v}' for k, v in sorted(status_count.items()))}.")
    if failed:
        o.append("- failed runs (left out of the envelope by the export, which joins their feasible neighbours): " +
                 "; ".join(f"v = {float(r['v_mps']):g}, g̃ = {float(r['gz_mps2']):.4g}, a_x = {float(r['ax_mps2']):g}"
                           for r in failed) + ". Their reasons are in gggv-sweep/gggv.json (`stop_reason`).")
    else:
        o.append("- no failed runs.")
    o.append("- The export was accepted on the whole grid (every slice has a feasible braking point, a point at "
             "a_x ≥ 0 and a_y > 0 at a_x = 0).\n")
    o.append("**Power limit.** gggv's OCD wheel-torque drivetrain takes any torque, so the exported set has no "
             "engine limit. TUMRT's NLP has F_x·u ≤ P_max = "
             f"{veh['P_max'] / 1000:g} kW. The pipeline intersects each slice of our export with a_x ≤ "
             "(P_max/v − ½ρ C_D A v²)/m (gggv's a_x are net of drag; TUMRT's small steering term F_y,f·δ in F_x is "
             "left out): ρ(α) ← min(ρ, cap/sin α) for 0 < α < π. gggv's own diamond fit (in the export) was shaped "
             "by the uncapped traction side, so the capped set's diamond is fitted afresh (`pipeline.fit_diamond`: TUMRT's fitting "
             "problem, max Σρ_d² at 200 angles with the diamond inside ρ, p ∈ [1, 2], solved by a grid "
             "search over p and |a_x,min| with a_y,max and a_x,max in closed form; see the README for why not "
             "TUMRT's script). Caps: " +
             ", ".join(f"{v:g} m/s: {c:.2f} m/s²" for v, c in zip(ours.V, caps)) + ".\n")

    # line inside our envelope
    o.append("## Line inside our envelope\n")
    o.append("For every sample of a line the pipeline computes the apparent accelerations (ã_x, ã_y, g̃) with "
             "TUMRT's `Track3D.calc_apparent_accelerations` and the racing-line script's neglect flags (as the NLP "
             "does at each node), and the ratio |(ã_x, ã_y)| / ρ(v, g̃, α) with ρ interpolated by TUMRT's own "
             "`GGManager.rho_interpolator_no_margin` (trilinear over v, g̃, α, with the v = 0 and g̃ = 0 rows it "
             "prepends), i.e. as the planner's polar mode reads the envelope; and the ratio to the diamond the "
             "line was planned on (interpolated linearly over (v, g̃) by `GGManager.acc_interpolator`, as its "
             "diamond mode does).\n")
    o.append("| line on | track | samples | max / gggv ρ | at s [m] | v [m/s] | g̃ [m/s²] | side | / planned diamond there | samples > 1 (/ gggv ρ) | max / planned diamond |")
    o.append("|---|---|---|---|---|---|---|---|---|---|---|")
    expl = []
    for (d, t), x in L.items():
        r = x["rat"]["gggv"][:, 0]
        k = int(np.argmax(r))
        s, v, n, ax, ay, g = x["smp"][k]
        own = d if d in x["rat"] else "gggv"
        rd = x["rat"][own][:, 1]
        o.append(f"| {d} | {t} | {len(r)} | {r[k]:.4f} | {s:.1f} | {v:.2f} | {g:.2f} | {M.side_of(ax, ay)} | "
                 f"{rd[k]:.4f} | {int(np.sum(r > 1.0))} | {np.max(rd):.4f} |")
        if r[k] > 1.0:
            why = []
            if g < ours.g[0] or g > ours.g[-1]:
                why.append(f"g̃ = {g:.2f} is outside the grid's g̃ range [{ours.g[0]:.3f}, {ours.g[-1]:.3f}] "
                           "(GGManager interpolates towards its prepended g̃ = 0 row, or CasADi extrapolates)")
            if v < ours.V[0]:
                why.append(f"v = {v:.2f} is below the grid's smallest speed (GGManager copies that speed's limits to v = 0)")
            if d == "gggv":
                if rd[k] <= 1.0 + 1e-3:
                    why.append(f"the sample is inside the planned diamond ({rd[k]:.4f}) but outside the interpolated ρ: "
                               "each slice's diamond lies inside that slice's ρ, but the diamond's four numbers are "
                               "interpolated linearly over (v, g̃) while ρ is interpolated per angle, and the first "
                               "is not inside the second between grid points")
                else:
                    why.append(f"the sample exceeds its own diamond by {100 * (rd[k] - 1):.2f} % (IPOPT's constraint "
                               "tolerance is 1e-4 in absolute terms; the planner's diamond formula also floors "
                               "1 − (|ã_y|/a_y,max)^p at 1e-3)")
            else:
                why.append(f"this line was planned on {d}'s diagram, which claims more than ours here "
                           f"(ratio to its own diamond {rd[k]:.4f})")
            expl.append(f"- line on {d}, {t}: largest ratio {r[k]:.4f} at s = {s:.1f} m: " + "; ".join(why) + ".")
    o.append("")
    o.extend(expl)
    if cfg["name"] == "quick":
        o.append(f"\n--quick checks: planner converged on gggv's diagram, lap time in the physical range above, "
                 f"largest ratio of that line to our envelope ≤ {quick_ratio_bound}: "
                 + ("**passed**." if not fails else "**FAILED**: " + "; ".join(fails)))
    o.append("")

    if comp:
        o.append("## Envelope comparison: where TUMRT's steady-state optimisation claims more than our open-loop-stable limit\n")
        o.append("Per (v, g̃) slice, the boundary radius ρ(α) of both velocity-frame sets (same grid, same α list): "
                 "braking = |a_x| at α = −90°, traction = a_x at +90° (ours power-capped; uncapped in brackets), "
                 "cornering = a_y at α = 0; the largest excess ρ_TUMRT − ρ_gggv over all α with its angle and side; "
                 "area ratio = area of TUMRT's envelope / ours.\n")
        o.append("| v | g̃ | braking gggv | braking TUMRT | traction gggv (no cap) | traction TUMRT | cornering gggv | cornering TUMRT | largest excess [m/s²] | at α [°] | side | area ratio |")
        o.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for c in comp:
            o.append(f"| {c['v']:g} | {c['g']:.3f} | {c['brake_g']:.2f} | {c['brake_t']:.2f} | {c['trac_g']:.2f} ({c['trac_u']:.2f}) | "
                     f"{c['trac_t']:.2f} | {c['corn_g']:.2f} | {c['corn_t']:.2f} | {c['exc']:.2f} | "
                     f"{math.degrees(c['exc_alpha']):.1f} | {c['exc_side']} | {c['area_ratio']:.3f} |")
        o.append("")
        for side, kg, kt in [("braking", "brake_g", "brake_t"), ("traction", "trac_g", "trac_t"), ("cornering", "corn_g", "corn_t")]:
            rel = np.array([(c[kt] - c[kg]) / c[kg] * 100 if c[kg] > 0 else np.nan for c in comp])
            more = int(np.sum(np.array([c[kt] > c[kg] for c in comp])))
            k = int(np.nanargmax(rel))
            o.append(f"- {side}: TUMRT claims more in {more} of {len(comp)} slices; by {np.nanmedian(rel):+.1f} % "
                     f"(median over slices), most {rel[k]:+.1f} % at v = {comp[k]['v']:g}, g̃ = {comp[k]['g']:.2f}.")
        ar = np.array([c["area_ratio"] for c in comp])
        o.append(f"- area: TUMRT's envelope / ours: median {np.median(ar):.3f}, range {np.min(ar):.3f} .. {np.max(ar):.3f}.\n")

    o.append("## Figures\n")
    caps_ = {
        "envelopes.png": "Both envelopes at a few (v, g̃) of the grid: gggv's (blue; dotted without the power cap), "
                         "TUMRT's (red), each with the diamond the planner uses (dashed); black marks are our "
                         "sweep's QSS limits (○ understeer, ▽ oversteer).",
    }
    for f in figs:
        if f.startswith("line-samples"):
            cap = ("Each racing-line sample drawn at ratio · (cos α, sin α): the unit circle is the envelope at the "
                   "sample's own (v, g̃), so a point outside it exceeds that envelope; columns: against gggv's ρ, "
                   "against TUMRT's ρ, and the ratios along the track (with the ratio to the diamond it was planned on).")
        elif f.startswith("lines-"):
            cap = "The lines on the track, their speed v(s), lateral offset n(s) and the differences."
        else:
            cap = caps_.get(f, "")
        o.append(f"![{f}]({f})\n\n{cap}\n")

    o.append("## Changes to the copy of TUMRT\n")
    o.append("The pipeline copies the TUMRT checkout to `tumrt-copy/` here and never writes into the checkout. "
             "Exact text replacements in the copy (`examples/planner/tumrt_copy.py`):\n")
    for rel, name, why in fixes:
        o.append(f"- `{rel}`, {name}: {why}.")
    o.append("\nThe racing line is run through `examples/planner/racing_line.py`, which imports the copy's "
             "`gen_global_racing_line.py` and calls its `calc_global_raceline` with the module's own `params`, "
             "only pointing its diagram and track paths at this folder.\n")
    o.append("## Versions\n")
    for k, v in versions.items():
        o.append(f"- {k}: {v}")
    o.append("")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(o) + "\n")
