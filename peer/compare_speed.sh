#!/usr/bin/env bash
# Runs seismic's Newmark benchmarks and the OpenSeesPy peer back to back on the same linear
# model (paper's building, small-angle pendulum, Kobe, 0.714 ms steps) and prints the ratio of
# the median times per step and design: the general driver, the fixed-size path of a single
# `seismic run`, and four designs in lockstep lanes, and where the CPU has AVX-512 eight (as a
# sweep steps them there). One thread each.
# Needs: pip install openseespy numpy; apt-get install libblas3 liblapack3.
set -euo pipefail
cd "$(dirname "$0")/.."
# A stale eight-lane result (from a CPU with AVX-512) must not be read on one without.
rm -rf target/criterion/newmark_kobe/linear_lanes8
cargo bench --bench integrator -- --warm-up-time 2 --measurement-time 5 'newmark_kobe/linear/' >/dev/null
python3 peer/opensees_linear.py --json target/opensees_peer.json
python3 - <<'PY'
import json
peer = json.load(open("target/opensees_peer.json"))["kobe"]["ns_per_step_median"]
print(f"OpenSeesPy Newmark (same model): {peer:.0f} ns/step (median of 5)")
import os
for path, what in [("general", "general driver"), ("single", "single run"), ("lanes", "sweep, 4 lanes"),
                   ("lanes8", "sweep, 8 lanes (AVX-512)")]:
    d = f"target/criterion/newmark_kobe/linear_{path}/new"
    if not os.path.exists(d):
        print(f"seismic Newmark, {what}: not run on this CPU")
        continue
    e = json.load(open(f"{d}/estimates.json"))
    b = json.load(open(f"{d}/benchmark.json"))
    ours = e["median"]["point_estimate"] / b["throughput"]["Elements"]
    print(f"seismic Newmark, {what} (linear, 4 DOF): {ours:.1f} ns/step and design (criterion median); "
          f"{peer / ours:.0f}x faster than OpenSeesPy")
PY
