#!/usr/bin/env bash
# The reference outputs of a refactoring: run the four scenes whose energy.csv and particles.csv
# a change that must not alter results has to leave byte-identical (the iron and copper Taylor
# bars, the normal impact at twice the paper's spacing to 5 us, the 1 km/s aluminium flyer plate).
# Usage: scripts/reference-outputs.sh SPH_BINARY OUT_DIR
# Compare two builds: run it with each binary, then
#   for d in case07_iron case14_copper normal_coarse flyer_al_1kms; do
#     cmp A/$d/energy.csv B/$d/energy.csv; cmp A/$d/particles.csv B/$d/particles.csv; done
set -euo pipefail
SPH=$1; OUT=$2; REPO="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$OUT"
sed -e 's/spacing = 0.65e-3/spacing = 1.3e-3/' -e 's/spacing = 0.625e-3/spacing = 1.25e-3/' \
    -e 's/center = \[0.0, 0.0, 5.0e-3\]/center = [0.0, 0.0, 5.6e-3]/' \
    -e 's/end_time = .*/end_time = 5.0e-6/' "$REPO/scenarios/impact/normal.toml" > "$OUT/normal_coarse.toml"
for f in "$REPO/scenarios/taylor/case07_iron.toml" "$REPO/scenarios/taylor/case14_copper.toml" \
         "$OUT/normal_coarse.toml" "$REPO/scenarios/verification/flyer_al_1kms.toml"; do
  "$SPH" run "$f" --out "$OUT/$(basename "$f" .toml)" --force --quiet --threads 2
done
