#!/usr/bin/env bash
# Throughput of one fuzz campaign against the number of shards on this machine (docs/scaling.md).
#
#   scripts/scaling.sh [HOVERPROOF] [ROUNDS]     e.g.  scripts/scaling.sh target/release/hoverproof 3
#
# For N = 1 … cores: N shards of the same campaign at once, shard k pinned to core k (taskset), one rayon
# thread each; the wall time of the slowest shard is the campaign's time. Then the merge of the N parts
# must equal the one-process run byte for byte (cmp). Prints one CSV line per (round, N):
#   round,shards,wall_s,samples_per_s,merge_s,identical
# and writes the lines to target/scaling/scaling.csv for scripts/scaling_figure.py.
set -euo pipefail
bin=${1:-target/release/hoverproof}
rounds=${2:-3}
cores=$(nproc)
out=target/scaling
mkdir -p "$out"
samples=1000000
campaign=(fuzz --claim "(6.40)" --samples "$samples" --local-starts 1 --local-iters 10 --seed 1)
RAYON_NUM_THREADS=1 "$bin" "${campaign[@]}" --json "$out/single.json"
now() { date +%s.%N; }
echo "round,shards,wall_s,samples_per_s,merge_s,identical" | tee "$out/scaling.csv"
for round in $(seq 1 "$rounds"); do
  for n in $(seq 1 "$cores"); do
    rm -f "$out"/part-*.json
    t0=$(now)
    for k in $(seq 0 $((n - 1))); do
      RAYON_NUM_THREADS=1 taskset -c "$k" "$bin" "${campaign[@]}" --shard "$k/$n" \
        --json "$out/part-$k.json" &
    done
    wait
    t1=$(now)
    "$bin" merge "$out"/part-*.json --json "$out/merged.json"
    t2=$(now)
    same=$(cmp -s "$out/merged.json" "$out/single.json" && echo yes || echo no)
    python3 -c "import sys; w=$t1-$t0; print(f'$round,$n,{w:.3f},{$samples/w:.0f},{$t2-$t1:.3f},$same')" \
      | tee -a "$out/scaling.csv"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
