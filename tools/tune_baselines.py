#!/usr/bin/python3
"""Apply the baselines' tuning rule (docs/comparison.md) and print the resulting bandwidths.

Rule: each baseline (smc, ibs-smc) has one knob, its position-loop bandwidth w [rad/s]
(attitude loop 5 w; gains from w as in params.hpp). For each parameter set, w is the smallest
value on the grid 0.50, 0.55, ..., 6.00 whose scenario-1 settling time (|e_pos| < 0.1 m for
good, seed 1) is <= NFTSMC's in the same set. If no w on the grid reaches it, w is the one with
the smallest settling time (ties: smaller w). Runs sim_host in a 2-process pool.

usage: tools/tune_baselines.py [--sim build/host/bin/sim_host] [--jobs 2]
"""
import argparse
import json
import os
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

GRID = [round(0.5 + 0.05 * i, 2) for i in range(111)]


def settle(sim, params, controller, w, tmp):
    out = os.path.join(tmp, f"{params}_{controller}_{w}")
    cmd = [sim, "--scenario", "1", "--params", params, "--controller", controller, "--log-rate", "1",
           "--out", out]
    if w is not None:
        cmd += ["--baseline-bw", str(w)]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    ok = s["finite"] and not s["diverged"] and s["settling_time_s"] is not None
    return s["settling_time_s"] if ok else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default="build/host/bin/sim_host")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(a.jobs) as pool:
        for params in ("paper", "flight"):
            target = settle(a.sim, params, "nftsmc", None, tmp)
            print(f"{params}: nftsmc scenario-1 settling time {target:.3f} s")
            for controller in ("smc", "ibs-smc"):
                ts = list(pool.map(lambda w: settle(a.sim, params, controller, w, tmp), GRID))
                hit = [w for w, t in zip(GRID, ts) if t is not None and t <= target]
                if hit:
                    w = hit[0]
                    how = "matches"
                else:
                    w = min((t, w) for w, t in zip(GRID, ts) if t is not None)[1]
                    how = "cannot reach it; fastest"
                t = ts[GRID.index(w)]
                print(f"  {controller:8s} w = {w:.2f} rad/s (attitude {5 * w:.2f}): settling {t:.3f} s ({how})")


if __name__ == "__main__":
    main()
