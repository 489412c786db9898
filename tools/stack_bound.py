#!/usr/bin/python3
"""Worst-case stack bound of the flight image from GCC's -fcallgraph-info=su call graphs.

usage: tools/stack_bound.py BUILD_DIR [--elf BUILD_DIR/bin/qc_fw.elf] [--check]

Reads the .ci files of the flight image's objects (every frame size GCC reports is static: a
dynamic or bounded frame, or recursion, is an error), walks the call graph from every entry
(Reset_Handler and each *_Handler / *_IRQHandler), and bounds the stack as
  worst(Reset_Handler) + sum over entries e != Reset_Handler of (worst(e) + 104 B exception frame),
i.e. every exception may nest on top of every other (conservative: the NVIC priorities allow
less). 104 B = 8 core words + 18 FP words stacked on entry with an active FP context (Cortex-M4
TRM / ARMv7-M ARM B1.5.7). Indirect calls (the HAL's virtual methods) are bounded by the worst of
every method of the concrete HAL class (Stm32Hal); calls into libgcc/newlib helpers that have no
frame record get LIB_ALLOWANCE bytes each. The reserve is _estack - _sstack from the ELF.
--check exits 1 if the bound exceeds the reserve.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

FRAME = 104
LIB_ALLOWANCE = 64  # libgcc soft-float/division helpers and newlib mem* use <= 32 B; doubled
OBJ_DIRS = ["qc_fw.dir", "qc_stm32f405_startup.dir", "qc_app.dir", "qc_core.dir", "qc_hal_stm32f4.dir",
            "qc_hal_stm32f4_proto.dir"]
# Calls the compiler cannot see: the naked fault handlers branch to qc_fault_c in inline asm.
ASM_EDGES = {h: "qc_fault_c" for h in ("NMI_Handler", "HardFault_Handler", "MemManage_Handler",
                                         "BusFault_Handler", "UsageFault_Handler", "Default_Handler")}
NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
SIZE = re.compile(r"\\n(\d+) bytes \((\w+)\)")


def load(build):
    files = [f for f in glob.glob(os.path.join(build, "**", "*.ci"), recursive=True)
             if any(os.sep + d + os.sep in f for d in OBJ_DIRS)]
    if not files:
        sys.exit(f"stack_bound: no .ci files for the flight image under {build} (built with -fcallgraph-info=su?)")
    size, label, edges, problems = {}, {}, {}, []
    for f in files:
        for line in open(f):
            m = NODE.search(line)
            if m:
                title, lab = m.groups()
                label[title] = lab.split("\\n")[0]
                s = SIZE.search(lab)
                if s:
                    if s.group(2) != "static":
                        problems.append(f"{label[title]}: {s.group(1)} bytes ({s.group(2)})")
                    size[title] = max(size.get(title, 0), int(s.group(1)))
            m = EDGE.search(line)
            if m:
                edges.setdefault(m.group(1), set()).add(m.group(2))
    # Template instantiations appear as "path:mangled" in their own unit and bare elsewhere.
    alias = {}
    for t in list(size):
        if ":" in t:
            alias.setdefault(t.rsplit(":", 1)[1], t)
    def resolve(x):
        for cand in (x, x.replace("C1E", "C2E"), x.replace("D1E", "D2E")):  # complete/base ctor
            if cand in size:
                return cand
            if cand in alias:
                return alias[cand]
        return x
    for src in list(edges):
        edges[src] = {resolve(x) for x in edges[src]}
    for h, target in ASM_EDGES.items():
        edges.setdefault(h, set()).add(target)
    return size, label, edges, problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--elf")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    size, label, edges, problems = load(a.build)
    hal_methods = [t for t in size if "Stm32Hal" in t and "Stm32HalC" not in t]
    libs = set()

    memo, stack = {}, []

    def worst(t):
        if t in memo:
            return memo[t]
        if t in stack:
            problems.append("recursion: " + " -> ".join(label.get(x, x) for x in stack + [t]))
            return 0
        stack.append(t)
        if t == "__indirect_call":
            own, callees = 0, hal_methods
        elif t in size:
            own, callees = size[t], edges.get(t, ())
        else:
            libs.add(label.get(t, t))
            own, callees = LIB_ALLOWANCE, ()
        best = own + max((worst(c) for c in callees), default=0)
        stack.pop()
        memo[t] = best
        return best

    entries = sorted(t for t in size if re.fullmatch(r"\w+_(IRQ)?Handler", t))
    if "Reset_Handler" not in entries:
        sys.exit("stack_bound: Reset_Handler not found")
    rows = [(e, worst(e)) for e in entries]
    bound = sum(w + (0 if e == "Reset_Handler" else FRAME) for e, w in rows)
    reserve = None
    if a.elf:
        syms = {}
        for line in subprocess.run(["arm-none-eabi-nm", a.elf], capture_output=True, text=True, check=True).stdout.splitlines():
            p = line.split()
            if len(p) == 3:
                syms[p[2]] = int(p[0], 16)
        reserve = syms["_estack"] - syms["_sstack"]
    print("entry                      worst path [B]")
    for e, w in rows:
        print(f"  {e:24s} {w:6d}" + ("" if e == "Reset_Handler" else f"  (+{FRAME} exception frame)"))
    print(f"indirect calls bounded by {len(hal_methods)} Stm32Hal methods; {len(libs)} library helpers at "
          f"{LIB_ALLOWANCE} B each: {', '.join(sorted(libs)) or '-'}")
    print(f"stack bound (all exceptions nested): {bound} B" +
          (f"; reserved {reserve} B; margin {reserve - bound} B" if reserve is not None else ""))
    for p in problems:
        print("PROBLEM:", p)
    if a.check and (problems or (reserve is not None and bound > reserve)):
        sys.exit(1)


if __name__ == "__main__":
    main()
