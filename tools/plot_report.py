#!/usr/bin/env python3
"""Draws the figures of `loadcomp demo`'s report from the CSVs it wrote.

    /usr/bin/python3 tools/plot_report.py REPORT_DIR

Reads estimator_comparison.csv, free_motion.csv, thresholds.csv and hand_guiding.csv in
REPORT_DIR and writes the PNGs that report.md embeds (see docs/demo.md). The numbers are
computed by the C++ demo; this script only plots. Exit codes: 0 drawn, 2 usage or missing CSV,
3 matplotlib or numpy not installed (the demo then reports the figures as skipped).
"""

import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the demo still writes report.md without figures
    print(f"plot_report.py: {e}", file=sys.stderr)
    sys.exit(3)

AXES3 = ("x", "y", "z")
WRENCH = ("fx", "fy", "fz", "tx", "ty", "tz")
COLORS = ("tab:red", "tab:green", "tab:blue")
DPI = 110


def load(folder, name):
    """The CSV as a dict of columns (numpy arrays), by header name."""
    path = os.path.join(folder, name)
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {h: data[:, i] for i, h in enumerate(header)}


def save(fig, folder, name):
    fig.savefig(os.path.join(folder, name), dpi=DPI)
    plt.close(fig)
    print(f"  {name}")


def offset_window_end(t, values):
    """The end (s) of the run's first span where `values` is all zero or nan: the offset window,
    during which the contact estimator holds its outputs at zero."""
    live = np.isfinite(values) & (values != 0.0)
    return t[np.argmax(live)] if live.any() else t[-1]


def mark_offset_window(g, t_end, label=True):
    g.axvspan(0.0, t_end, color="0.85", zorder=0,
              label="offset window (outputs held at 0)" if label else None)


def twin_axis(g, t, values, label, ylabel, color="darkgreen"):
    """A right-hand axis on `g` with one curve on its own scale, axis label and ticks in its colour."""
    z = g.twinx()
    z.plot(t, values, color=color, lw=1.0, label=label)
    z.set_ylabel(ylabel, color=color)
    z.tick_params(axis="y", colors=color)
    return z


def legend_entries(g, twin):
    """The legend handles and labels of `g` followed by those of its twin axis."""
    handles, labels = g.get_legend_handles_labels()
    twin_handles, twin_labels = twin.get_legend_handles_labels()
    return handles + twin_handles, labels + twin_labels


def zoom_window(t, length=2.0):
    """A window of `length` s in the middle of the run."""
    mid = 0.5 * (t[0] + t[-1]) + 1.0
    return mid, mid + length


def omega_grid(d, curves, truth, suptitle, scored_from=None):
    """ω per sensor axis: the curves and the truth over the run from 1.5 s (left), their errors
    in the zoom window (right), where the curves overlap. curves: (column prefix, colour, line
    width, label, error label); columns are prefix + axis."""
    t = d["t"]
    z0, z1 = zoom_window(t)
    moving = t >= 1.5  # the script starts at 1 s (its truth jumps there)
    fig, ax = plt.subplots(3, 2, figsize=(12, 8), sharex="col",
                           gridspec_kw={"width_ratios": [2.2, 1]})
    m = (t >= z0) & (t <= z1)
    for i, a in enumerate(AXES3):
        g, e = ax[i, 0], ax[i, 1]
        true_a = d[truth + a]
        for prefix, color, lw, label, error_label in curves:
            g.plot(t[moving], d[prefix + a][moving], color=color, lw=lw, label=label)
            e.plot(t[m], d[prefix + a][m] - true_a[m], color=color, lw=lw, label=error_label)
        g.plot(t[moving], true_a[moving], color="black", lw=1.0, ls="--", label="truth")
        g.axvspan(z0, z1, color="0.9", zorder=0)
        if scored_from is not None:
            g.axvline(scored_from, color="0.4", lw=0.8, ls=":", label="scored from here" if i == 0 else None)
        g.set_ylabel(f"ω{a} (rad/s)")
        e.axhline(0, color="black", lw=0.6)
        e.set_ylabel(f"ω{a} error (rad/s)")
        for x in (g, e):
            x.grid(alpha=0.3)
    ax[0, 0].set_title("Estimates and truth (grey: the window on the right)")
    ax[0, 1].set_title(f"Errors, {z0:.0f}–{z1:.0f} s")
    ax[0, 0].legend(loc="upper right", ncol=4, fontsize=8)
    ax[0, 1].legend(loc="upper right", fontsize=8)
    ax[2, 0].set_xlabel("time (s)")
    ax[2, 1].set_xlabel("time (s)")
    fig.suptitle(suptitle)
    fig.tight_layout()
    return fig


