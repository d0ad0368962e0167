"""Measures what the approximations of the AV21 mapping (examples/cars/dallara-av21.json) are
worth on gggv's envelope: one (v, g̃) slice per variant, a_x from −45 to 40 m/s² in steps of 5, both ends refined adaptively to 0.25 m/s²,
reporting the cornering limit a_y,max at a_x = 0, the braking limit (smallest feasible a_x)
and the largest feasible a_x (traction, no power limit).

usage: python3 examples/planner/car_effects.py GGGV_BINARY OUT_DIR [V GZ]
Prints a markdown table (stdlib only).
"""
import csv
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CAR = os.path.join(os.path.dirname(HERE), "cars", "dallara-av21.json")
VD = "vehicle_dynamics_double_track."
T = VD + "z.tire_model.*."

VARIANTS = [
    ("the car file as committed", []),
    ("load degression of μ_x at TUMRT's own p_Dx2·λ_μx = −0.26877 (the file uses the lateral −0.14977 for both)",
     [T + "PDY2=-0.26877"]),
    ("roll centre at OCD's default 0.2 m instead of 0 (TUMRT has none; ε = 0.5 split)",
     [VD + "suspension.roll_center_height_m=0.2"]),
    ("OCD's default rolling resistance 0.025 instead of 0 (TUMRT has none)",
     [VD + "tire.rolling_resistance_coefficient=0.025"]),
    ("OCD's default roll-stiffness split (springs 120/90 kN/m, bars 12/5 kN/m) instead of equal front/rear",
     [VD + "suspension.vehicle_spring_stiffness_Npm.rear=90000",
      VD + "suspension.antirollbar_virtual_spring_stiffness_Npm.rear=5000"]),
    ("brake balance 0.6 (gggv's default) instead of TUMRT's γ = 1 (0.5)", ["--brake-balance=0.6"]),
]


def slice_limits(gggv, out, v, gz, sets):
    cmd = [gggv, "sweep", "--model", CAR, "--v", str(v), "--gz", str(gz), "--ax", "-45:40:18",
           "--ax-adaptive", "0.25", "--brake-balance", "0.5", "--out", out]
    for s in sets:
        if s.startswith("--brake-balance="):
            i = cmd.index("--brake-balance")
            cmd[i + 1] = s.split("=", 1)[1]
        else:
            cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = [r for r in csv.DictReader(open(os.path.join(out, "gggv.csv")))
            if r["status"] in ("understeer", "oversteer")]
    ax = [float(r["ax_mps2"]) for r in rows]
    ay0 = [float(r["ay_max_mps2"]) for r in rows if float(r["ax_mps2"]) == 0.0]
    return (ay0[0] if ay0 else float("nan")), min(ax), max(ax)


def main():
    gggv, out = sys.argv[1], sys.argv[2]
    v = float(sys.argv[3]) if len(sys.argv) > 3 else 50.0
    gz = float(sys.argv[4]) if len(sys.argv) > 4 else 19.62
    t0 = time.time()
    base = None
    print(f"v = {v:g} m/s, g̃ = {gz:g} m/s²\n")
    print("| variant | a_y,max at a_x = 0 [m/s²] | braking limit [m/s²] | largest feasible a_x [m/s²] |")
    print("|---|---|---|---|")
    for i, (name, sets) in enumerate(VARIANTS):
        ay, axmin, axmax = slice_limits(gggv, os.path.join(out, f"variant-{i}"), v, gz, sets)
        if base is None:
            base = (ay, axmin, axmax)
            print(f"| {name} | {ay:.2f} | {axmin:.2f} | {axmax:.2f} |")
        else:
            print(f"| {name} | {ay:.2f} ({ay - base[0]:+.2f}) | {axmin:.2f} ({axmin - base[1]:+.2f}) | "
                  f"{axmax:.2f} ({axmax - base[2]:+.2f}) |")
    print(f"\n({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
