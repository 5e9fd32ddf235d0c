#!/usr/bin/env bash
# Mutation testing, one stratified sample of one crate (docs/mutants.md).
#
#   scripts/mutants.sh CRATE K/N [--list]     e.g.  scripts/mutants.sh verify 0/50
#
# Sample: the crate's mutants in cargo-mutants' order (file, then position), minus the combinatorial
# function-body replacements (a function whose replacement values form a cross product of more than
# 30 candidates, i.e. tuple returns: 10,000 for fuzz's Point::vectors alone) and, in verify, the CLI
# plumbing (src/cmd/, src/main.rs, tested by the CLI tests this recipe does not run); then mutant i is
# in shard K/N when i mod N = K (cargo-mutants' round-robin), so every file and function is sampled in
# proportion. Shards K = 0..N-1 partition the population.
#
# Pass 1, per file: model, bounds, fuzz: the crate's whole suite (≈ 15 s for model; the build dominates);
# verify: the lib unit tests of the file's unit (`checks::flow` for checks/flow/app_d.rs, `checker` for
# checker/steps.rs: tests sit beside the code of their unit) plus the verdict snapshot of only the claims
# whose check the unit defines (the lib test module verify/src/mutants_snapshot.rs with MUTANTS_MODULE;
# one build of verify, the lib's test harness), instead of every
# lib test and the full audit. Pass 2: every mutant pass 1 missed, with the
# crate's whole test suite (`cargo nextest run -p CRATE`: every unit and integration test, in verify the
# full audit snapshots and the CLI tests), so a mutant counts as missed only if the full suite misses it.
#
# Builds with the `mutants` profile of Cargo.toml (the test profile without debug info: a cheaper
# rebuild and re-link per mutant; the first run builds the dependencies once into target/mutants/).
# Runs --in-place in this checkout (no tree copy) under nice -n 19 (MUTANTS_NICE=0 to measure a mutant's cost on a
# free core), one cargo job, a 300 s test timeout (MUTANTS_TIMEOUT; a passing model or bounds suite took at most
# 58 s and 112 s niced under load, 2026-12-17, so 150 s would do for them: exp_so3 mutants that loop cost 300 s each).
# An interrupted run can leave a mutated source file: check `git diff` afterwards.
set -euo pipefail
crate=${1:?crate: model, bounds, fuzz or verify}
shard=${2:?shard K/N, e.g. 0/50}
list_only=${3:-}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export CARGO_BUILD_JOBS=${CARGO_BUILD_JOBS:-1}
out=${MUTANTS_OUT:-$root/target/mutants-runs}/$crate-${shard/\//-of-}
mkdir -p "$out"
mutants=(nice -n "${MUTANTS_NICE:-19}" cargo mutants --in-place --no-shuffle --test-tool nextest --profile mutants)
excludes=()
[ "$crate" = verify ] && excludes=(-e 'verify/src/cmd/**' -e verify/src/main.rs)

# The sample: name and file of each mutant, one a line (tab-separated).
"${mutants[@]}" --list -p "$crate" "${excludes[@]}" > "$out/all.txt"
python3 - "$out" "$shard" <<'PY'
import json, sys, collections
out, shard = sys.argv[1], sys.argv[2]
k, n = map(int, shard.split('/'))
names = [line.rstrip("\n") for line in open(f"{out}/all.txt") if line.strip()]
def body(nm):  # "file:l:c: replace f -> T with V": the function-body group
    return nm.split(" with ", 1)[0] if " -> " in nm and " replace " in nm else None
groups = collections.Counter(body(x) for x in names if body(x))
big = {g for g, c in groups.items() if c > 30}
kept = [x for x in names if body(x) not in big]
sample = [x for i, x in enumerate(kept) if i % n == k]
with open(f"{out}/population.txt", "w") as f:
    f.write(f"listed {len(names)}, excluded {len(names) - len(kept)} in {len(big)} cross-product bodies, population {len(kept)}, sample {len(sample)}\n")
    for g in sorted(big):
        f.write(f"excluded: {g} ({groups[g]})\n")
with open(f"{out}/sample.tsv", "w") as f:
    for x in sample:
        f.write(x.split(":", 1)[0] + "\t" + x + "\n")
PY
cat "$out/population.txt" | head -1
[ "$list_only" = --list ] && { cut -f2 "$out/sample.tsv"; exit 0; }

# cargo-mutants' regexes: escape the metacharacters (what regex::escape escapes).
regex_of() { sed -e 's/[][\\.+*?(){}|^$#&~-]/\\&/g' -e 's/^/^/' -e 's/$/$/'; }
unit_of() {  # verify/src/checks/flow/app_d.rs -> checks::flow ; checks/controller.rs -> checks::controller ;
            # checks/mod.rs -> checks ; checker/steps.rs -> checker ; lib.rs -> "" (every lib test, every claim)
  local p=${1#"$crate"/src/}; p=${p%.rs}; p=${p%/mod}; [ "$p" = lib ] && p=""
  local IFS=/; read -r -a parts <<< "$p"
  if [ "${parts[0]:-}" = checks ] && [ "${#parts[@]}" -gt 1 ]; then echo "checks::${parts[1]}"; else echo "${parts[0]:-}"; fi
}

# run DIR FILE-ARGS TARGETS FILTER-ARGS...: one cargo-mutants invocation over the names in DIR/names.txt.
# TARGETS (e.g. "--lib --test=audit") go to the build and the test phase (--cargo-arg); FILTER-ARGS
# (a nextest filterset) to the test phase only.
run() {
  local dir=$1 files=$2 targets=() t; shift 2
  for t in $1; do targets+=(--cargo-arg="$t"); done; shift
  local res=(); while IFS= read -r r; do res+=(-F "$r"); done < <(regex_of < "$dir/names.txt")
  "${mutants[@]}" -p "$crate" "${excludes[@]}" --baseline=skip --timeout "${MUTANTS_TIMEOUT:-300}" --build-timeout 900 \
      --output "$dir" $files "${targets[@]}" "${res[@]}" \
      -E 'delete field' -- "$@" > "$dir/log.txt" 2>&1 || true
  # (-E 'delete field' was meant to drop unlisted delete-field mutants that -F pulls in; it does not:
  # they are still run — seen 2026-12-16 night. Harmless: the tally counts what ran.)
}

# A file is finished when its outcomes cover every listed name: cargo-mutants writes outcomes.json as it
# goes, so the file's existence alone would take an interrupted file for a finished one.
finished() {
  [ -f "$1/mutants.out/outcomes.json" ] && python3 - "$1" <<'PY'
import json, sys
d = sys.argv[1]
names = sum(1 for line in open(f"{d}/names.txt") if line.strip())
done = sum(1 for o in json.load(open(f"{d}/mutants.out/outcomes.json"))["outcomes"]
           if isinstance(o.get("scenario"), dict) and "Mutant" in o["scenario"])
sys.exit(0 if done >= names else 1)
PY
}

# Two checkouts can share one sample (each its own in-place run, one output directory): give each a
# MUTANTS_OUT pointing at the same directory, MUTANTS_FILES = a file listing the source files it takes
# (e.g. the sample's files split in two, or the same list reversed), and MUTANTS_SHARED=1 so that a
# file whose directory exists is skipped (the other checkout started it). Without MUTANTS_SHARED a
# started but unfinished file is re-run (resume after an interruption). Used 2026-12-17 for verify 0/50.
files=$(cut -f1 "$out/sample.tsv" | sort -u)
[ -n "${MUTANTS_FILES:-}" ] && files=$(grep -Fxf <(echo "$files") "$MUTANTS_FILES")
for file in $files; do
  dir=$out/pass1/$(echo "$file" | tr / _)
  finished "$dir" && continue   # resumable: a finished file is kept
  [ "${MUTANTS_SHARED:-}" = 1 ] && [ -d "$dir" ] && continue
  mkdir -p "$dir"
  awk -F'\t' -v f="$file" '$1 == f { print $2 }' "$out/sample.tsv" > "$dir/names.txt"
  unit=$(unit_of "$file")
  if [ "$crate" = verify ]; then
    # Only the lib's test harness is built (the snapshot is the lib test module mutants_snapshot).
    lib=${unit:+"test(/^${unit}::/) | test(/^mutants_snapshot::/)"}
    MUTANTS_MODULE=$unit run "$dir" "-f $file" "--lib" -E "kind(lib) & (${lib:-all()})"
  else
    run "$dir" "-f $file" ""
  fi
  echo "$(date -u +%T) $file: $(cat "$dir"/mutants.out/{caught,missed,timeout,unviable}.txt 2>/dev/null | wc -l) done"
done

# A shared run stops here: pass 2 and the tally once, after every checkout has finished, by the same
# command without MUTANTS_FILES (finished files are kept).
[ -n "${MUTANTS_FILES:-}" ] && { echo "pass 1 of the listed files done"; exit 0; }

# Pass 2: the missed, with the whole suite — only for verify: for model, bounds and fuzz pass 1 already
# ran the crate's whole suite, so pass 2 would repeat it.
[ "$crate" = verify ] || { python3 "$root/scripts/mutants_tally.py" "$out"; exit 0; }
dir=$out/pass2; mkdir -p "$dir"
cat "$out"/pass1/*/mutants.out/missed.txt 2>/dev/null | sed 's/^\(.*\)$/\1/' > "$dir/names.txt" || true
if [ -s "$dir/names.txt" ] && [ ! -f "$dir/mutants.out/outcomes.json" ]; then
  run "$dir" "" ""
fi
python3 "$root/scripts/mutants_tally.py" "$out"