def fig3(d, out):
    scored_from = d["t"][np.argmax(d["scored"] > 0)]
    fig = omega_grid(d, (("diff_w", "tab:orange", 0.6, "KDL diff()", "diff() − truth"),
                         ("kf_w", "tab:blue", 1.2, "Kalman filter", "Kalman filter − truth")),
                     "true_w", "Fig. 3 — angular velocity of the sensor frame (sensor axes): Kalman filter vs KDL diff()",
                     scored_from)
    save(fig, out, "fig3_angular_velocity.png")


def fig4(d, out):
    t = d["t"]
    z0, z1 = zoom_window(t)
    truth = d["true_dwx"]
    scored = t > t[0] + 2.5
    lim = 1.6 * np.max(np.abs(truth[scored])) + 0.5
    fig, ax = plt.subplots(2, 1, figsize=(12, 7.5))
    for g, m, title in ((ax[0], scored, "Full run"),
                        (ax[1], (t >= z0) & (t <= z1), f"Zoom {z0:.0f}–{z1:.0f} s: the FIR's delay")):
        g.plot(t[m], d["diff_dwx"][m], color="0.6", lw=0.5, alpha=0.7, label="diff() twice (clipped)")
        g.plot(t[m], d["fir_dwx"][m], color="tab:green", lw=1.3, label="diff() + Parks–McClellan FIR 20 Hz")
        g.plot(t[m], d["kf_dwx"][m], color="tab:blue", lw=1.3, label="Kalman filter (EKF)")
        g.plot(t[m], truth[m], color="black", lw=1.0, ls="--", label="truth")
        g.set_ylim(-lim, lim)
        g.set_ylabel("ω̇x (rad/s²)")
        g.set_xlabel("time (s)")
        g.set_title(title)
        g.grid(alpha=0.3)
    ax[0].legend(loc="upper right", ncol=4, fontsize=8)
    fig.suptitle("Fig. 4 — angular acceleration, x axis (sensor axes)")
    fig.tight_layout()
    save(fig, out, "fig4_angular_acceleration.png")


def fig5(d, out):
    """The filter's ω against a simulated gyro on the sensor (recorded, not fused)."""
    fig = omega_grid(d, (("gyro_", "tab:orange", 0.5, "gyro, raw", "gyro − truth"),
                         ("omega_", "tab:blue", 1.2, "Kalman filter (pose only)", "filter − truth")),
                     "true_omega_", "Fig. 5 — angular velocity of the sensor frame (sensor axes): the filter vs a gyro, free motion")
    save(fig, out, "fig5_gyro.png")


def fig6(d, out):
    t = d["t"]
    fig, ax = plt.subplots(3, 2, figsize=(12, 8.5), sharex=True,
                           gridspec_kw={"height_ratios": [0.7, 1, 1]})
    gs = ax[0, 0].get_gridspec()
    for g in ax[0, :]:
        g.remove()
    top = fig.add_subplot(gs[0, :])
    offset_end = offset_window_end(t, d["contact_fx"])
    top.plot(t, d["speed"], color="tab:purple", label="speed (m/s)")
    top.plot(t, d["acceleration"], color="tab:gray", label="acceleration (m/s²)")
    top.set_ylabel("m/s, m/s²")
    top.set_title("True motion of the load")
    top.legend(loc="upper right", fontsize=8)
    top.grid(alpha=0.3)
    for row, (names, unit) in enumerate(((WRENCH[:3], "N"), (WRENCH[3:], "N·m")), start=1):
        for col, (prefix, title) in enumerate((("measured_", "measured (offset removed)"),
                                               ("contact_", "estimated contact (Eq. 30, raw)"))):
            g = ax[row, col]
            mark_offset_window(g, offset_end, label=(row, col) == (1, 1))
            for i, n in enumerate(names):
                g.plot(t, d[prefix + n], color=COLORS[i], lw=0.8, label=n)
            g.set_ylabel(f"{'force' if unit == 'N' else 'torque'} ({unit})")
            g.set_title(f"{'Forces' if unit == 'N' else 'Torques'}: {title}")
            g.grid(alpha=0.3)
            g.legend(loc="upper right", ncol=3, fontsize=8)
        # Same scale left and right, so that the residual reads as small as it is.
        lo = min(ax[row, 0].get_ylim()[0], ax[row, 1].get_ylim()[0])
        hi = max(ax[row, 0].get_ylim()[1], ax[row, 1].get_ylim()[1])
        ax[row, 0].set_ylim(lo, hi)
        ax[row, 1].set_ylim(lo, hi)
    ax[2, 0].set_xlabel("time (s)")
    ax[2, 1].set_xlabel("time (s)")
    fig.suptitle("Fig. 6 — free motion, no contact: measured wrench vs estimated contact wrench (sensor axes)")
    fig.tight_layout()
    save(fig, out, "fig6_free_motion.png")


