#!/usr/bin/env bash
# The GPU check (issue 36), one prepared run of a few minutes on one GPU (budget: under 8 minutes):
#   1. train ppo=paper device=cuda for a few iterations (the paper's 30000 envs x 64 steps): samples/s;
#   2. the 1-D training env alone at 30000 envs on the GPU: env-steps/s;
#   3. the CUDA-trained checkpoint exported again in a process that sees no GPU, and both exports (training's own,
#      made on the GPU machine, and that one) flown in MuJoCo on the same seeds: their episodes.csv must be equal;
#   4. the figures written to docs/performance/gpu.md.
#
#   benchmarks/gpu_check.sh             # on a machine with CUDA
#   benchmarks/gpu_check.sh --dry-run   # anywhere: everything but the GPU (device=cpu, tiny budgets, the report
#                                       # written to a temporary folder, not docs/)
#
# PYTHON names the interpreter whose wavelander runs (default: python); WORK the scratch folder (default: a new
# temporary one). Exits non-zero when a step fails or the two exports do not fly the same.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python}
WORK=${WORK:-$(mktemp -d)}
mkdir -p "$WORK"
wl() { "$PYTHON" -m wavelander "$@"; }

case "${1:-}" in
  "")
    mode=gpu device=cuda envs=30000 seeds=5 report=docs/performance/gpu.md
    budget=(ppo.max_iterations=5)
    ;;
  --dry-run)
    mode=dry-run device=cpu envs=256 seeds=2 report=$WORK/gpu.md
    budget=(ppo.num_envs=64 ppo.num_steps_per_env=8 ppo.num_mini_batches=2 ppo.max_iterations=2
            ppo.validation_episodes=16 env.episode_length_s=5 eval.time_limit_s=5)
    ;;
  *) echo "usage: benchmarks/gpu_check.sh [--dry-run]" >&2; exit 2 ;;
esac
if [[ $mode == gpu ]]; then
  "$PYTHON" -c "import torch, sys; sys.exit(0 if torch.cuda.is_available() else 'error: no CUDA device here; fix: run it on a GPU machine, or pass --dry-run')"
fi
where=(output_dir="$WORK" tracking.enabled=false)
fly=(--seeds "$seeds" "eval.vehicles=[cf2]" "eval.waves=[60deg]" "eval.strategies=[wavelander]" eval.threads=1)
echo "gpu_check ($mode): scratch in $WORK"

echo "== 1. train ppo=paper device=$device ${budget[*]}"
wl train ppo=paper device="$device" "${budget[@]}" "${where[@]}" run_name=gpu_train --dry-run > "$WORK/train.yaml"
wl train ppo=paper device="$device" "${budget[@]}" "${where[@]}" run_name=gpu_train 2>&1 | tee "$WORK/train.log"
train_dir=$(ls -d "$WORK"/train/*-gpu_train | head -n 1)

echo "== 2. the 1-D training env at $envs envs"
"$PYTHON" benchmarks/gpu_check.py env --device "$device" --envs "$envs" --out "$WORK/env.json"

echo "== 3. export without a GPU, fly both exports in MuJoCo"
CUDA_VISIBLE_DEVICES="" wl export "$train_dir" device=cpu "${where[@]}" run_name=gpu_export_cpu
cpu_export=$(ls -d "$WORK"/export/*-gpu_export_cpu | head -n 1)/exported/policy.pt
wl eval "${fly[@]}" --policy "$train_dir/exported/policy.pt" "${budget[@]}" "${where[@]}" run_name=gpu_fly_train
wl eval "${fly[@]}" --policy "$cpu_export" "${budget[@]}" "${where[@]}" run_name=gpu_fly_cpu

echo "== 4. the report"
"$PYTHON" benchmarks/gpu_check.py report --mode "$mode" --device "$device" --train-log "$WORK/train.log" \
  --env "$WORK/env.json" --flown "$(ls -d "$WORK"/evaluate/*-gpu_fly_train)" "$(ls -d "$WORK"/evaluate/*-gpu_fly_cpu)" \
  --command "benchmarks/gpu_check.sh${1:+ $1}" --out "$report"
