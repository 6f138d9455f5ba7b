#!/usr/bin/python3
"""Plots of the examples (examples/) from the CSV files they write, with matplotlib.

    plot_examples.py EXAMPLES_DIR OUT_DIR [NAME ...]

EXAMPLES_DIR holds one directory per example (<build>/examples/<name>/, as `ctest -L example`
leaves them); OUT_DIR gets <name>.png and <name>.svg for each example named (default: every one
whose CSV files are there). Exits non-zero if a named example's CSV is missing or unreadable.
scripts/update_plots.sh runs it into docs/images/; the test `example_plots` into the build.
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 8,
    "legend.framealpha": 0.85,
    "axes.formatter.useoffset": False,
    "axes.xmargin": 0,
    "axes.formatter.limits": (-3, 4),
    "svg.hashsalt": "gendyn",  # the same SVG for the same data
})


def read(path):
    """A CSV file as {column: array}; columns that are not numbers stay strings."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        try:
            columns[name] = np.array([float(v) if v else np.nan for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return columns


def figure(title, panels, height=2.3):
    fig, axes = plt.subplots(panels, 1, figsize=(8.5, 0.8 + height * panels), sharex=True, squeeze=False,
                             layout="constrained")
    fig.suptitle(title, fontsize=11)
    return fig, axes[:, 0]


def panel(ax, title, ylabel, t, series, log=False, styles=None):
    for label, y in series:
        style = (styles or {}).get(label, {})
        ax.plot(t, y, label=label, linewidth=1.2, **style)
    ax.set_title(title, loc="left", fontsize=9)
    ax.set_ylabel(ylabel)
    if log:
        ax.set_yscale("log")
    ax.legend(loc="best")


def save(fig, out, name):
    """OUT/NAME.png and OUT/NAME.svg, without the date or version that would make them differ per run."""
    for ext, meta in (("png", {"Software": None}), ("svg", {"Date": None})):
        fig.savefig(out / f"{name}.{ext}", metadata=meta)
    plt.close(fig)


def finish(fig, axes, out, name, xlabel="time (s)"):
    axes[-1].set_xlabel(xlabel)
    save(fig, out, name)


def update_rate(d, out):
    e, s = read(d / "errors.csv"), read(d / "sweep.csv")
    fig = plt.figure(figsize=(8.5, 5.4), layout="constrained")
    fig.suptitle("report_rrr, computed torque: position error and the update rate", fontsize=11)
    top, bottom = fig.subplots(2, 1)
    panel(top, "max joint position error at two update rates", "error (mrad)", e["t"],
          [("150 Hz", 1e3 * e["error_150hz"]), ("1000 Hz", 1e3 * e["error_1000hz"])])
    top.set_xlabel("time (s)")
    bottom.loglog(s["rate_hz"], s["max_error_rad"], "o-", label="max error")
    bottom.loglog(s["rate_hz"], s["rms_error_rad"], "s-", label="rms error")
    bottom.margins(x=0.03)
    bottom.set_title("sweep over update rates", loc="left", fontsize=9)
    bottom.set_xlabel("update rate (Hz)")
    bottom.set_ylabel("error (rad)")
    bottom.legend()
    save(fig, out, "update_rate")


def one_link_motor(d, out):
    m, v = read(d / "motion.csv"), read(d / "voltage.csv")
    fig, axes = figure("one-link motor, off-line control at 1000 Hz", 4)
    for s in range(3):
        rows = m["seq"] == s + 1
        panel(axes[s], f"sequence {s + 1}: position", "angle (rad)", m["t"][rows],
              [("desired", m["q_desired"][rows]), ("replayed voltages, open loop", m["q_replayed"][rows])],
              styles={"desired": {"linestyle": "--", "color": "black", "zorder": 3}})
    noisy = {"rasterized": True}  # 30 000 quantised samples: a bitmap inside the SVG
    panel(axes[3], "the voltage file (12-bit D/A)", "voltage (V)", v["t"],
          [(f"sequence {s}", v[f"v_seq{s}"]) for s in (1, 2, 3)], styles={f"sequence {s}": noisy for s in (1, 2, 3)})
    finish(fig, axes, out, "one_link_motor")


def simulated_loop(d, out):
    c = read(d / "loop.csv")
    fig, axes = figure("puma3_simplified: computed torque in a ServoCycle at 1 kHz, E-stop at 4 s", 2, 2.8)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j in range(3):
        axes[0].plot(c["t"], c[f"q{j + 1}"], color=colors[j], linewidth=1.3, label=f"q{j + 1}")
        axes[0].plot(c["t"], c[f"q{j + 1}_des"], color=colors[j], linewidth=1, linestyle="--", label=f"q{j + 1} desired")
    axes[0].set_title("joint positions", loc="left", fontsize=9)
    axes[0].set_ylabel("angle (rad)")
    axes[0].legend(ncol=2)
    panel(axes[1], "torque commands (the D/A's values)", "torque (N m)", c["t"], [(f"tau{j}", c[f"tau{j}"]) for j in (1, 2, 3)])
    for ax in axes:
        ax.axvline(4.0, color="red", linewidth=0.8, linestyle=":")
    axes[1].annotate("E-stop", (4.0, axes[1].get_ylim()[1]), xytext=(4, -12), textcoords="offset points", color="red")
    finish(fig, axes, out, "simulated_loop")


def puma_controllers(d, out):
    e = read(d / "errors.csv")
    fig, axes = figure("puma3_simplified: max joint error per controller", 1, 3.2)
    panel(axes[0], "max joint position error (log scale)", "error (rad)", e["t"],
          [("PD", e["pd"]), ("PD + gravity", e["pd_gravity"]), ("PD + feedforward", e["pd_feedforward"]),
           ("inverse dynamics", e["inverse_dynamics"])], log=True)
    finish(fig, axes, out, "puma_controllers")


def task_space_controllers(d, out):
    e = read(d / "errors.csv")
    fig, axes = figure("puma3_simplified: passivity, robust and task-space control", 5, 2.0)
    panel(axes[0], "max joint error, quintic move (log scale)", "error (rad)", e["t"],
          [("PD", e["pd"]), ("passivity PD", e["passivity_pd"])], log=True)
    panel(axes[1], "max joint error under a 4 / 2 N m unmodelled load", "error (rad)", e["t"],
          [("computed torque", e["computed_torque_loaded"]), ("robust inverse dynamics", e["robust_loaded"])])
    panel(axes[2], "impedance control: contact force", "force (N)", e["t"],
          [("measured f_z", e["impedance_force"]), ("K_d (z - z_d)", e["impedance_kd_depth"])],
          styles={"K_d (z - z_d)": {"linestyle": "--"}})
    ax = axes[3]
    ax.plot(e["t"], e["parallel_force_error"], label="force error (N)", linewidth=1.2)
    ax.set_ylabel("force error (N)")
    ax.set_title("parallel force/position control", loc="left", fontsize=9)
    right = ax.twinx()
    right.plot(e["t"], 1e3 * e["parallel_tangential_error"], color="C1", label="tangential error (mm)", linewidth=1.2)
    right.set_ylabel("tangential error (mm)")
    right.grid(False)
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="best")
    panel(axes[4], "Cartesian line through the DLS inverse kinematics: tool distance from the line", "distance (µm)",
          e["t"], [("computed torque on the IK references", 1e6 * e["line_offset"])])
    finish(fig, axes, out, "task_space_controllers")


def adaptive_controllers(d, out):
    e = read(d / "errors.csv")
    frozen = {"linestyle": "--"}
    fig, axes = figure("puma3_simplified: adaptive control from an estimate of half the base parameters", 3, 2.4)
    panel(axes[0], "max joint error, adaptive passivity-based (Slotine-Li)", "error (rad)", e["t"],
          [("adaptive", e["passivity_adaptive"]), ("estimate frozen", e["passivity_frozen"])], log=True,
          styles={"estimate frozen": frozen})
    panel(axes[1], "max joint error, adaptive inverse dynamics", "error (rad)", e["t"],
          [("adaptive", e["id_adaptive"]), ("estimate frozen", e["id_frozen"])], log=True,
          styles={"estimate frozen": frozen})
    panel(axes[2], "torque prediction error on the path, max |Y (beta_hat - beta)|", "error (N m)", e["t"],
          [("passivity, adaptive", e["pred_passivity_adaptive"]), ("inverse dynamics, adaptive", e["pred_id_adaptive"]),
           ("estimate frozen", e["pred_passivity_frozen"])], log=True, styles={"estimate frozen": frozen})
    finish(fig, axes, out, "adaptive_controllers")


def crs_arm(d, out):
    c, g = read(d / "tracking.csv"), read(d / "torques.csv")
    runs = [("PD + FF, nominal model", "heavy_pdff_nominal"), ("CT, nominal model", "heavy_ct_nominal"),
            ("PD + FF, heavy model", "heavy_pdff_heavy"), ("CT, heavy model", "heavy_ct_heavy")]
    fig, axes = figure("CRS arm, lab trajectory: PD + feedforward vs computed torque (CT), friction compensated", 6, 1.9)
    panel(axes[0], "desired joint angles (q1 = q2 = th2m, q3 = th3m - th2m)", "angle (rad)", c["t"],
          [("q1 = q2", c["q2_des"]), ("q3", c["q3_des"])])
    panel(axes[1], "normal arm: joint 2 error", "error (mrad)", c["t"],
          [("PD + FF", 1e3 * c["normal_pdff_e2"]), ("computed torque", 1e3 * c["normal_ct_e2"])])
    panel(axes[2], "heavy arm: joint 2 error (controller model nominal or heavy)", "error (mrad)", c["t"],
          [(label, 1e3 * c[f"{key}_e2"]) for label, key in runs])
    panel(axes[3], "heavy arm: joint 3 error", "error (mrad)", c["t"], [(label, 1e3 * c[f"{key}_e3"]) for label, key in runs])
    panel(axes[4], "heavy arm: tool-point position error", "error (mm)", c["t"],
          [(label, c[f"{key}_tool_mm"]) for label, key in runs])
    panel(axes[5], "heavy arm: joint 2 torque command", "torque (command units)", g["t"],
          [(label, g[f"{key}_tau2"]) for label, key in runs])
    finish(fig, axes, out, "crs_arm")


def ur3_pick_place(d, out):
    c = read(d / "cycle.csv")
    names = list(read(d / "sizing.csv")["joint"])
    n = len(names)
    fig, axes = figure("ur3: pick-and-place cycle, minimum-snap moves, computed torque", 4, 2.2)
    panel(axes[0], "desired joint positions (the actual ones lie on them)", "angle (rad)", c["t"],
          [(names[j], c[f"q_des{j + 1}"]) for j in range(n)])
    panel(axes[1], "joint velocities", "velocity (rad/s)", c["t"], [(names[j], c[f"qd{j + 1}"]) for j in range(n)])
    panel(axes[2], "computed-torque commands", "torque (N m)", c["t"], [(names[j], c[f"tau{j + 1}"]) for j in range(n)])
    panel(axes[3], "tracking error", "error (µrad, µm)", c["t"],
          [("max joint error (µrad)", 1e6 * c["joint_err"]), ("tool point (µm)", 1e6 * c["tool_err"])])
    for ax in axes[:3]:
        ax.legend(ncol=3, loc="best")
    finish(fig, axes, out, "ur3_pick_place")


def floating_zero_g(d, out):
    c = read(d / "motion.csv")
    fig, axes = figure("solo12 in zero gravity: the legs swing, the base turns, the centre of mass does not notice", 3, 2.4)
    panel(axes[0], "leg joints and the base's rotation from its start", "angle (rad)", c["t"],
          [("FL_HFE", c["q_FL_HFE"]), ("FL_KFE", c["q_FL_KFE"]), ("HR_HFE", c["q_HR_HFE"]), ("HR_KFE", c["q_HR_KFE"]),
           ("base rotation", c["base_angle"])])
    panel(axes[1], "centre of mass (a straight line at constant speed)", "position (m)", c["t"],
          [("x", c["com_x"]), ("y", c["com_y"]), ("z", c["com_z"])])
    floor = 1e-16
    panel(axes[2], "distance of the centre of mass from its line, and the momentum's change (relative)", "error", c["t"],
          [("centre of mass (m)", np.maximum(c["com_line_error"], floor)), ("momentum", np.maximum(c["momentum_error"], floor))], log=True)
    finish(fig, axes, out, "floating_zero_g")


def quadruped_stand(d, out):
    m, f = read(d / "motion.csv"), read(d / "forces.csv")
    fig, axes = figure("solo12 standing on a compliant ground, whole-body QP at 1 kHz: sway, then a lateral push", 4, 2.2)
    t = m["t"]
    push = t[m["push"] > 0]
    ref = {"linestyle": "--", "color": "black"}
    panel(axes[0], "centre of mass against its reference (relative to the start)", "position (mm)", t,
          [("y", 1e3 * (m["com_y"] - m["com_y"][0])), ("z", 1e3 * (m["com_z"] - m["com_z"][0])),
           ("reference", 1e3 * (m["com_ref_y"] - m["com_ref_y"][0]))], styles={"reference": ref})
    axes[0].plot(t, 1e3 * (m["com_ref_z"] - m["com_ref_z"][0]), **ref)
    floor = 1e-9
    panel(axes[1], "CoM error (m), base orientation error (rad), largest foot displacement (m: the tangential springs; none slid)",
          "error", t, [("CoM", np.maximum(m["com_error"], floor)), ("orientation", np.maximum(m["orientation_error"], floor)),
                       ("foot displacement", np.maximum(m["foot_slip"], floor))], log=True)
    feet = ("FL", "FR", "HL", "HR")
    panel(axes[2], "normal forces: the ground's (lines) and the controller's (dotted)", "force (N)", f["t"],
          [(n, f[f"fn_{n}"]) for n in feet])
    for i, n in enumerate(feet):
        axes[2].plot(f["t"], f[f"wbc_fn_{n}"], linestyle=":", color=f"C{i}", linewidth=1.0)
    panel(axes[3], "|tangential| / normal force: the ground's (lines) and the controller's (dotted)", "ratio", f["t"],
          [(n, f[f"ratio_{n}"]) for n in feet] + [("controller's μ", np.full_like(f["t"], 0.5)),
                                                  ("its pyramid's side, μ/√2", np.full_like(f["t"], 0.5 / np.sqrt(2)))],
          styles={"controller's μ": {"linestyle": "--", "color": "black"},
                  "its pyramid's side, μ/√2": {"linestyle": ":", "color": "black"}})
    for i, n in enumerate(feet):
        axes[3].plot(f["t"], f[f"wbc_ratio_{n}"], linestyle=":", color=f"C{i}", linewidth=1.0)
    for ax in axes:
        if len(push):
            ax.axvspan(push[0], push[-1] + 0.005, color="red", alpha=0.15, linewidth=0)
    axes[0].text(push[0] if len(push) else 0, axes[0].get_ylim()[1], " push", color="red", va="top", fontsize=8)
    finish(fig, axes, out, "quadruped_stand")


def mppi_ur3(d, out):
    c, y = read(d / "tracking.csv"), read(d / "cycles.csv")
    names = list(read(d / "summary.csv")["joint"][:6])
    t, n = c["t"], len(names)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    deg = 180 / np.pi
    err = {key: deg * np.array([c[f"{key}{j + 1}"] - c[f"q_ref{j + 1}"] for j in range(n)]) for key in ("q", "q_ff")}
    fig, axes = figure("ur3: MPPI, 512 rollouts x 30 steps a cycle on the batched forward dynamics, 100 Hz", 6, 2.0)
    ax = axes[0]
    for j in range(n):
        ax.plot(t, c[f"q{j + 1}"], color=colors[j], linewidth=1.2, label=names[j])
        ax.plot(t, c[f"q_ref{j + 1}"], color="black", linewidth=0.7, linestyle="--")
    ax.set_title("joint positions, gravity baseline (reference dashed)", loc="left", fontsize=9)
    ax.set_ylabel("angle (rad)")
    ax.legend(ncol=3, loc="best")
    panel(axes[1], "tracking error, gravity baseline", "error (deg)", t, [(names[j], err["q"][j]) for j in range(n)])
    panel(axes[2], "largest joint error (log scale)", "error (deg)", t,
          [("gravity baseline", np.maximum(np.abs(err["q"]).max(axis=0), 1e-4)),
           ("feedforward baseline", np.maximum(np.abs(err["q_ff"]).max(axis=0), 1e-4))], log=True)
    panel(axes[3], "torque commands, gravity baseline: shoulder and elbow", "torque (N m)", t,
          [(names[j], c[f"tau{j + 1}"]) for j in range(3)])
    panel(axes[4], "torque commands, gravity baseline: wrists", "torque (N m)", t,
          [(names[j], c[f"tau{j + 1}"]) for j in range(3, n)], styles={names[j]: {"color": colors[j]} for j in range(3, n)})
    panel(axes[5], "MPPI compute per control cycle (this build, this machine; timing is not checked)", "time (ms)", y["t"],
          [("gravity baseline", y["compute_ms"]), ("feedforward baseline", y["compute_ms_ff"]),
           ("control period", np.full_like(y["t"], 10.0))], styles={"control period": {"linestyle": "--", "color": "black"}})
    axes[5].set_ylim(bottom=0)
    for ax in axes[1:5]:
        ax.legend(ncol=3, loc="best")
    finish(fig, axes, out, "mppi_ur3")


PLOTS = {f.__name__: f for f in (update_rate, one_link_motor, simulated_loop, puma_controllers, task_space_controllers,
                                 adaptive_controllers, crs_arm, ur3_pick_place, floating_zero_g,
                                 quadruped_stand, mppi_ur3)}


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 1
    examples, out = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    names = argv[3:] or [n for n in PLOTS if (examples / n).is_dir()]
    out.mkdir(parents=True, exist_ok=True)
    status = 0
    for name in names:
        if name not in PLOTS:
            print(f"plot_examples: no plot for '{name}' (one of {', '.join(PLOTS)})", file=sys.stderr)
            status = 1
            continue
        try:
            PLOTS[name](examples / name, out)
            print(f"{out / name}.png, .svg")
        except (OSError, KeyError, ValueError, IndexError) as e:
            print(f"plot_examples: {name}: {type(e).__name__}: {e}", file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