def identification_fig(d, out):
    t = d["t"]
    offset_end = offset_window_end(t, d["contact_fx"])
    fig, ax = plt.subplots(3, 1, figsize=(12, 7.5), sharex=True)
    twins = []
    for i, n in enumerate(WRENCH[:3]):
        g = ax[i]
        mark_offset_window(g, offset_end, label=i == 0)
        g.plot(t, d["contact_" + n], color="0.75", lw=0.6, label="residual with true Φ (for scale)")
        g.plot(t, d["model1_" + n] - d["contact_" + n], color="tab:orange", lw=0.8,
               label="true Φ ± 2 % − true Φ")
        g.axhline(0, color="black", lw=0.5)
        g.set_ylabel(f"{n} (N)")
        g.grid(alpha=0.3)
        # The identified parameters' difference is far smaller: on its own scale, in mN.
        z = twin_axis(g, t, 1e3 * (d["model0_" + n] - d["contact_" + n]),
                      "identified Φ − true Φ (right axis, mN)", "identified − true (mN)")
        twins.append(z)
        lim = 1.1 * np.max(np.abs(g.get_ylim()))
        g.set_ylim(-lim, lim)
        zlim = 1.1 * np.max(np.abs(z.get_ylim()))
        z.set_ylim(-zlim, zlim)
    ax[0].legend(*legend_entries(ax[0], twins[0]), loc="upper right", ncol=4, fontsize=8)
    ax[2].set_xlabel("time (s)")
    fig.suptitle("Free motion: what each set of load parameters adds to the contact residual of the true ones (raw Eq. 30)")
    fig.tight_layout()
    save(fig, out, "identification_free_motion.png")


def fig7(d, out):
    t = d["t"]
    fig, ax = plt.subplots(6, 1, figsize=(12, 12.5), sharex=True)
    twins = []
    for i, n in enumerate(WRENCH):
        g = ax[i]
        th, fm, c = d["threshold_" + n], d["fmin_" + n], d["contact_" + n]
        g.fill_between(t, -th, th, color="tab:green", alpha=0.2, lw=0, label="adaptive ±F_th (Eq. 32)")
        g.plot(t, fm, color="tab:red", ls="--", lw=1.0, label="fixed ±F_min")
        g.plot(t, -fm, color="tab:red", ls="--", lw=1.0)
        g.plot(t, c, color="tab:blue", lw=0.7, label="raw contact estimate")
        over = np.abs(c) > fm
        if over.any():
            g.plot(t[over], c[over], ".", color="tab:red", ms=2, label="above F_min (false positive)")
        unit = "N" if i < 3 else "N·m"
        g.set_ylabel(f"{n} ({unit})")
        g.grid(alpha=0.3)
        lim = 1.15 * max(np.max(th), np.max(np.abs(c)), np.max(fm))
        g.set_ylim(-lim, lim)
        # The band's adaptation is small against its noise floor: F_th on its own scale.
        z = twin_axis(g, t, th, "F_th, right axis (zoomed)", f"F_th ({unit})")
        z.ticklabel_format(axis="y", useOffset=False)
        twins.append(z)
    fig.legend(*legend_entries(ax[0], twins[0]), loc="upper center", ncol=5, fontsize=8,
               bbox_to_anchor=(0.5, 0.965))
    ax[-1].set_xlabel("time (s)")
    fig.suptitle("Fig. 7 — free motion with 2 % load-parameter errors: raw contact estimate vs thresholds (no contact)")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    save(fig, out, "fig7_thresholds.png")


