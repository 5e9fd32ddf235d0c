#!/usr/bin/env bash
# One fuzz campaign spread over a Slurm job array: one shard per array task, then a merge job that
# runs only when every shard succeeded (--dependency=afterok). The merged fuzz.json is byte-identical
# to `hoverproof fuzz --samples $SAMPLES --seed $SEED --json` on one machine.
#
# Submit from the directory that should hold the results (the platform file, if any, must be at the
# same path for the merge job):
#     N=64 SAMPLES=100000000 SEED=1 bash examples/slurm/fuzz_array.sbatch
# which runs, in effect,
#     jid=$(sbatch --parsable --array=0-$((N-1)) examples/slurm/fuzz_array.sbatch)
#     sbatch --dependency=afterok:$jid --wrap "hoverproof merge parts/fuzz-*-of-$N.json --json fuzz.json"
#
#SBATCH --job-name=hoverproof-fuzz
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=parts/%x-%A_%a.log
set -euo pipefail

N=${N:-16}
SAMPLES=${SAMPLES:-10000000}
SEED=${SEED:-1}
HOVERPROOF=${HOVERPROOF:-hoverproof}
EXTRA=${EXTRA:-}   # further fuzz options, identical for every shard (e.g. "--claim (6.40)")

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
    # Not inside an array task: submit the array and the dependent merge.
    mkdir -p parts
    jid=$(sbatch --parsable --array=0-$((N - 1)) \
        --export=ALL,N="$N",SAMPLES="$SAMPLES",SEED="$SEED",HOVERPROOF="$HOVERPROOF",EXTRA="$EXTRA" "$0")
    sbatch --dependency=afterok:"$jid" --job-name=hoverproof-merge --output=parts/merge-%j.log \
        --wrap "$HOVERPROOF merge parts/fuzz-*-of-$N.json --json fuzz.json"
    echo "submitted array $jid (shards 0..$((N - 1))) and its merge"
    exit 0
fi

# Inside array task K: shard K/N, rayon on the task's cores.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
K=$SLURM_ARRAY_TASK_ID
# shellcheck disable=SC2086
"$HOVERPROOF" fuzz --samples "$SAMPLES" --seed "$SEED" $EXTRA --shard "$K/$N" --json \
    > "parts/fuzz-$K-of-$N.json.tmp"
mv "parts/fuzz-$K-of-$N.json.tmp" "parts/fuzz-$K-of-$N.json"
