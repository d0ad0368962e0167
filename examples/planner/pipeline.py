"""From diagram to lap: gggv's quasi-steady-state, open-loop-stable envelope of the Dallara AV21
(examples/cars/dallara-av21.json) in TUMRT's global racing-line planner, beside TUMRT's own
optimisation-based diagram of the same car on the same grid.

Called by examples/planner/run (which builds gggv and sets up the Python environment):

    pipeline.py [--quick] --gggv PATH TUMRT_DIR OUT_DIR

Steps (each timed; the times go into OUT_DIR/report.md):
  1. gggv sweep of the AV21 on the grid, --export tumrt; the AV21's power limit applied to
     the exported set (gggv's wheel-torque drivetrain has none; see power_cap()).
  2. TUMRT's gen_gg_diagrams.py + gen_diamond_representation.py on the same grid (full run
     only), on a patched copy of TUMRT in OUT_DIR/tumrt-copy (tumrt_copy.py lists the fixes).
  3. Track: TUMRT's gen_3d_track_data.py and smooth_3d_track.py (full run); --quick resamples
     the unsmoothed 3D track to a coarse step instead of smoothing it.
  4. TUMRT's global racing line (diamond mode, TUMRT's settings) on each diagram.
  5. Analysis: the lines against our envelope, the envelopes against each other, figures,
     OUT_DIR/report.md and OUT_DIR/laptimes.csv.
"""
import argparse
import csv
import hashlib
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CAR = os.path.join(ROOT, "examples", "cars", "dallara-av21.json")
sys.path.insert(0, HERE)
import tumrt_copy  # noqa: E402

G_EARTH = 9.81

FULL = dict(
    name="full",
    v=(10.0, 90.0, 5),  # TUMRT's V range (10..90 m/s) at 5 speeds instead of 20
    g=(0.5 * G_EARTH, 3.5 * G_EARTH, 5),  # TUMRT's g̃ range (0.5..3.5 g) at 5 values instead of 20
    ax=(-60.0, 40.0, 21),  # gggv's coarse a_x grid: 5 m/s² apart, covers every feasible end
    ax_adaptive=0.5,  # both ends of each slice's feasible a_x range (and its bends) refined to 0.5 m/s²
    n_alpha=40,  # TUMRT's NLP angles (instead of 250)
    tumrt_diagram=True,
    smooth=True,
    track_step_m=2.0,  # TUMRT's default
)
QUICK = dict(
    name="quick",
    v=(30.0, 90.0, 3),
    g=(0.5 * G_EARTH, 3.5 * G_EARTH, 3),
    ax=(-60.0, 40.0, 21),
    ax_adaptive=0.5,
    n_alpha=0,
    tumrt_diagram=False,
    smooth=False,
    track_step_m=10.0,
)
TRACKS = {
    "lvms": dict(env="lvms", raw="LVMS_3d.csv", smoothed="LVMS_3d_smoothed.csv", title="Las Vegas Motor Speedway"),
    "mount_panorama": dict(env="mount_panorama", raw="mount_panorama_3d.csv",
                           smoothed="mount_panorama_3d_smoothed.csv", title="Mount Panorama"),
}
# --quick fails unless the largest ratio of the line planned on our diagram to our envelope
# is at most this (see the report's "Line inside our envelope" section for why not 1 exactly).
QUICK_RATIO_BOUND = 1.02


def rng(t):
    return f"{t[0]!r}:{t[1]!r}:{t[2]}"


def lin(t):
    return np.linspace(t[0], t[1], t[2])


class Steps:
    """Runs and times the steps. Each finished step is recorded in OUT_DIR/logs/steps.json (its
    wall time and result); with PLANNER_RESUME=1 a step recorded there is not run again (its
    recorded time and result are used), so an interrupted run can be finished."""

    def __init__(self, out, resume):
        self.rows = []
        self.path = os.path.join(out, "logs", "steps.json")
        self.done = {}
        if resume and os.path.exists(self.path):
            self.done = json.load(open(self.path))
        self.record = dict(self.done)

    def run(self, name, fn, *a, **k):
        if name in self.done:
            dt, r = self.done[name]["seconds"], self.done[name]["result"]
            self.rows.append((name + " (recorded)", dt))
            print(f"[planner] {name}: {dt:.1f} s (recorded, not run again)", flush=True)
            return r
        print(f"[planner] {name} ...", flush=True)
        t0 = time.time()
        r = fn(*a, **k)
        dt = time.time() - t0
        self.rows.append((name, dt))
        print(f"[planner] {name}: {dt:.1f} s", flush=True)
        try:
            self.record[name] = {"seconds": dt, "result": r}
            with open(self.path, "w") as f:
                json.dump(self.record, f, indent=1)
        except TypeError:
            self.record.pop(name, None)
        return r


