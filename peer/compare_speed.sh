#!/usr/bin/env bash
# Runs seismic's Newmark benchmarks and the OpenSeesPy peer back to back on the same linear
# model (paper's building, small-angle pendulum, Kobe, 0.714 ms steps) and prints the ratio of
# the median times per step and design: the general driver, the fixed-size path of a single
# `seismic run`, and four designs in lockstep lanes, and where the CPU has AVX-512 eight (as a
# sweep steps them there). One thread each. Then the same for a yielding building (issue #28):
# the 3-storey bilinear building with P-Delta and a TMD of tests/data/opensees/inelastic.json
# (case three_bilinear_tmd), its Bouc-Wen and linear-storey variants, at 0.002 s steps
# (`benches/inelastic.rs` against `peer/opensees_inelastic.py --time`), and the ratio of a
# yielding step to the linear building's.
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

cargo bench --bench inelastic -- --warm-up-time 2 --measurement-time 5 >/dev/null
python3 peer/opensees_inelastic.py --time target/opensees_inelastic_time.json >/dev/null
python3 - <<'PY'
import json
peer = json.load(open("target/opensees_inelastic_time.json"))
def ours(name):
    d = f"target/criterion/inelastic_3storey_tmd/{name}/new"
    e = json.load(open(f"{d}/estimates.json"))
    b = json.load(open(f"{d}/benchmark.json"))
    return e["median"]["point_estimate"] / b["throughput"]["Elements"]
linear = ours("linear_single")
for law in ["bilinear", "bouc_wen", "linear"]:
    p = peer[law]["ns_per_step_median"]
    print(f"3-storey {law} + TMD: OpenSeesPy {p:.0f} ns/step (median of 5); seismic single run "
          f"{ours(law + '_single'):.1f} ns/step ({p / ours(law + '_single'):.0f}x)", end="")
    if law != "linear":
        print(f", general driver {ours(law + '_general'):.1f} ns, four lanes {ours(law + '_lanes'):.1f} ns per design "
              f"({p / ours(law + '_lanes'):.0f}x); a yielding step costs {ours(law + '_single') / linear:.2f} "
              f"times the linear building's")
    else:
        print()
PY
