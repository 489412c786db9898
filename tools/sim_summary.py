"""Run sim_host once and read back its summary.json (shared by results_table.py and fault_table.py)."""
import argparse
import json
import os
import subprocess
import sys


def run_summary(sim, args, out, check=True):
    """sim_host ARGS --out OUT; returns summary.json as a dict. check: a nonzero exit is an error
    (fault flights end in Descend/Failsafe with a nonzero exit by design: they pass check=False)."""
    r = subprocess.run([sim] + [str(x) for x in args] + ["--out", out], capture_output=True, text=True)
    if check and r.returncode != 0:
        print(r.stdout, r.stderr, file=sys.stderr)
        sys.exit(f"{os.path.basename(sys.argv[0])}: sim_host {' '.join(map(str, args))} failed with exit {r.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def table_args(default_out):
    """The table tools' command line: --sim (the sim_host binary) and --out (the runs' directory)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", default="build/host/bin/sim_host")
    ap.add_argument("--out", default=default_out)
    return ap.parse_args()
