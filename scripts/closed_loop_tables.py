#!/usr/bin/env python3
"""Tables of scripts/study-closed-loop.sh from its simulate outputs."""
import json
import os
import sys

d = sys.argv[1]


def load(name):
    with open(os.path.join(d, name + ".json")) as fh:
        return json.load(fh)["metrics"]


def g(v, fmt="{:.4g}"):
    return "n/a" if v is None else fmt.format(v)


print("## A. Cases 1-3, time switch at t_s, 1 kHz (paper: stabilised, max torque about 186 N m in case 1)\n")
print("| case | controller | success | failure | |x - x*|_1 at t_s | max torque before t_s [N m] | max torque overall [N m] |")
print("|---|---|---|---|---|---|---|")
for c in (1, 2, 3):
    for law in ("nftsmc", "smc"):
        m = load(f"A-case{c}-{law}")
        print(f"| {c} | {law} | {m['success']} | {m['failure'] or '-'} | {g(m['state_error_at_switch_l1'])} "
              f"| {g(m['max_torque_tracking'])} | {g(m['max_torque'])} |")

print("\n## B. Table 3 set-up (case 2): fluctuation of q_i - q_i* in the 2 s after the switch\n")
print("Paper: delta SMC 0.8381 rad, NFTSMC 0.3621 rad, eta 56.8 %, on a trajectory with f < 0.06.\n")
print("| controller | joint | max peak | min trough | delta |")
print("|---|---|---|---|---|")
deltas = {}
for law in ("nftsmc", "smc"):
    m = load(f"B-case2-{law}")
    for j, f in enumerate(m["fluctuation"]):
        print(f"| {law} | {j + 1} | {g(f['max_peak'])} | {g(f['min_trough'])} | {g(f['delta'])} |")
    deltas[law] = [f["delta"] for f in m["fluctuation"]]
print()
for j in range(3):
    s, n = deltas["smc"][j], deltas["nftsmc"][j]
    if s and n is not None:
        print(f"- joint {j + 1}: eta = (delta_SMC - delta_NFTSMC) / delta_SMC = {100 * (s - n) / s:.1f} %")

print("\n## C. Fig. 8 set-up: 0.5 N m on joint 1, t in [1, 2] s (case 2, 1 kHz)\n")
print("| controller | peak |e| undisturbed [rad] | peak |e| from the onset [rad] | recovery time [s] (band 0.01 rad) | peak |s| from the onset |")
print("|---|---|---|---|---|---|")
for law in ("nftsmc", "smc"):
    m = load(f"C-fig8-{law}")
    print(f"| {law} | {g(m['peak_tracking_error_undisturbed'])} | {g(m['peak_disturbed_error'])} "
          f"| {g(m['recovery_time'], '{:.3f}')} {'(not recovered by t_s)' if m['recovery_time'] is None else ''} "
          f"| {g(m['peak_sliding_disturbed'])} |")

print("\n## D. Control rate (case 2)\n")
print("| controller | rate | peak |e| before t_s [rad] | |x - x*|_1 at t_s | success (time switch) | state switch | Fig. 8 peak |e| |")
print("|---|---|---|---|---|---|---|")
for law in ("nftsmc", "smc"):
    for rate in ("1000", "10000", "100000", "0"):
        m = load(f"D-case2-{law}-{rate}-time")
        st = load(f"D-case2-{law}-{rate}-state")
        f8 = load(f"D-fig8-{law}-{rate}")
        label = "continuous" if rate == "0" else f"{int(rate) // 1000} kHz"
        print(f"| {law} | {label} | {g(m['peak_tracking_error'])} | {g(m['state_error_at_switch_l1'])} "
              f"| {m['success']} ({m['failure'] or '-'}) | {st['failure'] or 'switched'} | {g(f8['peak_disturbed_error'])} |")
