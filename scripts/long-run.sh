#!/usr/bin/env bash
# The scheduled long run of the soundness checks (issue #19): the differential sweeps of
# tests/differential_plans.rs (native = game = brute force, controllers simulated) and the
# mutated-plan property of tests/game_rejects_invalid.rs, with many more cases than
# `cargo test` runs, in survey mode (every case runs; disagreements are counted by kind).
#
#   scripts/long-run.sh [CASES] [SEED]     # defaults: 1,000,000 cases, seed = today's date
#
# On two cores a million generated cases of each sweep take about five hours. Exit non-zero
# when any sweep reports a disagreement.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-1000000}
seed=${2:-$(date +%Y%m%d)}
echo "long run: $cases cases per sweep, seed $seed"
KEEN_DIFF_SURVEY=1 KEEN_DIFF_CASES=$cases KEEN_DIFF_SEED=$seed \
    cargo test --release -p keen --test differential_plans -- --nocapture --test-threads=1
KEEN_MUTATION_SURVEY=1 KEEN_MUTATION_CASES=$((cases / 10)) \
    cargo test --release -p keen --test game_rejects_invalid -- --nocapture
