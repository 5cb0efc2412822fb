#!/usr/bin/python3
"""Plots of a quadctl_sim run, like the paper's figures.

    /usr/bin/python3 plot.py --dir DIR [--scenario NAME] [--dpi N]

Reads DIR/log.csv and DIR/metrics.json and writes PNGs into DIR:
  twist: fig8_twist.png        orientation and body angular velocity, per axis (Fig. 8)
  turn:  fig10_turn.png        yaw rate, yaw, top view of CoM and feet (Fig. 10) + forward speed
  gaits: fig12_gaits.png       gait / contact pattern, speed, height (Fig. 12)
         fig13_foot.png        front-left foot in the x-z plane, whole run and one cycle (Fig. 13)
  push:  fig15_push.png        CoM velocity and position around the kicks (Fig. 15)
         fig16_push_foot.png   front-left y contact force and y motion; footsteps (Fig. 16)
  stand: stand.png             height, contact-force sum, torques
  all:   torques.png           joint torques against the effort limits
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LEGS = ["FL", "FR", "RL", "RR"]
GAITS = ["stand", "static-walk", "trot-walk", "trot", "trot-run"]
GAIT_COLORS = ["#eeeeee", "#cfe8ff", "#d8f5d0", "#fff1c2", "#ffd6d6"]
REF = dict(color="tab:red", lw=1.2, label="reference")
CMD = dict(color="tab:gray", lw=1.0, ls="--", label="command")
MEAS = dict(color="black", lw=1.0, label="measured")


def load(d):
    path = os.path.join(d, "log.csv")
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.genfromtxt(path, delimiter=",", skip_header=1)
    if data.ndim == 1:
        data = data[None, :]
    log = {n: data[:, i] for i, n in enumerate(names)}
    with open(os.path.join(d, "metrics.json")) as f:
        metrics = json.load(f)
    return log, metrics


def window(log, t0=0.0):
    """Rows with scenario time >= t0."""
    m = log["ts"] >= t0 - 1e-9
    return {k: v[m] for k, v in log.items()}


def shade_pushes(ax, metrics):
    for t in metrics.get("push_times_s", []):
        ax.axvspan(t - 0.1, t + 0.6, color="0.85", zorder=0)


def shade_gaits(ax, L):
    g = L["gait"].astype(int)
    t = L["ts"]
    start = 0
    for i in range(1, len(g) + 1):
        if i == len(g) or g[i] != g[start]:
            gi = g[start] if 0 <= g[start] < len(GAITS) else 0
            ax.axvspan(t[start], t[min(i, len(t) - 1)], color=GAIT_COLORS[gi], zorder=0, lw=0)
            start = i


def title(fig, metrics, extra=""):
    robot = metrics.get("robot", "a1").upper()
    fig.suptitle("%s %s, %s plant  (%s%s)  %s" % (robot, metrics["scenario"], metrics.get("plant", "?"),
                                                 "PASS" if metrics["pass"] else "FAIL",
                                                 ", FELL" if metrics["fell"] else "", extra), fontsize=10)


DPI = 90


def save(fig, d, name):
    p = os.path.join(d, name)
    fig.savefig(p, dpi=DPI)
    plt.close(fig)
    print("  wrote", p)


def fig_twist(L, M, d):
    fig, ax = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    for i, (a, w) in enumerate([("roll", "wx"), ("pitch", "wy"), ("yaw", "wz")]):
        ax[i, 0].plot(L["ts"], L["ref_" + a], **REF)
        ax[i, 0].plot(L["ts"], L[a], **MEAS)
        ax[i, 0].set_ylabel(a + " [rad]")
        ax[i, 1].plot(L["ts"], L["cmd_" + w], **CMD)
        ax[i, 1].plot(L["ts"], L["ref_" + w], **REF)
        ax[i, 1].plot(L["ts"], L[w], **MEAS)
        ax[i, 1].set_ylabel(w + " body [rad/s]")
    ax[0, 0].legend(fontsize=8)
    ax[0, 1].legend(fontsize=8)
    ax[2, 0].set_xlabel("t [s]")
    ax[2, 1].set_xlabel("t [s]")
    title(fig, M, "max orientation error %.3f rad" % M["max_orientation_error_rad"])
    fig.tight_layout()
    save(fig, d, "fig8_twist.png")


def top_view(ax, L, stride=1):
    ax.plot(L["com_x"], L["com_y"], color="black", lw=1.2, label="CoM")
    for l, c in zip(LEGS, ["tab:blue", "tab:orange", "tab:green", "tab:purple"]):
        st = L[l + "_contact"] > 0.5
        ax.plot(L[l + "_x"][st][::stride], L[l + "_y"][st][::stride], ".", ms=1.5, color=c, label=l + " (stance)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7, markerscale=5)


def fig_turn(L, M, d):
    fig = plt.figure(figsize=(12, 7.5))
    a = fig.add_subplot(2, 2, 1)
    a.plot(L["ts"], L["cmd_wz"], **CMD)
    a.plot(L["ts"], L["ref_wz"], **REF)
    a.plot(L["ts"], L["wz"], **MEAS)
    a.set_ylabel("yaw rate [rad/s]")
    a.legend(fontsize=8)
    a.set_title("yaw-rate RMS error %.3f rad/s" % M["rms_yaw_rate_error_radps"], fontsize=9)
    b = fig.add_subplot(2, 2, 3, sharex=a)
    b.plot(L["ts"], L["ref_yaw"], **REF)
    b.plot(L["ts"], L["yaw"], **MEAS)
    b.set_ylabel("yaw [rad]")
    b.set_xlabel("t [s]")
    c = fig.add_subplot(2, 2, 2)
    c.plot(L["ts"], L["cmd_vx"], **CMD)
    c.plot(L["ts"], L["v_fwd"], **MEAS)
    c.set_ylabel("forward speed [m/s]")
    c.set_xlabel("t [s]")
    c.set_title("forward-speed RMS error %.3f m/s" % M["rms_forward_speed_error_mps"], fontsize=9)
    c.legend(fontsize=8)
    e = fig.add_subplot(2, 2, 4)
    top_view(e, L)
    title(fig, M)
    fig.tight_layout()
    save(fig, d, "fig10_turn.png")


def fig_gaits(L, M, d):
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True, gridspec_kw=dict(height_ratios=[1.2, 1, 1]))
    for k, l in enumerate(LEGS):
        ref = L[l + "_stance_ref"] > 0.5
        meas = L[l + "_contact"] > 0.5
        y = 3 - k
        ax[0].fill_between(L["ts"], y - 0.4, y + 0.0, where=ref, step="post", color="tab:red", alpha=0.6, lw=0)
        ax[0].fill_between(L["ts"], y + 0.0, y + 0.4, where=meas, step="post", color="black", alpha=0.7, lw=0)
    ax[0].set_yticks([3, 2, 1, 0])
    ax[0].set_yticklabels(LEGS)
    ax[0].set_title("stance: planned (red, lower half) / measured contact (black, upper half); "
                    "background = gait: " + ", ".join("%s=%s" % (g, c) for g, c in zip(GAITS, ["grey", "blue", "green",
                                                                                               "yellow", "red"])),
                    fontsize=8)
    shade_gaits(ax[0], L)
    ax[1].plot(L["ts"], L["cmd_vx"], **CMD)
    ax[1].plot(L["ts"], L["ref_vx"], **REF)
    ax[1].plot(L["ts"], L["v_fwd"], **MEAS)
    ax[1].set_ylabel("forward speed [m/s]")
    ax[1].legend(fontsize=8)
    shade_gaits(ax[1], L)
    ax[2].plot(L["ts"], L["ref_z"], **REF)
    ax[2].plot(L["ts"], L["com_z"], **MEAS)
    ax[2].set_ylabel("CoM height [m]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend(fontsize=8)
    shade_gaits(ax[2], L)
    title(fig, M, "gaits seen: %s; max height error outside trot-run %.3f m" %
          (", ".join(M.get("gaits_seen", [])), M["max_height_error_m"]))
    fig.tight_layout()
    save(fig, d, "fig12_gaits.png")

    fig, ax = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw=dict(width_ratios=[2.5, 1]))
    ax[0].plot(L["FL_ref_x"], L["FL_ref_z"], color="tab:red", lw=0.8, label="planned")
    ax[0].plot(L["FL_x"], L["FL_z"], color="black", lw=0.8, label="measured")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("z [m]")
    ax[0].set_title("front-left foot, whole run", fontsize=9)
    ax[0].legend(fontsize=8)
    # One cycle at the highest speed plateau: the swing whose start is closest to the speed peak.
    lift = np.where(np.diff((L["FL_stance_ref"] > 0.5).astype(int)) == -1)[0]
    if len(lift) >= 2:
        tpk = L["ts"][np.argmax(L["cmd_vx"])]
        i = np.argmin(np.abs(L["ts"][lift] - tpk))
        i = min(i, len(lift) - 2)
        s = slice(lift[i], lift[i + 1] + 1)
        ax[1].plot(L["FL_ref_x"][s], L["FL_ref_z"][s], color="tab:red", lw=1.2, label="planned")
        ax[1].plot(L["FL_x"][s], L["FL_z"][s], color="black", lw=1.2, label="measured")
        ax[1].set_title("one gait cycle at t = %.1f s" % L["ts"][lift[i]], fontsize=9)
    ax[1].set_xlabel("x [m]")
    ax[1].set_ylabel("z [m]")
    title(fig, M)
    fig.tight_layout()
    save(fig, d, "fig13_foot.png")


def fig_push(L, M, d):
    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for j, a in enumerate(["x", "y"]):
        ax[0, j].plot(L["ts"], L["ref_v" + a], **REF)
        ax[0, j].plot(L["ts"], L["com_v" + a], **MEAS)
        ax[0, j].set_ylabel("CoM v%s [m/s]" % a)
        ax[1, j].plot(L["ts"], L["ref_" + a], **REF)
        ax[1, j].plot(L["ts"], L["com_" + a], **MEAS)
        ax[1, j].set_ylabel("CoM %s [m]" % a)
        ax[1, j].set_xlabel("t [s]")
        for r in range(2):
            shade_pushes(ax[r, j], M)
    ax[0, 0].legend(fontsize=8)
    title(fig, M, "kicks %.1f N s; return distance %.3f m after %.0f s" %
          (M.get("push_impulse_Ns", float("nan")), M.get("return_distance_m", float("nan")), 3.0))
    fig.tight_layout()
    save(fig, d, "fig15_push.png")

    fig = plt.figure(figsize=(12, 6.5))
    a = fig.add_subplot(2, 2, 1)
    a.plot(L["ts"], L["FL_fref_y"], **dict(REF, label="planned"))
    a.plot(L["ts"], L["FL_f_y"], **MEAS)
    a.set_ylabel("FL contact force y [N]")
    a.legend(fontsize=8)
    shade_pushes(a, M)
    b = fig.add_subplot(2, 2, 3, sharex=a)
    b.plot(L["ts"], L["FL_ref_y"], **dict(REF, label="planned"))
    b.plot(L["ts"], L["FL_y"], **MEAS)
    b.set_ylabel("FL foot y [m]")
    b.set_xlabel("t [s]")
    shade_pushes(b, M)
    c = fig.add_subplot(1, 2, 2)
    top_view(c, L)
    c.set_title("footsteps (stance positions) and CoM", fontsize=9)
    title(fig, M)
    fig.tight_layout()
    save(fig, d, "fig16_push_foot.png")


def fig_stand(L, M, d):
    fig, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    ax[0].plot(L["ts"], L["z"], **MEAS)
    ax[0].set_ylabel("trunk height [m]")
    mg = np.nanmedian(L["fz_sum"][L["ts"] > 0.5]) if np.any(L["ts"] > 0.5) else 1.0
    ax[1].plot(L["ts"], L["fz_sum"], **MEAS)
    ax[1].set_ylabel("sum of contact Fz [N]")
    ax[1].set_title("max |sum Fz - m g| / m g = %.2g" % M.get("max_force_sum_error", float("nan")), fontsize=9)
    ax[1].set_ylim(mg * 0.9, mg * 1.1)
    for i in range(12):
        ax[2].plot(L["ts"], L["tau_%d" % i], lw=0.8)
    ax[2].set_ylabel("joint torques [N m]")
    ax[2].set_xlabel("t [s]")
    title(fig, M)
    fig.tight_layout()
    save(fig, d, "stand.png")


def fig_torques(L, M, d):
    fig, ax = plt.subplots(4, 1, figsize=(10, 8), sharex=True)
    names = ["hip", "thigh", "calf"]
    for l in range(4):
        for k in range(3):
            ax[l].plot(L["ts"], L["tau_%d" % (3 * l + k)], lw=0.7, label=names[k])
        # effort limits from metrics.json (older runs: the A1's 33.5 N m)
        for lim in sorted(set(M.get("tau_max_Nm", [33.5] * 12)[3 * l:3 * l + 3])):
            ax[l].axhline(lim, color="tab:red", lw=0.6, ls="--")
            ax[l].axhline(-lim, color="tab:red", lw=0.6, ls="--")
        ax[l].set_ylabel(LEGS[l] + " [N m]")
    ax[0].legend(fontsize=7, ncol=3)
    ax[3].set_xlabel("t [s]")
    title(fig, M, "max |tau demanded| / limit = %.2f" % M["max_torque_ratio"])
    fig.tight_layout()
    save(fig, d, "torques.png")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--scenario", default=None)
    ap.add_argument("--dpi", type=int, default=90)
    a = ap.parse_args()
    global DPI
    DPI = a.dpi
    log, metrics = load(a.dir)
    sc = a.scenario or metrics["scenario"]
    L = window(log, -0.2)
    if len(L["ts"]) < 2:
        print("plot.py: nothing to plot in", a.dir)
        return 0
    {"twist": fig_twist, "turn": fig_turn, "gaits": fig_gaits, "push": fig_push, "stand": fig_stand}.get(
        sc, fig_stand)(L, metrics, a.dir)
    fig_torques(L, metrics, a.dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