def sh(cmd, log, cwd=None, env=None):
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        with open(log) as f:
            tail = f.read()[-3000:]
        sys.exit(f"[planner] failed ({p.returncode}): {' '.join(cmd)}\n--- {log} (end) ---\n{tail}")


# ---------------------------------------------------------------------------------------------
# 1. our sweep and the power limit


def our_sweep(gggv, cfg, out):
    d = os.path.join(out, "gggv-sweep")
    cmd = [gggv, "sweep", "--model", CAR, "--v", rng(cfg["v"]), "--gz", rng(cfg["g"]),
           "--ax", rng(cfg["ax"]), "--ax-adaptive", repr(cfg["ax_adaptive"]), "--brake-balance", "0.5", "--cdiff", "1",
           "--export", "tumrt", "--out", d]
    sh(cmd, os.path.join(out, "logs", "gggv-sweep.log"))
    with open(os.path.join(out, "logs", "gggv-sweep.log")) as f:
        summary = [l.strip() for l in f if " runs: " in l]
    return d, cmd, summary[-1] if summary else ""


def read_sweep(d):
    rows = list(csv.DictReader(open(os.path.join(d, "gggv.csv"))))
    return rows


def power_cap(v, veh):
    """Largest net a_x [m/s²] the AV21's engine allows at speed v: TUMRT's constraint
    F_x·u ≤ P_max, with F_x = m·a_x + drag (gggv's a_x are net of drag; the small steering
    term F_y,f·δ of TUMRT's F_x is left out)."""
    drag = 0.5 * veh["rho"] * veh["C_D_A"] * v * v
    return max(0.0, (veh["P_max"] / v - drag) / veh["m"])


def apply_power_cap(src, dst, veh):
    """Copies the exported velocity-frame set and intersects every slice with a_x ≤ cap(v):
    ρ(α) ← min(ρ(α), cap / sin α) for 0 < α < π (and a_x,max ← min(a_x,max, cap); the pipeline
    then fits the capped set's diamond afresh with TUMRT's script, see refit_diamond)."""
    os.makedirs(dst, exist_ok=True)
    for f in os.listdir(src):
        shutil.copy(os.path.join(src, f), dst)
    V = np.load(os.path.join(src, "v_list.npy"))
    alpha = np.load(os.path.join(src, "alpha_list.npy"))
    rho = np.load(os.path.join(src, "rho.npy"))
    axmax = np.load(os.path.join(src, "ax_max.npy"))
    caps = np.array([power_cap(v, veh) for v in V])
    s = np.sin(alpha)
    for i, c in enumerate(caps):
        lim = np.where(s > 1e-12, c / np.maximum(s, 1e-12), np.inf)
        rho[i] = np.minimum(rho[i], lim[None, :])
        axmax[i] = np.minimum(axmax[i], c)
    np.save(os.path.join(dst, "rho.npy"), rho)
    np.save(os.path.join(dst, "ax_max.npy"), axmax)
    return caps


# ---------------------------------------------------------------------------------------------
# 2.-4. TUMRT


def tumrt_env(cfg):
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["GGGV_V_LIST"] = ",".join(repr(float(x)) for x in lin(cfg["v"]))
    env["GGGV_G_LIST"] = ",".join(repr(float(x)) for x in lin(cfg["g"]))
    env["GGGV_N_ALPHA"] = str(cfg["n_alpha"])
    env["GGGV_TRACK_STEP_M"] = repr(cfg["track_step_m"])
    return env


