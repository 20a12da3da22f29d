#!/usr/bin/env python3
"""The main job's closing summary (scripts/run.sh): what it found and where the report is.

Reads RESULTS/evaluate.json, simulate.json, simulate-limited.json (if present) and the
sweep RESULTS/main/{summary,run}.json that `swingup` wrote, and prints a few lines: the
switching cost of the case's eq. (6) trajectory, the paper's pipeline and the
torque-limited TVLQR on the nominal plant, and per case and pipeline the trials
stabilised at each perturbation level, the most robust first.
  summarise_main.py RESULTS CONFIG
"""
import json
import os
import sys
import tomllib


def load(path):
    with open(path) as f:
        return json.load(f)


def trial_line(label, j):
    m = j["metrics"]
    verdict = "stabilised" if m.get("success") else f"FAILED ({m.get('failure') or 'not settled'})"
    peak = m.get("max_torque")
    applied = m.get("max_applied_torque")
    if peak is None:  # a diverged trial: metrics_to_json writes non-finite values as null
        return f"  {label}: {verdict}; peak torque not finite"
    limit = "" if applied is None or applied >= peak else f", {applied:.0f} N m applied"
    return f"  {label}: {verdict}; commanded up to {peak:.4g} N m{limit}"


def torque_limit(case_file):
    """[actuator] torque_limit of a case config, following its includes (None if unset)."""
    with open(case_file, "rb") as f:
        c = tomllib.load(f)
    if "torque_limit" in c.get("actuator", {}):
        return c["actuator"]["torque_limit"]
    inc = c.get("include")
    return torque_limit(os.path.join(os.path.dirname(case_file), inc)) if inc else None


def case_labels(summary, run):
    """Case name -> "name (186 N m limit)" or "name (no limit)"."""
    base = os.path.dirname(run["config_file"])
    labels = {}
    for c in summary["config"]["cases"]:
        try:
            lim = torque_limit(os.path.join(base, c["file"]))
        except (OSError, tomllib.TOMLDecodeError):
            lim = None
        labels[c["name"]] = c["name"] + ("" if lim is None else f" ({lim:g} N m limit)" if lim > 0 else " (no limit)")
    return labels


def robust_up_to(levels):
    """The largest level up to which every level stabilised >= 95 % of its trials, or -1."""
    upto = -1
    for level, ok, n in sorted(levels):
        if n == 0 or ok / n < 0.95:
            break
        upto = level
    return upto


def main():
    out, config = sys.argv[1], sys.argv[2]
    ev = load(os.path.join(out, "evaluate.json"))
    print(f"swingup main job on {os.path.relpath(config)}:")
    print(f"  eq. (6) trajectory: switching cost f = {ev['f']:.3g} at t_s = {ev['ts']:.4g} s (the paper's goal: f < 0.001)")
    sim = load(os.path.join(out, "simulate.json"))
    print(trial_line(f"the paper's pipeline ({sim['controller']} + {sim['balance']}), nominal plant", sim))
    limited = os.path.join(out, "simulate-limited.json")
    if os.path.exists(limited):
        lim = load(limited)
        print(trial_line(f"the torque-limited nominal ({lim['controller']} + {lim['balance']}), nominal plant", lim))
    sweep = os.path.join(out, "main")
    summary, run = load(os.path.join(sweep, "summary.json")), load(os.path.join(sweep, "run.json"))
    groups = {}
    for c in summary["cells"]:
        key = (c["pipeline"], c["case"], c["parameter"], c["scenario"])
        groups.setdefault(key, []).append((c["level"], c["successes"], c["trials"]))
    levels = sorted({c["level"] for c in summary["cells"]})
    total = sum(c["trials"] for c in summary["cells"])
    print(f"  sweep '{summary['config']['name']}': {total} trials in {run['seconds']:.1f} s; trials stabilised "
          f"at {' / '.join(f'{l:g}' for l in levels)} % of mass and inertia error:")
    ranked = sorted(groups.items(), key=lambda kv: (-robust_up_to(kv[1]), -sum(ok for _, ok, _ in kv[1])))
    label = case_labels(summary, run)
    width = max(len(f"{p} on {label.get(c, c)}") for (p, c, _, _) in groups)
    for (p, c, par, sc), rows in ranked:
        by = {l: (ok, n) for l, ok, n in rows}
        cells = "  ".join(f"{by[l][0]:>3}/{by[l][1]:<3}" if l in by else "   -   " for l in levels)
        extra = "" if (par, sc) == ("all", "none") else f" ({par}, {sc})"
        print(f"    {f'{p} on {label.get(c, c)}':<{width}}  {cells}{extra}")
    (p, c, _, _), rows = ranked[0]
    upto = robust_up_to(rows)
    if upto >= 0:
        print(f"  most robust: {p} on {label.get(c, c)}, at least 95 % stabilised at every level up to {upto:g} %")
    else:
        print("  no case and pipeline stabilised 95 % of its trials even on the nominal plant")
    print(f"  report: {os.path.join(sweep, 'report.html')}")


if __name__ == "__main__":
    main()
