"""Runs TUMRT's global racing line (gen_global_racing_line.calc_global_raceline, from the
pipeline's copy of TUMRT) on one gg-diagram folder and one smoothed track, with TUMRT's own
settings (its module-level `params`), only the two input paths pointed elsewhere.

usage: racing_line.py TUMRT_COPY GG_DIR TRACK_CSV OUT_CSV [GG_MODE]

IPOPT's log goes to stdout; the pipeline reads its EXIT line for convergence.
"""
import os
import sys

copy, gg_dir, track_csv, out_csv = sys.argv[1:5]
gg_mode = sys.argv[5] if len(sys.argv) > 5 else None

sys.path.insert(0, os.path.join(copy, "global_racing_line"))
import gen_global_racing_line as grl  # noqa: E402  (TUMRT's module; its __main__ block is not run)

grl.gg_diagram_path = os.path.abspath(gg_dir)
grl.track_path = os.path.dirname(os.path.abspath(track_csv))
p = grl.params
line = grl.calc_global_raceline(
    track_name=os.path.basename(track_csv),
    vehicle_params=p["vehicle_params"],
    gg_mode=gg_mode or p["gg_mode"],
    gg_margin=p["gg_margin"],
    safety_distance=p["safety_distance"],
    w_T=p["w_T"],
    w_jx=p["w_jx"],
    w_jy=p["w_jy"],
    w_dOmega_z=p["w_dOmega_z"],
    RK4_steps=p["RK4_steps"],
    V_guess=p["V_guess"],
    neglect_w_omega_x=p["neglect_w_omega_x"],
    neglect_w_omega_y=p["neglect_w_omega_y"],
    neglect_euler=p["neglect_euler"],
    neglect_centrifugal=p["neglect_centrifugal"],
    neglect_w_dot=p["neglect_w_dot"],
    neglect_V_omega=p["neglect_V_omega"],
    sol_opt=p["sol_opts"],
    out_path=out_csv,
)
print(f"GGGV_LAPTIME {float(line['laptime'].iloc[0])!r}")
