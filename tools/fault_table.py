#!/usr/bin/python3
"""Fly every fault-injection case (scenario 2, flight set, rotors, fault at t = 8 s) and print the
README's fault table (Markdown). Each row is one `sim_host --fault ...` run; figures are read from
its summary.json.

usage: tools/fault_table.py [--sim build/host/bin/sim_host] [--out out/faults]
"""
import os

from sim_summary import run_summary, table_args

# name, window [s], flight [s], expected response
CASES = [
    ("imu-nan", 0.02, 20, "ride through on the held sample (20 ms < 50 ms hold)"),
    ("imu-nan", 1.0, 20, "hold 50 ms, then motors off"),
    ("imu-frozen", 1.0, 20, "stuck gyro detected after 250 ms, hold 50 ms, motors off"),
    ("pose-stale", 1.0, 30, "hold 50 ms, then level descent at 0.95 g (drag-limited ~0.9 m/s)"),
    ("pose-jump", 0.03, 20, "3 m jump rejected by the 1 m gate, ride through"),
    ("pose-jump", 1.0, 30, "rejected for > 50 ms: treated as pose loss, descent"),
    ("rotor-zero", 1.0, 20, "loss of control (tilt > 1.2 rad for 50 ms): motors off"),
    ("rotor-max", 1.0, 20, "loss of control: motors off"),
    ("disturbance-x2", 0.0, 20, "keeps tracking (tilt limit 45 deg leaves authority)"),
    ("tilt-saturation", 4.0, 30, "+10 m setpoint step held 4 s: tilt limit for seconds, recovers"),
    ("uz-saturation", 3.0, 20, "-15 m setpoint step held 3 s: U_z floor, recovers"),
]


def fmt(v, f="{:.3f}"):
    return "-" if v is None else f.format(v)


def main():
    a = table_args("out/faults")
    print("| fault | window [s] | expected response | final mode | time to failsafe [s] | max error after 8 s, armed [m] "
          "| error over last 2 s [m] | max tilt [rad] | final vz [m/s] | commands finite |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, dur, flight, expect in CASES:
        out = os.path.join(a.out, f"{name}_{dur}")
        j = run_summary(a.sim, ["--scenario", 2, "--params", "flight", "--fault", name, "--fault-start", 8,
                                "--fault-duration", dur, "--duration", flight, "--log-rate", 20], out, check=False)
        fs = None if j["failsafe_time_s"] is None else j["failsafe_time_s"] - 8.0
        armed = j["final_mode"] == "armed"
        print(f"| {name} | {dur:g} | {expect} | {j['final_mode']} | {fmt(fs)} | {fmt(j['max_error_after_fault_start_m'])} "
              f"| {fmt(j['final_error_m']) if armed else '-'} | {fmt(j['max_tilt_rad'])} | {fmt(j['final_vz_m_s'], '{:.2f}')} "
              f"| {'yes' if j['commands_finite'] else 'NO'} |")
    print("\nflight set, rotors, 1 kHz / 250 Hz, scenario 2, fault from t = 8 s; 'time to failsafe' is from the fault "
          "start to the first Descend/Failsafe transition")


if __name__ == "__main__":
    main()
