#!/usr/bin/env bash
# Regenerates the README's figures: the paper's case under Kobe (seismic run) and its
# fixed-points mass-ratio sweep (seismic sweep), and the yielding building's storey loops,
# copied here as PNG.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out="$(mktemp -d)"
cargo run --release --quiet -- run scenarios/kobe.toml --out "$out/run" > /dev/null
sed -e 's/designs = \["fixed-points", "ga"\]/designs = ["fixed-points"]/' scenarios/paper_study.toml > "$out/study.toml"
cargo run --release --quiet -- sweep "$out/study.toml" --out "$out/sweep" > /dev/null
cargo run --release --quiet -- run scenarios/yielding.toml --out "$out/yielding" > /dev/null
cp "$out/run/kobe_x2_normalised.png" "$out/sweep/j1_mu1_kobe.png" docs/src/figures/
cp "$out/yielding/elcentro_x2_storey_loops.png" docs/src/figures/yielding_storey_loops.png
echo "wrote docs/src/figures/kobe_x2_normalised.png, j1_mu1_kobe.png and yielding_storey_loops.png"
