"""Peer references for yielding storeys (issue #28): shear buildings whose storeys are OpenSees
`Steel01` (three arguments) or `BoucWen` (A = 1, no degradation) zeroLength springs, built in
OpenSees (OpenSeesPy) from the issue's formulas alone, integrated by OpenSees' Newmark average
acceleration with Newton iterations, and written to tests/data/opensees/inelastic.json, which
`tests/inelastic.rs` compares seismic against.

    pip install openseespy numpy   (Debian: apt-get install libblas3 liblapack3)
    python3 peer/opensees_inelastic.py [--out tests/data/opensees/inelastic.json]
    python3 peer/opensees_inelastic.py --time target/opensees_inelastic_time.json   (speed only)

Modelling (the conventions seismic states in docs/src/inelastic.md):
- storey i is a zeroLength element between floor i-1 and floor i (the ground is node 0), with
  `-doRayleigh 1`; Rayleigh damping is `rayleigh(0, 0, a1, 0)` (a1 times the storeys' initial
  stiffness) plus a dashpot a0 m_i from each floor to the ground; an SDOF's modal damping is a
  dashpot c = 2 zeta sqrt(k m);
- P-Delta is a parallel zeroLength `Elastic` of -P_i / h_i with `-doRayleigh 0`,
  P_i = 9.81 m/s2 times the mass of floor i and above (the absorber's included);
- a tuned mass damper is a node of its mass tied to the roof by an `Elastic` spring and a
  `Viscous` dashpot, `-doRayleigh 0` (it keeps its own damping);
- records in g are converted with 9.80665 m/s2; the analysis step is a tenth of the record's.
"""
import argparse
import json
import math
import os
import statistics
import time

import numpy as np
import openseespy.opensees as ops

HERE = os.path.dirname(os.path.abspath(__file__))
G_REC = 9.80665
G = 9.81


def read_chopra():
    path = os.path.join(HERE, "..", "ground_motions", "elcentro_1940_ns_chopra.csv")
    rows = [line.split(",") for line in open(path).read().splitlines()[1:] if line.strip()]
    t = [float(r[0]) for r in rows]
    return t[1] - t[0], [float(r[1]) * G_REC for r in rows]


def modes(m, k):
    """Circular frequencies (ascending) and shapes (columns, roof = 1) of a shear chain."""
    n = len(m)
    K = np.zeros((n, n))
    for i in range(n):
        K[i, i] += k[i]
        if i > 0:
            K[i - 1, i - 1] += k[i]
            K[i - 1, i] -= k[i]
            K[i, i - 1] -= k[i]
    lam, phi = np.linalg.eig(np.linalg.solve(np.diag(m), K))
    order = np.argsort(lam)
    return np.sqrt(lam[order]), phi[:, order] / phi[-1, order]


def rayleigh_coefficients(w, modes_, ratios):
    wi, wj = w[modes_[0] - 1], w[modes_[1] - 1]
    zi, zj = ratios
    d = wj * wj - wi * wi
    return 2 * wi * wj * (zi * wj - zj * wi) / d, 2 * (zj * wj - zi * wi) / d


def storey_material(tag, law, k, fy, r, bw):
    if law == "linear":
        ops.uniaxialMaterial("Elastic", tag, k)
    elif law == "bilinear":
        ops.uniaxialMaterial("Steel01", tag, fy, k, r)
    else:
        n, beta, gamma = bw
        uy = fy / k
        ops.uniaxialMaterial("BoucWen", tag, r, k, n, gamma / uy ** n, beta / uy ** n, 1.0, 0.0, 0.0, 0.0, 1e-12, 50)


