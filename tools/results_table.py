#!/usr/bin/python3
"""Fly scenarios 1-3 with both parameter sets and print the README's results table (Markdown).

usage: tools/results_table.py [--sim build/host/bin/sim_host] [--out out/results]
Each row is one `sim_host --scenario N --params P` run (default actuators and rates of the set);
the metrics are read back from its summary.json.
"""
import os

from sim_summary import run_summary, table_args

ROWS = [(s, p) for p in ("flight", "paper") for s in (1, 2, 3)]


def fmt3(v, scale=1.0, digits=4):
    return " / ".join(f"{x * scale:.{digits}f}" for x in v)


def main():
    a = table_args("out/results")
    print("| scenario | params | actuators | inner/outer Hz | position RMS x/y/z [mm] | position max x/y/z [mm] "
          "| attitude RMS phi/theta/psi [mrad] | NDO RMS d1..d6 | saturation | settling [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for s, p in ROWS:
        out = os.path.join(a.out, f"s{s}_{p}")
        j = run_summary(a.sim, ["--scenario", s, "--params", p], out)
        settle = "-" if j["settling_time_s"] is None else f"{j['settling_time_s']:.2f}"
        ndo = " / ".join(f"{x:.3g}" for x in j["ndo_rms"])
        print(f"| {s} | {p} | {j['actuators']} | {j['rate_inner_hz']:.0f}/{j['rate_outer_hz']:.0f} | "
              f"{fmt3(j['position_rms_m'], 1e3, 2)} | {fmt3(j['position_max_m'], 1e3, 2)} | "
              f"{fmt3(j['attitude_rms_rad'], 1e3, 3)} | {ndo} | {j['saturation_fraction']:.3f} | {settle} |")
    print(f"\nwindow t in [{j['metric_window_s'][0]:g}, {j['metric_window_s'][1]:g}] s; settling: "
          f"position error norm stays below {j['settling_tolerance_m']} m")


if __name__ == "__main__":
    main()
