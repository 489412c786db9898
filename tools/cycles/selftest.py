#!/usr/bin/python3
"""Self-test of m4_cycles.py's pricing on hand-written Thumb-2 snippets with known Cortex-M4
cycle counts (DDI 0439B Table 3-1 / Table 7-1): ALU, IT blocks with a failing condition (not
hooked by Unicorn: counted from the mask), taken / not-taken branches, loads (pipelined or not),
FP divide and multiply-accumulate, PUSH/POP with pc. Assembles with arm-none-eabi-gcc.
Usage: selftest.py [workdir]"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import m4_cycles as mc  # noqa: E402

SRC = r"""
  .syntax unified
  .thumb
  .bss
  .global g_bench_in
  .global g_bench_out
g_bench_in: .space 208
g_bench_out: .space 64
  .text
  .macro fn name
  .global \name
  .type \name, %function
  .thumb_func
\name:
  .endm
  fn t_alu
  movs r0, #1
  adds r0, #2
  bx lr
  fn t_it
  movs r0, #1
  cmp r0, #1
  ite eq
  moveq r1, #1
  movne r1, #2
  bx lr
  fn t_ld
  ldr r1, [r0]
  ldr r2, [r0, #4]
  vldr s0, [r0]
  vdiv.f32 s0, s0, s0
  vmla.f32 s0, s0, s0
  bx lr
  fn t_loop
  movs r0, #3
1:
  subs r0, #1
  bne 1b
  bx lr
  fn t_push
  push {r4, r5, lr}
  pop {r4, r5, pc}
  fn t_call
  push {r4, lr}
  bl t_alu
  pop {r4, pc}
  fn t_mathf
  movs r0, #1
  bx lr
  .size t_mathf, . - t_mathf
  fn t_callm
  push {r4, lr}
  bl t_mathf
  pop {r4, pc}
"""

# (function, optimistic, pessimistic), derivations in the comments
EXPECT = [
    ("t_alu", 1 + 1 + 2, 1 + 1 + 4),                  # movs, adds, bx (1+P)
    ("t_it", 1 + 1 + 0 + 1 + 1 + 2, 1 + 1 + 1 + 1 + 1 + 4),  # movs cmp ite(0|1) moveq movne(skipped: 1) bx
    ("t_ld", 2 + 1 + 1 + 14 + 3 + 2, 2 + 2 + 2 + 14 + 3 + 4),  # ldr, ldr and vldr pipelined (opt), vdiv, vmla, bx
    ("t_loop", 1 + 3 + 2 * 2 + 1 + 2, 1 + 3 + 2 * 4 + 1 + 4),  # movs, 3 subs, bne taken x2, not taken x1, bx
    ("t_push", 4 + (1 + 3 + 1), 4 + (1 + 3 + 3)),     # push 1+N, pop {..pc} 1+N+P
    ("t_call", 3 + 2 + 4 + 4, 3 + 4 + 6 + 6),          # push, bl (1+P), t_alu, pop {r4,pc}
]

# (function, optimistic, pessimistic) cycles of the "math" block: VDIV/VSQRT and C library math
# functions (a libm-style name such as t_mathf), nothing else
EXPECT_MATH = [
    ("t_alu", 0, 0),
    ("t_ld", 14, 14),      # the vdiv
    ("t_call", 0, 0),      # t_alu is not a library math function
    ("t_callm", 1 + 2, 1 + 4),  # t_mathf's movs, bx (1+P); the caller's push, bl, pop are not
]


def main():
    work = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    s, elf = os.path.join(work, "selftest.S"), os.path.join(work, "selftest.elf")
    with open(s, "w") as f:
        f.write(SRC)
    subprocess.run(["arm-none-eabi-gcc", "-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard",
                    "-nostdlib", "-Wl,-Ttext=0x08000000", "-Wl,-Tbss=0x20000000", "-Wl,-e,t_alu",
                    "-Wl,--no-warn-rwx-segments", "-o", elf, s], check=True)
    e = mc.Elf(elf)
    m = mc.Machine(e)
    funcs = sorted((x["value"] & ~1, (x["value"] & ~1) + max(x["size"], 2), x["name"]) for x in e.symbols
                   if x["type"] == 2)
    an = mc.Analysis(m, funcs)
    m.uc = None
    # boot without bench_init: map and load only
    from unicorn import Uc, UC_ARCH_ARM, UC_MODE_THUMB, UC_MODE_MCLASS, UC_HOOK_CODE
    from unicorn import arm_const as UA
    uc = Uc(UC_ARCH_ARM, UC_MODE_THUMB | UC_MODE_MCLASS)
    uc.ctl_set_cpu_model(UA.UC_CPU_ARM_CORTEX_M4)
    for base, size in ((mc.FLASH, mc.FLASH_SIZE), (mc.SRAM, mc.SRAM_SIZE), (mc.CCM, mc.CCM_SIZE), (mc.MAGIC, 0x1000)):
        uc.mem_map(base, size)
    uc.mem_write(mc.FLASH, bytes(m.flash))
    m.trace = []
    tr = m.trace
    uc.hook_add(UC_HOOK_CODE, lambda u, a, sz, d: tr.append(a))
    m.uc = uc
    bad = 0
    for fn, opt, pess in EXPECT:
        r = an.run(m.call(fn, mc.SRAM))
        ok = r["opt"] == opt and r["pess"] == pess
        bad += not ok
        print(f"{fn:8s} opt {r['opt']:3d} (expect {opt:3d})  pess {r['pess']:3d} (expect {pess:3d})  {'ok' if ok else 'MISMATCH'}")
    for fn, opt, pess in EXPECT_MATH:
        got = an.run(m.call(fn, mc.SRAM))["blocks"].get("math", [0, 0])
        ok = got == [opt, pess]
        bad += not ok
        print(f"{fn:8s} math opt {got[0]:3d} (expect {opt:3d})  pess {got[1]:3d} (expect {pess:3d})  {'ok' if ok else 'MISMATCH'}")
    print("selftest:", "FAIL" if bad else "pass")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
