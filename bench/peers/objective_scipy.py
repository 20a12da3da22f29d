#!/usr/bin/env python3
"""Peer: the switching cost f of eq. (11) in Python with scipy's solve_ivp, for timing
against swingup's objective at the same accuracy. Re-implements the model of docs/model.md
independently (numpy-free scalar math for the right-hand side, as fast as plain Python
gets) and integrates eq. (10) with RK45 (the same Dormand-Prince 5(4) pair as swingup's
default) at the same rtol/atol.

usage: objective_scipy.py PARAMS.json [--rtol 1e-8] [--repeat 5] [--target q1 q2 q3]
prints JSON: {"f": ..., "seconds_per_evaluation": ..., "rhs_evaluations": ...}"""
import argparse
import json

from numpy.polynomial import chebyshev as cheb
import math
import time

from scipy.integrate import solve_ivp

m = (1.258, 5.686, 2.162)
L = (0.340, 0.290, 0.520)
l = (0.170, 0.145, 0.260)
J = (0.0121, 0.0398, 0.0487)
g = 9.8
d1 = m[0] * l[0] ** 2 + J[0] + (m[1] + m[2]) * L[0] ** 2
d2 = m[1] * l[1] ** 2 + J[1] + m[2] * L[1] ** 2
d3 = m[2] * l[2] ** 2 + J[2]
b12 = (m[1] * l[1] + m[2] * L[1]) * L[0]
b13 = m[2] * l[2] * L[0]
b23 = m[2] * l[2] * L[1]
a = (m[0] * l[0] + (m[1] + m[2]) * L[0], m[1] * l[1] + m[2] * L[1], m[2] * l[2])


def reference(p, t, q1s, q1f):
    q, dq, ddq = q1s, 0.0, 0.0
    for A, c, s in ((p["A1"], p["t1"], p["s1"]), (p["A2"], p["t2"], p["s2"])):
        u = t - c
        E = math.exp(-0.5 * u * u / (s * s))
        dE = -u / (s * s) * E
        ddE = (u * u / (s * s) - 1.0) / (s * s) * E
        q += A * t * t * E
        dq += A * (2 * t * E + t * t * dE)
        ddq += A * (2 * E + 4 * t * dE + t * t * ddE)
    k = p["k"]
    e = math.exp(-k * t)
    D = e + 1.0
    delta = q1s - q1f
    P = e * (e - 1.0 - k * t)
    dP = k * e * (k * t - 2 * e)
    q += (e * (k * t + 1.0) - 1.0) / D * delta
    dq += k * P / (D * D) * delta
    ddq += k * (dP / (D * D) + 2 * k * e * P / D ** 3) * delta
    if p.get("correction"):  # terminal correction (beyond the paper): (t/ts)^m sum c_j T_j(2t/ts - 1)
        ts, m, c = p["ts"], p["correction_power"], p["correction"]
        x = 2.0 * t / ts - 1.0
        S = cheb.chebval(x, c)
        dS = cheb.chebval(x, cheb.chebder(c)) * 2.0 / ts if len(c) > 1 else 0.0
        ddS = cheb.chebval(x, cheb.chebder(c, 2)) * 4.0 / ts ** 2 if len(c) > 2 else 0.0
        tau = t / ts
        w, dw, ddw = tau ** m, m * tau ** (m - 1) / ts, m * (m - 1) * tau ** (m - 2) / ts ** 2
        q += w * S
        dq += dw * S + w * dS
        ddq += ddw * S + 2 * dw * dS + w * ddS
    return q, dq, ddq


def make_rhs(p, q1s, q1f, counter):
    def rhs(t, y):
        counter[0] += 1
        q1, dq1, ddq1 = reference(p, t, q1s, q1f)
        q2, q3, dq2, dq3 = y
        c2, c3, c23 = math.cos(q2), math.cos(q3), math.cos(q2 + q3)
        s2, s3, s23 = math.sin(q2), math.sin(q3), math.sin(q2 + q3)
        D12, D13, D23 = b12 * c2, b13 * c23, b23 * c3
        M21 = d2 + d3 + 2 * D23 + D12 + D13
        M31 = d3 + D23 + D13
        M22 = d2 + d3 + 2 * D23
        M23 = d3 + D23
        M33 = d3
        w1, w2, w3 = dq1, dq1 + dq2, dq1 + dq2 + dq3
        cc2 = b12 * s2 * w1 * w1 - b23 * s3 * w3 * w3
        cc3 = b13 * s23 * w1 * w1 + b23 * s3 * w2 * w2
        th2, th3 = q1 + q2, q1 + q2 + q3
        g2, g3 = -g * a[1] * math.sin(th2), -g * a[2] * math.sin(th3)
        H2, H3 = cc2 + cc3 + g2 + g3, cc3 + g3
        r2, r3 = -H2 - M21 * ddq1, -H3 - M31 * ddq1
        det = M22 * M33 - M23 * M23
        return [dq2, dq3, (r2 * M33 - M23 * r3) / det, (M22 * r3 - M23 * r2) / det]
    return rhs


def evaluate(p, rtol, atol, q1s, q1f, target, method="RK45"):
    counter = [0]
    sol = solve_ivp(make_rhs(p, q1s, q1f, counter), (0.0, p["ts"]), [0.0, 0.0, 0.0, 0.0], method=method,
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise SystemExit(f"objective_scipy.py: solve_ivp failed: {sol.message}")
    q1, dq1, _ = reference(p, p["ts"], q1s, q1f)
    q2, q3, dq2, dq3 = sol.y[:, -1]
    x = (q1, q2, q3, dq1, dq2, dq3)
    f = sum(abs(x[i] - target[i]) for i in range(3)) + sum(abs(v) for v in x[3:])
    return f, x, counter[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("params")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=None, help="default: the rtol")
    ap.add_argument("--method", default="RK45", help="a solve_ivp explicit method: RK45, DOP853")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--target", type=float, nargs=3, default=[0.0, 0.0, 0.0])
    args = ap.parse_args()
    p = json.load(open(args.params))["params"]
    atol = args.rtol if args.atol is None else args.atol
    best = float("inf")
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        f, x, n = evaluate(p, args.rtol, atol, -math.pi, args.target[0], args.target, args.method)
        best = min(best, time.perf_counter() - t0)
    print(json.dumps({"f": f, "state_at_ts": list(map(float, x)), "seconds_per_evaluation": best,
                      "rhs_evaluations": n, "method": "scipy " + args.method, "rtol": args.rtol, "atol": atol}))


if __name__ == "__main__":
    main()
