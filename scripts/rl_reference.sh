#!/usr/bin/env bash
# the full ppo reference runs (docs/benchmarks/rl.md): cartpole must reach a mean return >= 475
# over 100 episodes within 200k steps for each of seeds 1, 2, 3, and the gridpush cnn >= 95 %
# success. usage: scripts/rl_reference.sh [OUT_DIR]   (PUSHTAMP_BIN overrides build/app/pushtamp;
# RL_ENVS and RL_SEEDS override "cartpole gridpush" and "1 2 3")
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${PUSHTAMP_BIN:-$here/build/app/pushtamp}"
out="${1:-$here/out/rl_reference}"
[ -x "$bin" ] || { echo "rl_reference: $bin not built (cmake --build build --target pushtamp)" >&2; exit 2; }
mkdir -p "$out"

field() { grep -o "\"$2\":[^,}]*" "$1" | head -1 | cut -d: -f2; }

failed=0
echo "env       seed  solved  solved_at  window_return  window_success  greedy_return  greedy_success  wall_s  steps/s"
for env in ${RL_ENVS:-cartpole gridpush}; do
  for seed in ${RL_SEEDS:-1 2 3}; do
    run="$out/${env}_seed$seed"
    status=0
    "$bin" rl-selftest --env "$env" --seed "$seed" --steps 200000 --out "$run" --json --no-progress \
      > "$run.json" || status=$?
    [ "$status" -eq 0 ] || failed=1
    greedy="$(grep -o '"eval_greedy":{[^}]*}' "$run.json")"
    printf "%-9s %4s  %-6s  %9s  %13.1f  %14.3f  %13.1f  %14.3f  %6.1f  %7.0f\n" "$env" "$seed" \
      "$(field "$run.json" solved)" "$(field "$run.json" solved_at_step)" \
      "$(field "$run.json" final_window_mean_return)" "$(field "$run.json" final_window_success_rate)" \
      "$(echo "$greedy" | grep -o '"mean_return":[^,}]*' | cut -d: -f2)" \
      "$(echo "$greedy" | grep -o '"success_rate":[^,}]*' | cut -d: -f2)" \
      "$(field "$run.json" wall_s)" "$(field "$run.json" steps_per_s)"
  done
done
echo "results, metrics.csv and learning_curve.png per run in $out"
exit "$failed"