def tumrt_diagram(copy, cfg, out):
    env = tumrt_env(cfg)
    gd = os.path.join(copy, "gg_diagram_generation")
    sh([sys.executable, "gen_gg_diagrams.py"], os.path.join(out, "logs", "tumrt-gen_gg_diagrams.log"), cwd=gd, env=env)


# fit_diamond: keep a slice's traction limit (a_x,max ≥ TRACTION_FRAC of it) when that costs at
# most TRACTION_TOL of TUMRT's fitting objective
TRACTION_FRAC = 0.95
TRACTION_TOL = 0.03


def fit_diamond(alpha_list, rho, cap):
    """The diamond (p, a_x,min, a_x,max, a_y,max) of one slice: the planner's problem as
    TUMRT's gen_diamond_representation.py states it (maximise Σ ρ_d(α_j)² over the 200 angles
    α_j = linspace(−π/2, π/2, 200), ρ_d ≤ ρ at each, p ∈ [1, 2], a_x,max ≤ ρ(π/2)), here also
    a_x,max ≤ cap. Solved by search: p on a grid of 41, |a_x,min| on a grid of 71 fractions of
    ρ(−π/2); for each pair the largest a_y,max and then the largest a_x,max that keep the diamond
    inside ρ follow in closed form from ρ_tire(α) = ((|sin α|/A)^p + (cos α/Y)^p)^(−1/p).

    Traction first where it is nearly free: the objective hardly depends on a_x,max (it only
    shapes the few angles near +π/2, and a power-capped slice has a small one), so its optimum
    may give up the slice's traction limit for a slightly rounder rest, at one grid point and
    not at its neighbours (at v = 70, g̃ = 12.26: a_x,max 0.18 instead of 3.90 for 2.2 % of the
    objective). The planner reads a_x,max as the traction limit and interpolates it linearly
    between grid points, so such a dent slows the line around it and kept IPOPT from converging
    on Mount Panorama. Hence: among the candidates within TRACTION_TOL of the best objective
    whose a_x,max reaches TRACTION_FRAC of the slice's traction limit min(cap, ρ(π/2)), the one
    with the largest objective; the plain optimum where there is none."""
    al = np.linspace(-np.pi / 2, np.pi / 2, 200)
    r = np.interp(al, alpha_list, rho) * (1.0 - 1e-9)
    s, c = np.abs(np.sin(al)), np.cos(al)
    c[0] = c[-1] = 0.0
    neg, pos = al <= 0.0, al > 0.0
    a_hi = r[0]
    x_hi = min(cap, r[-1])
    best = (-1.0, 1.0, 0.0, 0.0, 0.0)
    cand = []  # (objective, p, A, X, Y) of the candidates that keep the traction limit
    if a_hi <= 0 or r[len(r) // 2] <= 0:
        return 1.0, 0.0, 0.0, 0.0
    for p in np.linspace(1.0, 2.0, 41):
        for A in a_hi * np.linspace(0.3, 1.0, 71):
            rhs = r[neg] ** -p - (s[neg] / A) ** p
            m = rhs > 0
            Y = np.min(c[neg][m] / rhs[m] ** (1.0 / p)) if np.any(m) else np.inf
            Y = min(Y, r[np.argmin(np.abs(al))])
            if Y <= 0:
                continue
            with np.errstate(divide="ignore"):
                rt = ((s / A) ** p + (c / Y) ** p) ** (-1.0 / p)
            out = pos & (rt > r)
            X = min(x_hi, float(np.min(r[out] * s[out]))) if np.any(out) else x_hi
            X = max(X, 0.0)
            rd = np.where(pos, np.minimum(rt, X / np.maximum(s, 1e-300)), rt)
            f = float(np.sum(rd ** 2))
            if f > best[0]:
                best = (f, p, A, X, Y)
            if X >= TRACTION_FRAC * x_hi and (not cand or f > cand[0]):
                cand = (f, p, A, X, Y)
    if cand and cand[0] >= (1.0 - TRACTION_TOL) * best[0]:
        best = cand
    _, p, A, X, Y = best
    return p, -A, X, Y


def refit_diamonds(d, caps):
    """Fits the diamond of every slice of the (power-capped) set in d, overwriting its four
    diamond files."""
    alpha = np.load(os.path.join(d, "alpha_list.npy"))
    rho = np.load(os.path.join(d, "rho.npy"))
    nv, ng = rho.shape[:2]
    res = np.zeros((4, nv, ng))
    for i in range(nv):
        for j in range(ng):
            res[:, i, j] = fit_diamond(alpha, rho[i, j], caps[i])
    for k, name in enumerate(["gg_exponent", "ax_min", "ax_max", "ay_max"]):
        np.save(os.path.join(d, f"{name}.npy"), res[k])


def tumrt_diamond(copy, cfg, out):
    env = tumrt_env(cfg)
    gd = os.path.join(copy, "gg_diagram_generation")
    sh([sys.executable, "gen_diamond_representation.py"], os.path.join(out, "logs", "tumrt-gen_diamond.log"), cwd=gd, env=env)
    dst = os.path.join(out, "diagrams", "tumrt", "velocity_frame")
    os.makedirs(dst, exist_ok=True)
    src = os.path.join(copy, "data", "gg_diagrams", "dallaraAV21", "velocity_frame")
    for f in os.listdir(src):
        shutil.copy(os.path.join(src, f), dst)
    return dst


def track_3d(copy, track, cfg, out):
    env = tumrt_env(cfg)
    env["GGGV_TRACK"] = TRACKS[track]["env"]
    sh([sys.executable, "gen_3d_track_data.py"], os.path.join(out, "logs", f"tumrt-gen_3d_track_data-{track}.log"),
       cwd=os.path.join(copy, "track_processing"), env=env)
    return os.path.join(copy, "data", "3d_track_data", TRACKS[track]["raw"])


def track_smooth(copy, track, cfg, out):
    env = tumrt_env(cfg)
    env["GGGV_TRACK"] = TRACKS[track]["env"]
    sh([sys.executable, "smooth_3d_track.py"], os.path.join(out, "logs", f"tumrt-smooth_3d_track-{track}.log"),
       cwd=os.path.join(copy, "track_processing"), env=env)
    src = os.path.join(copy, "data", "smoothed_track_data", TRACKS[track]["smoothed"])
    dst = os.path.join(out, "tracks", TRACKS[track]["smoothed"])
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copy(src, dst)
    return dst


def track_resample(raw, step, out, track):
    """--quick: the unsmoothed 3D track (gen_3d_track_data.py's output, ~0.25 m apart)
    resampled to `step` m by linear interpolation of every column (Track3D interpolates its
    columns linearly too); θ (heading) is unwrapped first and wrapped back."""
    import pandas as pd
    df = pd.read_csv(raw)
    s = df["s_m"].to_numpy()
    n = int(math.ceil(s[-1] / step)) + 1
    s_new = np.linspace(s[0], s[-1], n)
    new = {"s_m": s_new}
    for c in df.columns:
        if c == "s_m":
            continue
        y = df[c].to_numpy()
        if c == "theta_rad":
            y = np.unwrap(y)
            new[c] = (np.interp(s_new, s, y) + np.pi) % (2 * np.pi) - np.pi
        else:
            new[c] = np.interp(s_new, s, y)
    dst = os.path.join(out, "tracks", f"{track}_3d_resampled_{step:g}m.csv")
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    pd.DataFrame(new)[list(df.columns)].to_csv(dst, index=False, float_format="%.6f")
    return dst


def racing_line(copy, gg_dir, track_csv, out, tag):
    log = os.path.join(out, "logs", f"racing-line-{tag}.log")
    csv_out = os.path.join(out, "lines", f"{tag}.csv")
    os.makedirs(os.path.dirname(csv_out), exist_ok=True)
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    timeout = float(os.environ.get("PLANNER_RL_TIMEOUT_S", "1800"))
    with open(log, "w") as f:
        try:
            p = subprocess.run([sys.executable, os.path.join(HERE, "racing_line.py"), copy, gg_dir, track_csv,
                                csv_out, "diamond"], env=env, stdout=f, stderr=subprocess.STDOUT, timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = None
    text = open(log).read()
    if rc != 0:
        it = re.findall(r"^\s*(\d+)\s+(\S+)\s+\S+\s+\S+\s+\S+\s+\S+\s+-\s+\S+\s+\S+", text, re.M)
        last = f"; last IPOPT iteration {it[-1][0]}, objective {it[-1][1]}" if it else ""
        why = f"stopped after the {timeout:g} s limit (PLANNER_RL_TIMEOUT_S){last}" if rc is None else \
            f"racing_line.py exited with {rc}{last}"
        if os.path.exists(csv_out):
            os.remove(csv_out)
        return dict(csv=None, log=log, exit=why, lap=float("nan"), converged=False, iterations=None)
    m = re.search(r"EXIT: (.*)", text)
    exit_msg = m.group(1).strip() if m else "no IPOPT EXIT line"
    m = re.search(r"GGGV_LAPTIME (\S+)", text)
    lap = float(m.group(1)) if m else float("nan")
    it = re.search(r"Number of Iterations\.\.\.\.: (\d+)", text)
    converged = exit_msg.startswith("Optimal Solution Found") or exit_msg.startswith("Solved To Acceptable Level")
    return dict(csv=csv_out, log=log, exit=exit_msg, lap=lap, converged=converged,
                iterations=int(it.group(1)) if it else None)


# ---------------------------------------------------------------------------------------------
# 5. analysis


class Diagram:
    """One velocity-frame set, interpolated as TUMRT's GGManager does (it prepends v = 0 with
    the limits of the smallest speed and g̃ = 0 with ρ = 1e-3, then interpolates linearly;
    the loader itself is used, so the interpolation is the planner's own)."""

    def __init__(self, copy, path, name):
        sys.path.insert(0, os.path.join(copy, "src"))
        from ggManager import GGManager
        self.name = name
        self.path = path
        self.gg = GGManager(gg_path=path, gg_margin=0.0)
        self.V = np.load(os.path.join(path, "v_list.npy"))
        self.g = np.load(os.path.join(path, "g_list.npy"))
        self.alpha = np.load(os.path.join(path, "alpha_list.npy"))
        self.rho = np.load(os.path.join(path, "rho.npy"))
        self.p = np.load(os.path.join(path, "gg_exponent.npy"))
        self.axmin = np.load(os.path.join(path, "ax_min.npy"))
        self.axmax = np.load(os.path.join(path, "ax_max.npy"))
        self.aymax = np.load(os.path.join(path, "ay_max.npy"))

    def rho_at(self, V, g, alpha):
        return float(self.gg.rho_interpolator_no_margin(np.array([V, g, alpha])))

    def diamond_at(self, V, g):
        e, axmin, axmax, aymax = np.array(self.gg.acc_interpolator(np.array([V, g]))).flatten()
        return e, axmin, axmax, aymax


def diamond_radius(alpha, p, axmin, axmax, aymax):
    """Radius of the planner's diamond constraint (|a_y| ≤ a_y,max, |a_x| ≤ |a_x,min|(1 −
    (|a_y|/a_y,max)^p)^(1/p), a_x ≤ a_x,max) along the ray at α = atan2(a_x, |a_y|)."""
    A = abs(axmin)
    if aymax <= 0 or A <= 0:
        return 0.0
    t = abs(math.tan(alpha)) if abs(alpha) < math.pi / 2 - 1e-12 else 1e12
    ay = (A ** p / (t ** p + (A / aymax) ** p)) ** (1.0 / p)
    r = math.hypot(ay, ay * t)
    if alpha > 0:
        r = min(r, axmax / math.sin(alpha)) if math.sin(alpha) > 0 else r
    return r


def line_samples(copy, track_csv, line_csv, h):
    """The line's apparent accelerations (ã_x, ã_y, g̃) at every sample, computed with TUMRT's
    Track3D.calc_apparent_accelerations and the racing-line script's own neglect flags."""
    import pandas as pd
    sys.path.insert(0, os.path.join(copy, "src"))
    sys.path.insert(0, os.path.join(copy, "global_racing_line"))
    from track3D import Track3D
    import gen_global_racing_line as grl
    p = grl.params
    tr = Track3D(path=track_csv)
    df = pd.read_csv(line_csv)
    out = []
    for k, r in df.iterrows():
        axt, ayt, gt = tr.calc_apparent_accelerations(
            V=r["v_opt"], n=r["n_opt"], chi=r["chi_opt"], ax=r["ax_opt"], ay=r["ay_opt"],
            s=k * tr.ds, h=h,
            neglect_w_omega_y=p["neglect_w_omega_y"], neglect_w_omega_x=p["neglect_w_omega_x"],
            neglect_euler=p["neglect_euler"], neglect_centrifugal=p["neglect_centrifugal"],
            neglect_w_dot=p["neglect_w_dot"], neglect_V_omega=p["neglect_V_omega"])
        out.append((r["s_opt"], r["v_opt"], r["n_opt"], float(axt), float(ayt), float(gt)))
    return tr, df, np.array(out)


def ratios(samples, dia):
    """Per sample: ratio of |(ã_x, ã_y)| to the envelope ρ(V, g̃, α) (trilinear, as the planner's
    polar mode) and to the diamond at (V, g̃) (as its diamond mode)."""
    res = []
    for s, V, n, ax, ay, g in samples:
        a = math.atan2(ax, ay)
        r = math.hypot(ax, ay)
        rho = dia.rho_at(V, g, a)
        e, axmin, axmax, aymax = dia.diamond_at(V, g)
        rd = diamond_radius(math.atan2(ax, abs(ay)), e, axmin, axmax, aymax)
        res.append((r / rho if rho > 0 else math.inf, r / rd if rd > 0 else math.inf, rho, rd))
    return np.array(res)


def side_of(ax, ay):
    a = math.degrees(math.atan2(ax, abs(ay)))
    if a < -60:
        return "braking"
    if a > 60:
        return "traction"
    if abs(a) <= 15:
        return "cornering"
    return "combined braking" if a < 0 else "combined traction"


def versions(gggv, tumrt_dir):
    v = {}
    import casadi
    import matplotlib
    import pandas
    import scipy
    import yaml
    v["python"] = platform.python_version()
    v["casadi"] = casadi.__version__
    v["numpy"] = np.__version__
    v["scipy"] = scipy.__version__
    v["pandas"] = pandas.__version__
    v["matplotlib"] = matplotlib.__version__
    v["PyYAML"] = yaml.__version__
    try:
        import joblib
        v["joblib"] = joblib.__version__
    except ImportError:
        pass
    v["gggv"] = subprocess.run([gggv, "--version"], capture_output=True, text=True).stdout.strip() or "?"
    try:
        v["gggv commit"] = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                                          capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "crate", "examples"],
                               capture_output=True, text=True).stdout.strip()
        if dirty:
            v["gggv commit"] += " (with uncommitted changes)"
    except OSError:
        pass
    h = hashlib.sha256()
    for rel in ["gg_diagram_generation/gen_gg_diagrams.py", "gg_diagram_generation/gen_diamond_representation.py",
                "gg_diagram_generation/calc_max_slip_map.py", "track_processing/gen_3d_track_data.py",
                "track_processing/smooth_3d_track.py", "global_racing_line/gen_global_racing_line.py",
                "src/ggManager.py", "src/track3D.py", "data/vehicle_params/params_dallaraAV21.yml"]:
        with open(os.path.join(tumrt_dir, rel), "rb") as f:
            h.update(f.read())
    v["TUMRT scripts (sha256 of the 9 files used)"] = h.hexdigest()[:16]
    v["cores"] = str(os.cpu_count())
    return v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--gggv", required=True)
    ap.add_argument("tumrt_dir")
    ap.add_argument("out_dir")
    args = ap.parse_args()
    cfg = QUICK if args.quick else FULL
    # PLANNER_TRACKS (full run only): comma-separated TRACK[:STEP_M], e.g. "lvms,mount_panorama:5";
    # STEP_M is the smoothing step (the planner's ds), default cfg["track_step_m"] (TUMRT's 2 m).
    spec = "lvms" if args.quick else os.environ.get("PLANNER_TRACKS", "lvms")
    tracks, track_step = [], {}
    for item in [x for x in spec.split(",") if x]:
        t, _, st = item.partition(":")
        if t not in TRACKS:
            sys.exit(f"PLANNER_TRACKS: unknown track {t!r} (known: {', '.join(TRACKS)})")
        tracks.append(t)
        track_step[t] = float(st) if st else cfg["track_step_m"]
    out = os.path.abspath(args.out_dir)
    tumrt_dir = os.path.abspath(args.tumrt_dir)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    steps = Steps(out, os.environ.get("PLANNER_RESUME") == "1")
    t_start = time.time()
    setup = os.path.join(out, "logs", "setup-times.json")
    if os.path.exists(setup):
        st = json.load(open(setup))
        for k, v in st.items():
            if k != "venv":
                steps.rows.append((k, float(v)))
                t_start -= float(v)

    copy = os.path.join(out, "tumrt-copy")
    fixes = steps.run("copy TUMRT and patch the copy", tumrt_copy.copy_and_patch, tumrt_dir, copy)
    fixes = [tuple(f) for f in fixes]
    import yaml
    veh = yaml.safe_load(open(os.path.join(copy, "data", "vehicle_params", "params_dallaraAV21.yml")))["vehicle_params"]

    sweep_dir, sweep_cmd, sweep_summary = steps.run("gggv sweep + export tumrt", our_sweep, args.gggv, cfg, out)
    ours_raw = os.path.join(sweep_dir, "tumrt", "velocity_frame")
    ours = os.path.join(out, "diagrams", "gggv", "velocity_frame")
    # gggv's own diamond was fitted to the uncapped set (its traction side shaped it); the capped
    # set's diamond is fitted again (fit_diamond)
    def cap_and_fit():
        c = apply_power_cap(ours_raw, ours, veh)
        refit_diamonds(ours, c)
        return [float(x) for x in c]
    caps = np.array(steps.run("power cap and diamond fit of the gggv set", cap_and_fit))

    diagrams = {"gggv": ours}
    if cfg["tumrt_diagram"]:
        steps.run("TUMRT gen_gg_diagrams.py", tumrt_diagram, copy, cfg, out)
        diagrams["tumrt"] = steps.run("TUMRT gen_diamond_representation.py", tumrt_diamond, copy, cfg, out)
    if not args.quick:
        nop = os.path.join(out, "diagrams", "gggv-nopower", "velocity_frame")
        shutil.copytree(ours_raw, nop, dirs_exist_ok=True)
        diagrams["gggv-nopower"] = nop  # the export as written, with gggv's own diamond fit

    track_csv = {}
    for t in tracks:
        tcfg = dict(cfg, track_step_m=track_step[t])
        raw = steps.run(f"TUMRT gen_3d_track_data.py ({t})", track_3d, copy, t, tcfg, out)
        if cfg["smooth"]:
            track_csv[t] = steps.run(f"TUMRT smooth_3d_track.py ({t}, {track_step[t]:g} m)", track_smooth, copy, t, tcfg, out)
        else:
            track_csv[t] = steps.run(f"resample unsmoothed track ({t}, {track_step[t]:g} m)", track_resample,
                                     raw, track_step[t], out, t)

    lines = {}
    for t in tracks:
        for d, path in diagrams.items():
            lines[(d, t)] = steps.run(f"TUMRT global racing line ({d}, {t})", racing_line, copy, path, track_csv[t], out, f"{d}-{t}")

    t_analysis = time.time()
    import analysis
    result = analysis.analyse(
        cfg=cfg, out=out, copy=copy, veh=veh, caps=caps, diagrams=diagrams, lines=lines, tracks=tracks,
        track_csv=track_csv, sweep_dir=sweep_dir, sweep_cmd=sweep_cmd, sweep_summary=sweep_summary,
        fixes=fixes, steps=steps, versions=versions(args.gggv, tumrt_dir), t_start=t_start,
        t_analysis=t_analysis, quick_ratio_bound=QUICK_RATIO_BOUND, module=sys.modules[__name__])
    print(open(os.path.join(out, "laptimes.csv")).read())
    if args.quick:
        fails = result["quick_failures"]
        for f in fails:
            print(f"[planner] CHECK FAILED: {f}")
        if fails:
            sys.exit(1)
        print("[planner] quick checks passed")


if __name__ == "__main__":
    main()
