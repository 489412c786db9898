#!/usr/bin/python3
"""Turn a sim_host run directory into PNG figures of the kinds in the paper's Sec. 4.

usage: tools/plot_run.py RUN_DIR [--out DIR]
Writes attitude.png, attitude_error.png, position.png, position_error.png, inputs.png,
rotors.png, ndo.png and trajectory3d.png (into RUN_DIR/plots by default).
Needs Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run_dir):
    path = os.path.join(run_dir, "timeseries.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size == 0:
        sys.exit(f"plot_run: {path} has no rows")
    summary = {}
    sp = os.path.join(run_dir, "summary.json")
    if os.path.exists(sp):
        with open(sp) as f:
            summary = json.load(f)
    return data, summary


def title_of(summary):
    if not summary:
        return ""
    return (f"scenario {summary['scenario']}, {summary['controller']}, params={summary['params']}, "
            f"{summary['actuators']}, inner {summary['rate_inner_hz']:.0f} Hz")


def grid(d, title, names, refs, ylabels, fname, out):
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.3 * len(names)), sharex=True)
    for ax, n, r, yl in zip(axes, names, refs, ylabels):
        ax.plot(d["t"], d[n], label="actual" if r else n, lw=1.2)
        if r:
            ax.plot(d["t"], d[r], "--", label="desired", lw=1.0)
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, fname), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    d, summary = load(a.run_dir)
    out = a.out or os.path.join(a.run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    t = title_of(summary)
    grid(d, "Attitude tracking — " + t, ["phi", "theta", "psi"], ["phi_d", "theta_d", "psi_d"],
         ["phi [rad]", "theta [rad]", "psi [rad]"], "attitude.png", out)
    grid(d, "Attitude errors — " + t, ["e_phi", "e_theta", "e_psi"], [None] * 3,
         ["e_phi [rad]", "e_theta [rad]", "e_psi [rad]"], "attitude_error.png", out)
    grid(d, "Position tracking — " + t, ["x", "y", "z"], ["x_d", "y_d", "z_d"],
         ["x [m]", "y [m]", "z [m]"], "position.png", out)
    grid(d, "Position errors — " + t, ["e_x", "e_y", "e_z"], [None] * 3,
         ["e_x [m]", "e_y [m]", "e_z [m]"], "position_error.png", out)
    grid(d, "Control inputs — " + t, ["U1", "U2", "U3", "U4"], [None] * 4,
         ["U1 [rad/s²]", "U2 [rad/s²]", "U3 [rad/s²]", "U4 [m/s²]"], "inputs.png", out)
    grid(d, "Rotor speeds — " + t, ["W1", "W2", "W3", "W4"], [None] * 4,
         ["W1 [rad/s]", "W2 [rad/s]", "W3 [rad/s]", "W4 [rad/s]"], "rotors.png", out)

    fig, axes = plt.subplots(3, 2, figsize=(11, 7), sharex=True)
    units = ["rad/s²"] * 3 + ["m/s²"] * 3
    for i in range(6):
        ax = axes[i % 3][i // 3]
        ax.plot(d["t"], d[f"d{i + 1}"], label=f"d{i + 1} true", lw=1.2)
        ax.plot(d["t"], d[f"dhat{i + 1}"], "--", label=f"d{i + 1} NDO", lw=1.0)
        ax.set_ylabel(f"d{i + 1} [{units[i]}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[2][0].set_xlabel("t [s]")
    axes[2][1].set_xlabel("t [s]")
    fig.suptitle("NDO estimates vs true lumped disturbances — " + t, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ndo.png"), dpi=110)
    plt.close(fig)

    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(111, projection="3d")
    ax.plot(d["x_d"], d["y_d"], d["z_d"], "--", label="desired")
    ax.plot(d["x"], d["y"], d["z"], label="actual")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend()
    ax.set_title("3D trajectory — " + t, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "trajectory3d.png"), dpi=110)
    plt.close(fig)
    print(f"plot_run: wrote 8 figures to {out}")


if __name__ == "__main__":
    main()
