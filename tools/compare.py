#!/usr/bin/python3
"""The paper's Sec. 4 comparison, reproduced: NFTSMC + NDO against IBS-SMC and SMC.

Runs the matrix scenario {1, 2, 3} x controller {nftsmc, ibs-smc, smc, smc+ndo (extra)} x
params {paper (ideal actuators, 20 kHz / 1 kHz), flight (rotors, 1 kHz / 250 Hz)} with sim_host
in a process pool, scenario 3 as a Monte-Carlo over seeds 1..N, and writes into OUT:
  table.md, table.csv      the metrics (Markdown and CSV; scenario 3 as mean and std over seeds)
  fig/s{S}_{params}_*.png  overlay figures of the controllers (tracking, errors, inputs, 3D)
  runs/                    the sim_host run directories (timeseries.csv, summary.json)
  timing.txt               wall time of the run (kept out of the tables so they regenerate
                           identically)
Metrics are read from each run's summary.json (computed at the inner rate by the SIL):
  RMS, IAE (integral |e| dt) and max |e| of the position error per axis over the window
  [5, 20] s; settling time (last time |e_pos| > 0.1 m, over the whole flight); control effort
  (integral U^2 dt over the whole flight: U1..U3 summed, and U4); saturation fraction (ticks
  with a limit active); NDO estimation RMS (|d_hat - d| over the window, attitude and position
  channels as the norm of the three per-channel RMS values). The NDOs run for every controller;
  only nftsmc and smc+ndo use them in the loop.

usage: tools/compare.py [--out out/compare] [--sim build/host/bin/sim_host] [--jobs 2]
                        [--seeds 100] [--no-figures] [--update-doc docs/comparison.md]
--update-doc replaces the text between "<!-- compare:table:begin -->" and
"<!-- compare:table:end -->" in that file with table.md.
Needs Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

CONTROLLERS = ["nftsmc", "ibs-smc", "smc", "smc+ndo"]
PARAMS = ["paper", "flight"]
SCENARIOS = [1, 2, 3]
COLORS = {"nftsmc": "tab:blue", "ibs-smc": "tab:orange", "smc": "tab:green", "smc+ndo": "tab:gray"}
AX = ["x", "y", "z"]


def run_dir(out, scenario, params, controller, seed, full):
    kind = "full" if full else "mc"
    return os.path.join(out, "runs", f"s{scenario}_{params}_{controller.replace('+', '_')}_{kind}_seed{seed}")


def run_one(job):
    sim, d, scenario, params, controller, seed, full = job
    cmd = [sim, "--scenario", str(scenario), "--params", params, "--controller", controller,
           "--seed", str(seed), "--out", d, "--log-rate", "200" if full else "1"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr}")
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def metrics(s):
    """One row of numbers from a summary.json."""
    m = {}
    for i, a in enumerate(AX):
        m[f"rms_{a}_mm"] = 1e3 * s["position_rms_m"][i]
        m[f"iae_{a}_mm_s"] = 1e3 * s["position_iae_m_s"][i]
        m[f"max_{a}_mm"] = 1e3 * s["position_max_m"][i]
    m["att_rms_mrad"] = 1e3 * math.sqrt(sum(v * v for v in s["attitude_rms_rad"]))
    st = s["settling_time_s"]
    m["settle_s"] = float("nan") if st is None or s["diverged"] else st
    m["effort_att"] = sum(s["control_effort"][:3])
    m["effort_u4"] = s["control_effort"][3]
    m["sat_frac"] = s["saturation_fraction"]
    m["ndo_att_rms"] = math.sqrt(sum(v * v for v in s["ndo_rms"][:3]))
    m["ndo_pos_rms"] = math.sqrt(sum(v * v for v in s["ndo_rms"][3:]))
    m["finite"] = 1.0 if (s["finite"] and not s["diverged"]) else 0.0
    return m


COLUMNS = (["rms_x_mm", "rms_y_mm", "rms_z_mm", "iae_x_mm_s", "iae_y_mm_s", "iae_z_mm_s",
            "max_x_mm", "max_y_mm", "max_z_mm", "att_rms_mrad", "settle_s", "effort_att",
            "effort_u4", "sat_frac", "ndo_att_rms", "ndo_pos_rms", "finite"])


def mean_std(vals):
    v = [x for x in vals if not math.isnan(x)]
    if not v:
        return float("nan"), float("nan"), 0
    mu = sum(v) / len(v)
    sd = math.sqrt(sum((x - mu) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return mu, sd, len(v)


def fmt(x, col):
    if isinstance(x, float) and math.isnan(x):
        return "never" if col == "settle_s" else "nan"
    if col in ("sat_frac",):
        return f"{x:.3f}"
    if col in ("effort_att", "effort_u4"):
        return f"{x:.4g}"
    if col == "finite":
        return "yes" if x == 1.0 else ("NO" if x == 0.0 else f"{x:.2f}")
    return f"{x:.3g}" if abs(x) < 100 else f"{x:.0f}"


def write_tables(out, single, mc, seeds):
    # CSV: one row per (scenario, params, controller); scenario 3 has _mean and _std columns.
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["scenario", "params", "controller", "seeds", "stat"] + COLUMNS + ["settled_runs"])
        for sc in SCENARIOS:
            for p in PARAMS:
                for c in CONTROLLERS:
                    if sc < 3:
                        m = single[(sc, p, c)]
                        w.writerow([sc, p, c, 1, "value"] + [f"{m[k]:.6g}" for k in COLUMNS] +
                                   [0 if math.isnan(m["settle_s"]) else 1])
                    else:
                        rows = mc[(p, c)]
                        stats = {k: mean_std([r[k] for r in rows]) for k in COLUMNS}
                        for i, name in ((0, "mean"), (1, "std")):
                            w.writerow([sc, p, c, len(rows), name] + [f"{stats[k][i]:.6g}" for k in COLUMNS] +
                                       [stats["settle_s"][2]])
    md = []
    md.append("Position-error metrics over the window 5-20 s (RMS, IAE = integral |e| dt, max |e|, per axis "
              "x/y/z); settling time = last time |e_pos| > 0.1 m; effort = integral U^2 dt over 0-20 s "
              "(U1..U3 summed [rad^2/s^3], U4 [m^2/s^3]); sat = fraction of ticks with a limit active; "
              "NDO = RMS of d_hat - d over the window (norm over the 3 attitude / 3 position channels). "
              "The NDOs run for every controller but only nftsmc and smc+ndo use them. Seed 1 for "
              f"scenarios 1-2; scenario 3 is mean +- std over seeds 1..{seeds}.\n")
    head = ("| scenario | params | controller | RMS x/y/z [mm] | IAE x/y/z [mm s] | max x/y/z [mm] | "
            "att RMS [mrad] | settle [s] | effort U1-3 | effort U4 | sat | NDO att | NDO pos |")
    md.append(head)
    md.append("|" + "|".join(["---"] * (head.count("|") - 1)) + "|")
    for sc in SCENARIOS:
        for p in PARAMS:
            for c in CONTROLLERS:
                if sc < 3:
                    m = single[(sc, p, c)]
                    g = lambda k: fmt(m[k], k)  # noqa: E731
                else:
                    rows = mc[(p, c)]
                    st = {k: mean_std([r[k] for r in rows]) for k in COLUMNS}

                    def g(k, st=st, n=len(rows)):
                        mu, sd, cnt = st[k]
                        if k == "settle_s" and cnt == 0:
                            return f"never (0/{n} settled)"
                        if k == "settle_s" and cnt < n:
                            return f"{fmt(mu, k)} +- {fmt(sd, k)} ({cnt}/{n} settled)"
                        return f"{fmt(mu, k)} +- {fmt(sd, k)}"
                cells = [str(sc), p, f"**{c}**" if c == "nftsmc" else c,
                         " / ".join(g(f"rms_{a}_mm") for a in AX),
                         " / ".join(g(f"iae_{a}_mm_s") for a in AX),
                         " / ".join(g(f"max_{a}_mm") for a in AX),
                         g("att_rms_mrad"), g("settle_s"), g("effort_att"), g("effort_u4"), g("sat_frac"),
                         g("ndo_att_rms"), g("ndo_pos_rms")]
                md.append("| " + " | ".join(cells) + " |")
    finite_all = all(m["finite"] == 1.0 for m in single.values()) and all(
        r["finite"] == 1.0 for rows in mc.values() for r in rows)
    md.append("")
    md.append(f"Every run finite and not diverged: {'yes' if finite_all else 'NO'} "
              f"({len(single)} scenario-1/2 runs + {sum(len(v) for v in mc.values())} scenario-3 "
              "Monte-Carlo runs).")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return finite_all


def load_csv(d):
    import numpy as np
    return np.genfromtxt(os.path.join(d, "timeseries.csv"), delimiter=",", names=True)


def figures(job):
    out, scenario, params, dirs = job
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data = {c: load_csv(d) for c, d in dirs.items()}
    title = f"scenario {scenario}, params={params}"
    prefix = os.path.join(out, "fig", f"s{scenario}_{params}_")
    meta = {"Software": None}

    def save(fig, name):
        fig.suptitle(title, fontsize=9)
        fig.tight_layout()
        fig.savefig(prefix + name, dpi=90, metadata=meta)
        plt.close(fig)

    def overlay(names, refs, ylabels, name, scale=1.0, ref_from="nftsmc"):
        fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.0 * len(names)), sharex=True)
        for ax, n, r, yl in zip(axes, names, refs, ylabels):
            if r:
                d = data[ref_from]
                ax.plot(d["t"], scale * d[r], "k--", lw=1.0, label="desired")
            for c, d in data.items():
                ax.plot(d["t"], scale * d[n], color=COLORS[c], lw=1.0, label=c)
            ax.set_ylabel(yl)
            ax.grid(alpha=0.3)
        axes[0].legend(loc="best", fontsize=7, ncol=5)
        axes[-1].set_xlabel("t [s]")
        save(fig, name)

    overlay(["x", "y", "z"], ["x_d", "y_d", "z_d"], ["x [m]", "y [m]", "z [m]"], "position.png")
    overlay(["e_x", "e_y", "e_z"], [None] * 3, ["e_x [mm]", "e_y [mm]", "e_z [mm]"], "position_error.png", 1e3)
    overlay(["phi", "theta", "psi"], ["phi_d", "theta_d", "psi_d"], ["phi [rad]", "theta [rad]", "psi [rad]"],
            "attitude.png")
    overlay(["e_phi", "e_theta", "e_psi"], [None] * 3, ["e_phi [rad]", "e_theta [rad]", "e_psi [rad]"],
            "attitude_error.png")
    overlay(["U1", "U2", "U3", "U4"], [None] * 4,
            ["U1 [rad/s^2]", "U2 [rad/s^2]", "U3 [rad/s^2]", "U4 [m/s^2]"], "inputs.png")
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    d0 = data["nftsmc"]
    ax.plot(d0["x_d"], d0["y_d"], d0["z_d"], "k--", lw=1.0, label="desired")
    for c, d in data.items():
        ax.plot(d["x"], d["y"], d["z"], color=COLORS[c], lw=1.0, label=c)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=7)
    save(fig, "trajectory3d.png")
    return prefix


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="out/compare")
    ap.add_argument("--sim", default="build/host/bin/sim_host")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--update-doc", default=None)
    a = ap.parse_args()
    if not os.path.exists(a.sim):
        sys.exit(f"compare: {a.sim} not found (cmake --preset host && cmake --build --preset host)")
    t0 = time.time()
    os.makedirs(os.path.join(a.out, "fig"), exist_ok=True)
    jobs, keys = [], []
    for sc in SCENARIOS:
        for p in PARAMS:
            for c in CONTROLLERS:
                jobs.append((a.sim, run_dir(a.out, sc, p, c, 1, True), sc, p, c, 1, True))
                keys.append(("full", sc, p, c, 1))
    for p in PARAMS:
        for c in CONTROLLERS:
            for seed in range(1, a.seeds + 1):
                jobs.append((a.sim, run_dir(a.out, 3, p, c, seed, False), 3, p, c, seed, False))
                keys.append(("mc", 3, p, c, seed))
    with ThreadPoolExecutor(a.jobs) as pool:
        summaries = list(pool.map(run_one, jobs))
    t_sim = time.time() - t0
    single, mc = {}, {}
    for k, s in zip(keys, summaries):
        if k[0] == "full" and k[1] < 3:
            single[(k[1], k[2], k[3])] = metrics(s)
        elif k[0] == "mc":
            mc.setdefault((k[2], k[3]), []).append(metrics(s))
    finite_all = write_tables(a.out, single, mc, a.seeds)
    if not a.no_figures:
        fjobs = []
        for sc in SCENARIOS:
            for p in PARAMS:
                fjobs.append((a.out, sc, p, {c: run_dir(a.out, sc, p, c, 1, True) for c in CONTROLLERS}))
        with ProcessPoolExecutor(a.jobs) as pool:
            list(pool.map(figures, fjobs))
    if a.update_doc:
        begin, end = "<!-- compare:table:begin -->", "<!-- compare:table:end -->"
        with open(a.update_doc) as f:
            doc = f.read()
        if begin not in doc or end not in doc:
            sys.exit(f"compare: {a.update_doc} has no {begin} ... {end} block")
        with open(os.path.join(a.out, "table.md")) as f:
            table = f.read()
        doc = doc[:doc.index(begin) + len(begin)] + "\n" + table + doc[doc.index(end):]
        with open(a.update_doc, "w") as f:
            f.write(doc)
    t_all = time.time() - t0
    msg = (f"{len(jobs)} sim_host runs in {t_sim:.1f} s, total {t_all:.1f} s wall on {a.jobs} processes "
           f"({os.cpu_count()} CPUs)")
    with open(os.path.join(a.out, "timing.txt"), "w") as f:
        f.write(msg + "\n")
    print(msg)
    print(f"wrote {a.out}/table.md, table.csv" + ("" if a.no_figures else f", fig/*.png"))
    return 0 if finite_all else 1


if __name__ == "__main__":
    sys.exit(main())