def fig8(d, out):
    t = d["t"]
    offset_end = offset_window_end(t, d["raw_fx"])
    fig, ax = plt.subplots(2, 1, figsize=(12, 7.5), sharex=True)
    for row, names, unit in ((0, WRENCH[:3], "N"), (1, WRENCH[3:], "N·m")):
        g = ax[row]
        mark_offset_window(g, offset_end, label=row == 0)
        for i, n in enumerate(names):
            g.plot(t, d["raw_" + n], color=COLORS[i], lw=0.6, alpha=0.35, label=f"{n} raw")
        for i, n in enumerate(names):
            g.plot(t, d["filtered_" + n], color=COLORS[i], lw=1.4, label=f"{n} filtered")
        g.set_ylabel(f"{'force' if unit == 'N' else 'torque'} ({unit})")
        g.grid(alpha=0.3)
        g.legend(loc="upper left", ncol=4, fontsize=8)
    # What the filter makes of the first impact, on its own scale.
    m = (t >= 11.9) & (t <= 12.8)
    inset = ax[0].inset_axes([0.52, 0.06, 0.3, 0.42])
    for i, n in enumerate(WRENCH[:3]):
        inset.plot(t[m], d["filtered_" + n][m], color=COLORS[i], lw=1.2)
        inset.plot(t[m], d["human_" + n][m], color=COLORS[i], lw=0.8, ls="--")
    peak = max(np.max(np.abs(d["filtered_" + n][m])) for n in WRENCH[:3])
    leak = max(np.max(np.abs(d["human_" + n][m])) for n in WRENCH[:3])
    inset.set_title(f"impact at 12 s: filtered (solid, peak {peak:.2f} N), human output (dashed, "
                    f"peak {leak:.2f} N)", fontsize=7)
    inset.tick_params(labelsize=7)
    inset.grid(alpha=0.3)
    ax[0].indicate_inset_zoom(inset, edgecolor="0.4")
    ax[1].set_xlabel("time (s)")
    ax[0].set_title("Contact force at the sensor (sensor axes): pushes 1–10 s, impacts (40 N, 15 ms) at 12 s and 14 s")
    fig.suptitle("Fig. 8 — hand guiding: contact estimate not filtered (light) and filtered (dark), one colour per axis")
    fig.tight_layout()
    save(fig, out, "fig8_hand_guiding.png")


def trajectory_fig(d, out):
    t = d["t"]
    fig, ax = plt.subplots(3, 1, figsize=(12, 9), sharex=True, gridspec_kw={"height_ratios": [1.3, 0.7, 1]})
    for i, a in enumerate(AXES3):
        ax[0].plot(t, 1e3 * d[f"ref_p{a}"], color=COLORS[i], lw=1.3, label=f"reference {a}")
        ax[0].plot(t, 1e3 * d[f"robot_p{a}"], color=COLORS[i], lw=0.8, ls=":", label=f"robot {a}")
    ax[0].set_ylabel("position − start (mm)")
    ax[0].set_title("Admittance reference of the sensor origin (base axes) and the robot tracking it")
    ax[0].legend(loc="upper left", ncol=3, fontsize=8)
    ax[1].plot(t, 1e3 * d["ref_speed"], color="tab:purple")
    ax[1].axhline(250, color="tab:red", ls="--", lw=0.8, label="speed limit 250 mm/s")
    ax[1].set_ylabel("reference speed (mm/s)")
    ax[1].legend(loc="upper right", fontsize=8)
    for i, a in enumerate(AXES3):
        ax[2].plot(t, d[f"true_force_base_{a}"], color=COLORS[i], lw=1.0, label=f"true human force {a}")
        ax[2].plot(t, d[f"human_force_base_{a}"], color=COLORS[i], lw=1.0, ls="--",
                   label=f"admittance input {a}")
    ax[2].set_ylabel("force (N, base axes)")
    ax[2].set_xlabel("time (s)")
    ax[2].set_ylim(-15, 15)
    ax[2].set_title("True force of the human on the load (impacts clipped at ±15 N) and the controller's input")
    ax[2].legend(loc="upper right", ncol=3, fontsize=8)
    for g in ax:
        g.grid(alpha=0.3)
    fig.suptitle("Hand guiding in closed loop: the trajectory the admittance controller produced")
    fig.tight_layout()
    save(fig, out, "admittance_trajectory.png")


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = argv[1]
    try:
        ec = load(folder, "estimator_comparison.csv")
        fm = load(folder, "free_motion.csv")
        th = load(folder, "thresholds.csv")
        hg = load(folder, "hand_guiding.csv")
    except OSError as e:
        print(f"plot_report.py: {e}", file=sys.stderr)
        return 2
    fig3(ec, folder)
    fig4(ec, folder)
    fig5(fm, folder)
    fig6(fm, folder)
    identification_fig(fm, folder)
    fig7(th, folder)
    fig8(hg, folder)
    trajectory_fig(hg, folder)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