def build(case, dt, acc):
    """Builds one case's model and transient analysis in OpenSees; returns the storey count."""
    m, k = case["floor_masses_kg"], case["storey_stiffness_n_per_m"]
    n = len(m)
    law, fy, r = case["law"], case.get("yield_force_n", [0.0] * n), case.get("post_yield_ratio", [0.0] * n)
    bw = (case.get("exponent", 2.0), case.get("beta", 0.5), case.get("gamma", 0.5))
    tmd = case.get("tmd")
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    ops.node(0, 0.0)
    ops.fix(0, 1)
    for i in range(n):
        ops.node(i + 1, 0.0, "-mass", m[i])
    a0 = a1 = 0.0
    if "rayleigh" in case:
        w, _ = modes(m, k)
        a0, a1 = rayleigh_coefficients(w, case["rayleigh"]["modes"], case["rayleigh"]["ratios"])
    tag = 1
    for i in range(n):
        storey_material(tag, law, k[i], fy[i], r[i], bw)
        ops.element("zeroLength", 100 + i, i, i + 1, "-mat", tag, "-dir", 1, "-doRayleigh", 1)
        tag += 1
        if a0 > 0:
            ops.uniaxialMaterial("Viscous", tag, a0 * m[i], 1.0)
            ops.element("zeroLength", 200 + i, 0, i + 1, "-mat", tag, "-dir", 1, "-doRayleigh", 0)
            tag += 1
    if "damping_ns_per_m" in case:
        ops.uniaxialMaterial("Viscous", tag, case["damping_ns_per_m"], 1.0)
        ops.element("zeroLength", 300, 0, 1, "-mat", tag, "-dir", 1, "-doRayleigh", 0)
        tag += 1
    md = tmd["mass_kg"] if tmd else 0.0
    if case.get("storey_height_m"):
        h = case["storey_height_m"]
        for i in range(n):
            p = G * (sum(m[i:]) + md)
            ops.uniaxialMaterial("Elastic", tag, -p / h[i])
            ops.element("zeroLength", 400 + i, i, i + 1, "-mat", tag, "-dir", 1, "-doRayleigh", 0)
            tag += 1
    if tmd:
        ops.node(n + 1, 0.0, "-mass", md)
        ops.uniaxialMaterial("Elastic", tag, tmd["stiffness_n_per_m"])
        ops.element("zeroLength", 500, n, n + 1, "-mat", tag, "-dir", 1, "-doRayleigh", 0)
        ops.uniaxialMaterial("Viscous", tag + 1, tmd["damping_ns_per_m"], 1.0)
        ops.element("zeroLength", 501, n, n + 1, "-mat", tag + 1, "-dir", 1, "-doRayleigh", 0)
    if a1 > 0:
        ops.rayleigh(0.0, 0.0, a1, 0.0)
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *acc)
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    return n


def analyse(case, dt, acc):
    """Runs one case; returns roof peak, per-storey peak drift, peak force and work (trapezoid)."""
    n = build(case, dt, acc)
    law, k = case["law"], case["storey_stiffness_n_per_m"]
    sub = 10
    hstep = dt / sub
    steps = (len(acc) - 1) * sub
    peak_roof = 0.0
    peak_drift = [0.0] * n
    peak_force = [0.0] * n
    work = [0.0] * n
    last = [(0.0, 0.0)] * n
    for _ in range(steps):
        assert ops.analyze(1, hstep) == 0
        x = [ops.nodeDisp(i + 1, 1) for i in range(n)]
        peak_roof = max(peak_roof, abs(x[-1]))
        for i in range(n):
            d = x[i] - (x[i - 1] if i > 0 else 0.0)
            f = ops.eleResponse(100 + i, "material", 1, "stress")[0] if law != "linear" else k[i] * d
            peak_drift[i] = max(peak_drift[i], abs(d))
            peak_force[i] = max(peak_force[i], abs(f))
            d0, f0 = last[i]
            work[i] += 0.5 * (f0 + f) * (d - d0)
            last[i] = (d, f)
    ops.wipe()
    return dict(peak_roof_m=peak_roof, peak_drift_m=peak_drift, peak_shear_n=peak_force,
                hysteretic_energy_j=work, residual_drift_m=[d for d, _ in last])


def den_hartog_tmd(m, k, mu):
    """A TMD of mass mu x the building's mass, tuned to mode 1 by Den Hartog's rules."""
    w, _ = modes(m, k)
    md = mu * sum(m)
    f = 1 / (1 + mu)
    zeta = math.sqrt(3 * mu / (8 * (1 + mu) ** 3))
    wd = f * w[0]
    return dict(mass_kg=md, stiffness_n_per_m=md * wd * wd, damping_ns_per_m=2 * zeta * md * wd)


def time_per_step(case, dt, acc, repeats):
    """Median wall time of ops.analyze per step (ns) of one case at a tenth of the record's
    step, in one call and without recording (OpenSees at its fastest)."""
    times = []
    for _ in range(repeats):
        build(case, dt, acc)
        steps = (len(acc) - 1) * 10
        start = time.perf_counter()
        assert ops.analyze(steps, dt / 10) == 0
        times.append((time.perf_counter() - start) / steps)
        ops.wipe()
    return 1e9 * statistics.median(times), steps


