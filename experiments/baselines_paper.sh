#!/usr/bin/env bash
# The comparison of docs/baselines.md (issue 16 item 4): scenarios/paper.yaml, 300,000 steps,
# seeds 0-4 (tuning seeds), agents paper, random, braitenberg, ppo and ppo-tuned; one
# `colornav baseline` process per agent and seed, at most JOBS (default 2) at a time under
# nice -n 19, torch on one thread; then one merged folder, its tables (per tenth of the experience) and its figure.
#
#   experiments/baselines_paper.sh OUT [SEEDS] [AGENTS...]
#   experiments/baselines_paper.sh results/b16            # everything (PPO dominates: 56-83
#                                                         # CPU-s per 30,000 steps measured)
#   experiments/baselines_paper.sh results/b16 "0 1" ppo  # some of it
#
# Needs `colornav` with the rl extra on PATH (pip install torch==2.13.0 && pip install -e ".[rl]").
# A job whose folder exists (OUT/jobs/AGENT-sSEED/baseline_*) is not run again, so an
# interrupted run is resumed by running the same command.
set -euo pipefail
out=${1:?usage: $0 OUT [SEEDS] [AGENTS...]}
seeds=${2:-0 1 2 3 4}
shift $(($# < 2 ? $# : 2))
agents=("$@")
[ ${#agents[@]} -gt 0 ] || agents=(paper random braitenberg ppo ppo-tuned)
steps=${STEPS:-300000}
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 # torch.set_num_threads(1): cores are shared

job() { # AGENT SEED: one folder under OUT/jobs/AGENT-sSEED, CPU time in its time.txt
    local dir=$out/jobs/$1-s$2
    if compgen -G "$dir/baseline_*" >/dev/null; then return 0; fi
    mkdir -p "$dir"
    /usr/bin/time -o "$dir/time.txt" -f "%U user %S sys %e wall" \
        nice -n 19 colornav baseline scenarios/paper.yaml -a "$1" --seeds "$2:$(($2 + 1))" \
        --steps "$steps" --out "$dir" --no-plot -q >"$dir/table.txt"
}
export -f job
export out steps
for seed in $seeds; do for agent in "${agents[@]}"; do echo "$agent $seed"; done; done |
    xargs -P "${JOBS:-2}" -L 1 bash -c 'job "$0" "$1"'

folders=() # in the order of the agents given, then of the seeds
for agent in "${agents[@]}"; do for seed in $seeds; do
    folders+=("$out/jobs/$agent-s$seed"/baseline_*)
done; done
colornav baseline-merge "${folders[@]}" --out "$out" --no-plot | tail -n 1 >"$out/merged.txt"
run=$(cat "$out/merged.txt")
colornav baseline-summary "$run" --blocks $((steps / 10)) # tenths of the experience
colornav plot-baselines "$run"
