#!/usr/bin/env bash
# Run the studies of studies/ (or those named) and copy each report, CSV and plot into
# docs/studies/<name>/, which docs/accuracy-cost.md presents. Cases whose results are already in
# out/studies/ are reused; pass --force to rerun everything (after changing the solver).
#   bash scripts/studies.sh                      # all: table3, knobs, effects, convergence
#   bash scripts/studies.sh effects --force      # one, rerun
set -euo pipefail
cd "$(dirname "$0")/.."
names=()
extra=()
for a in "$@"; do
  case "$a" in
    -*) extra+=("$a") ;;
    *) names+=("$a") ;;
  esac
done
[ ${#names[@]} -gt 0 ] || names=(table3 knobs effects convergence)
cargo build --release -p sph-cli
for n in "${names[@]}"; do
  ./target/release/sph study "studies/$n.toml" --out "out/studies/$n" "${extra[@]}"
  mkdir -p "docs/studies/$n"
  cp "out/studies/$n/report.md" "out/studies/$n/results.csv" "docs/studies/$n/"
  cp out/studies/"$n"/*.png "docs/studies/$n/" 2>/dev/null || true
  echo "docs/studies/$n/ updated"
done
python3 scripts/accuracy_cost_tables.py