def time_cases(path, out, repeats):
    """Times the case benches/inelastic.rs runs (three_bilinear_tmd of the references at
    `path`) with bilinear, Bouc-Wen and linear storeys, as that benchmark varies it."""
    dt, acc = read_chopra()
    case = json.load(open(path))["cases"]["three_bilinear_tmd"]
    result = {}
    for label, law in [("bilinear", "bilinear"), ("bouc_wen", "bouc-wen"), ("linear", "linear")]:
        c = dict(case, law=law, exponent=2.0, beta=0.5, gamma=0.5)
        ns, steps = time_per_step(c, dt, [a * c["scale"] for a in acc], repeats)
        result[label] = dict(ns_per_step_median=ns, steps=steps, step_s=dt / 10)
        print(f"OpenSeesPy, 3-storey {law} + TMD: {ns:.0f} ns/step (median of {repeats}, {steps} steps)")
    with open(out, "w") as f:
        json.dump(result, f, indent=1)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(HERE, "..", "tests", "data", "opensees", "inelastic.json"))
    parser.add_argument("--time", metavar="JSON", help="time the benchmark's case instead, writing JSON")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if args.time:
        return time_cases(args.out, args.time, args.repeats)
    dt, acc = read_chopra()
    cases = {}

    # Chopra's SDOF: T = 0.5 s, zeta = 5 %, b = 5 %, f_y = 0.25 k u_0 with u_0 its elastic peak.
    m, k = 1.0, (2 * math.pi / 0.5) ** 2
    sdof = dict(floor_masses_kg=[m], storey_stiffness_n_per_m=[k], damping_ns_per_m=2 * 0.05 * math.sqrt(k * m))
    elastic = analyse(dict(sdof, law="linear"), dt, acc)
    cases["sdof_elastic"] = dict(sdof, law="linear", **elastic)
    fy = 0.25 * k * elastic["peak_roof_m"]
    case = dict(sdof, law="bilinear", yield_force_n=[fy], post_yield_ratio=[0.05])
    cases["sdof_bilinear"] = dict(case, **analyse(case, dt, acc))

    # Chopra's 5-storey building: 45 000 kg and 5.482e6 N/m a storey, Rayleigh 5 % on modes 1-2.
    five = dict(floor_masses_kg=[45000.0] * 5, storey_stiffness_n_per_m=[5.482e6] * 5,
                rayleigh=dict(modes=[1, 2], ratios=[0.05, 0.05]))
    elastic = analyse(dict(five, law="linear"), dt, acc)
    cases["five_elastic"] = dict(five, law="linear", **elastic)
    case = dict(five, law="bilinear", yield_force_n=[0.5 * v for v in elastic["peak_shear_n"]],
                post_yield_ratio=[0.05] * 5)
    cases["five_bilinear"] = dict(case, **analyse(case, dt, acc))

    # The 3-storey building: bilinear storeys, P-Delta, Rayleigh 3 % on modes 1-2, a 2 % TMD.
    m3, k3 = [2.0e5, 2.0e5, 1.6e5], [1.6e8, 1.4e8, 1.0e8]
    three = dict(floor_masses_kg=m3, storey_stiffness_n_per_m=k3, storey_height_m=[4.0, 3.5, 3.5],
                 rayleigh=dict(modes=[1, 2], ratios=[0.03, 0.03]), law="bilinear",
                 yield_force_n=[2.3e6, 1.8e6, 0.9e6], post_yield_ratio=[0.03] * 3, scale=2.0)
    for name, tmd in [("three_bilinear_bare", None), ("three_bilinear_tmd", den_hartog_tmd(m3, k3, 0.02))]:
        case = dict(three, **({"tmd": tmd} if tmd else {}))
        cases[name] = dict(case, **analyse(case, dt, [a * three["scale"] for a in acc]))

    # A 4-storey Bouc-Wen building (n = 2, beta = gamma = 0.5, alpha = 5 %) with a 3 % TMD.
    m4, k4 = [1.5e5] * 4, [1.2e8, 1.1e8, 1.0e8, 0.8e8]
    four = dict(floor_masses_kg=m4, storey_stiffness_n_per_m=k4, rayleigh=dict(modes=[1, 2], ratios=[0.02, 0.02]),
                law="bouc-wen", yield_force_n=[1.6e6, 1.4e6, 1.1e6, 0.7e6], post_yield_ratio=[0.05] * 4,
                exponent=2.0, beta=0.5, gamma=0.5, scale=1.5)
    for name, tmd in [("four_bouc_wen_bare", None), ("four_bouc_wen_tmd", den_hartog_tmd(m4, k4, 0.03))]:
        case = dict(four, **({"tmd": tmd} if tmd else {}))
        cases[name] = dict(case, **analyse(case, dt, [a * four["scale"] for a in acc]))

    out = dict(record="elcentro_1940_ns_chopra.csv", record_units="g", g_record_m_s2=G_REC, g_m_s2=G,
               record_dt_s=dt, step_s=dt / 10, integrator="Newmark 0.5/0.25, Newton, NormDispIncr 1e-12",
               opensees=ops.version() if hasattr(ops, "version") else "openseespy", cases=cases)
    with open(args.out, "w") as f:
        json.dump(out, f, indent=1)
    for name, c in cases.items():
        print(f"{name}: roof peak {c['peak_roof_m']:.7f} m, drifts {[round(d, 6) for d in c['peak_drift_m']]}, "
              f"work {[round(w, 1) for w in c['hysteretic_energy_j']]}")


if __name__ == "__main__":
    main()
