"""Copies a TUMRT checkout (online_3D_racing_line_planning) into OUT_DIR and applies the few
textual fixes our pipeline needs to the copy. The checkout itself is never written to.

Every fix is an exact string replacement that must match once; if TUMRT's text changes, the
copy step stops with the name of the fix that no longer applies (see FIXES below and the
report's "Changes to the copy" section, which lists them from this table).
"""
import os
import shutil
import sys

# (file, name, old text, new text, why)
FIXES = [
    (
        "gg_diagram_generation/gen_gg_diagrams.py",
        "float() on the NLP solution",
        "ax_points.append(x_opt[\"x\"][0] * a_x_s)\n            ay_points.append(x_opt[\"x\"][1] * a_y_s)\n"
        "            beta_points.append(arctan(abs(x_opt[\"x\"][3] * v_s) / abs(x_opt[\"x\"][2] * u_s)))",
        "ax_points.append(float(x_opt[\"x\"][0] * a_x_s))\n            ay_points.append(float(x_opt[\"x\"][1] * a_y_s))\n"
        "            beta_points.append(float(arctan(abs(x_opt[\"x\"][3] * v_s) / abs(x_opt[\"x\"][2] * u_s))))",
        "the script appends CasADi DM values (a_x, a_y, side slip) to its point lists; with "
        "casadi 3.8 these become object arrays that np.interp (in gen_gg_polar) refuses "
        "('Data points must be 1-D sequences'), so the three values are made floats",
    ),
    (
        "gg_diagram_generation/gen_gg_diagrams.py",
        "grid from the environment",
        "g_list = np.linspace(g_earth * g_factor_min, g_earth * g_factor_max, g_N)\n",
        "g_list = np.linspace(g_earth * g_factor_min, g_earth * g_factor_max, g_N)\n"
        "if 'GGGV_G_LIST' in os.environ:\n"
        "    g_list = np.array([float(x) for x in os.environ['GGGV_G_LIST'].split(',')])\n",
        "the script's grid is fixed in its text (20 V x 20 g x 250 angles, hours on 2 cores); "
        "the pipeline sets g from GGGV_G_LIST so that both diagrams use the same grid",
    ),
    (
        "gg_diagram_generation/gen_gg_diagrams.py",
        "angles from the environment",
        "alpha_list = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 250)  # for NLP",
        "alpha_list = np.linspace(-0.5 * np.pi, 0.5 * np.pi, int(os.environ.get('GGGV_N_ALPHA', '250')))  # for NLP",
        "number of polar angles of the NLPs (GGGV_N_ALPHA); the output stays on linspace(-pi, pi, 250)",
    ),
    (
        "gg_diagram_generation/gen_gg_diagrams.py",
        "speeds from the environment",
        "    V_list = np.linspace(V_min, V_max, V_N)\n",
        "    V_list = np.linspace(V_min, V_max, V_N)\n"
        "    if 'GGGV_V_LIST' in os.environ:\n"
        "        V_list = np.array([float(x) for x in os.environ['GGGV_V_LIST'].split(',')])\n",
        "speeds from GGGV_V_LIST (same reason as the g grid)",
    ),
    (
        "gg_diagram_generation/gen_diamond_representation.py",
        "velocity frame only",
        "for frame in ['vehicle', 'velocity']:",
        "for frame in ['velocity']:",
        "the global racing line reads only velocity_frame; fitting the vehicle frame too would "
        "double the step's time",
    ),
    (
        "track_processing/gen_3d_track_data.py",
        "track from the environment",
        "step_size = 2.0  # in meter\nvisualize = True",
        "step_size = 2.0  # in meter\nvisualize = False\n"
        "if os.environ.get('GGGV_TRACK') == 'mount_panorama':\n"
        "    track_name_raw = 'mount_panorama_bounds_3d.csv'\n"
        "    processing_method = '3d_track_bounds_to_3d'\n"
        "    track_name_processed = 'mount_panorama_3d.csv'",
        "no plot windows (headless), and Mount Panorama selected by GGGV_TRACK instead of by "
        "editing the comment block",
    ),
    (
        "track_processing/smooth_3d_track.py",
        "track and step from the environment",
        "    visualize=True\n)",
        "    visualize=False,\n    step_size=float(os.environ.get('GGGV_TRACK_STEP_M', '2.0')),\n)",
        "no plot windows, and the smoothing step (the planner's ds) from GGGV_TRACK_STEP_M "
        "(default 2.0 m as upstream; --quick uses a coarse step)",
    ),
    (
        "track_processing/smooth_3d_track.py",
        "Mount Panorama by environment",
        "# Dictionary for cost function of track smoothing.",
        "if os.environ.get('GGGV_TRACK') == 'mount_panorama':\n"
        "    track_name = 'mount_panorama_3d.csv'\n"
        "    track_name_processed = 'mount_panorama_3d_smoothed.csv'\n"
        "# Dictionary for cost function of track smoothing.",
        "Mount Panorama selected by GGGV_TRACK",
    ),
]


def copy_and_patch(src, dst):
    if os.path.exists(dst):
        shutil.rmtree(dst)
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns(".git", "__pycache__", "doc"))
    for d, _, files in os.walk(dst):  # the checkout may be read-only; its copy must not be
        os.chmod(d, 0o755)
        for f in files:
            os.chmod(os.path.join(d, f), 0o644)
    applied = []
    for rel, name, old, new, why in FIXES:
        path = os.path.join(dst, rel)
        with open(path) as f:
            text = f.read()
        n = text.count(old)
        if n != 1:
            sys.exit(f"tumrt_copy: fix '{name}' for {rel} matches {n} times (expected 1); "
                     "TUMRT's text changed")
        with open(path, "w") as f:
            f.write(text.replace(old, new))
        applied.append((rel, name, why))
    return applied


if __name__ == "__main__":
    for rel, name, why in copy_and_patch(sys.argv[1], sys.argv[2]):
        print(f"{rel}: {name}")
