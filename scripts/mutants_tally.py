#!/usr/bin/env python3
"""Tallies one scripts/mutants.sh sample: pass 1 (module tests) corrected by pass 2 (whole suite).

Prints caught / timeout / missed / unviable, the score (caught + timeout) / viable with its 95 % Wilson
interval, the per-mutant wall time (median build + test of the viable pass-1 mutants), and the missed
names. Usage: scripts/mutants_tally.py OUT_DIR [--markdown]
"""
import glob, json, math, statistics, sys

def outcomes(path):
    data = json.load(open(path))
    for o in data["outcomes"]:
        sc = o["scenario"]
        if not isinstance(sc, dict) or "Mutant" not in sc:
            continue
        m = sc["Mutant"]
        name = m.get("name") or m.get("description")
        dur = {p["phase"]: p["duration"] for p in o.get("phase_results", [])}
        yield name, o["summary"], dur

def wilson(k, n, z=1.96):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (c - h, c + h)

def main():
    out = sys.argv[1]
    first = {}
    times, builds = [], []
    for f in sorted(glob.glob(f"{out}/pass1/*/mutants.out/outcomes.json")):
        for name, summary, dur in outcomes(f):
            first[name] = summary
            if summary != "Unviable":
                times.append(dur.get("Build", 0) + dur.get("Test", 0))
                builds.append(dur.get("Build", 0))
    second = {}
    p2 = f"{out}/pass2/mutants.out/outcomes.json"
    try:
        second = {n: s for n, s, _ in outcomes(p2)}
    except FileNotFoundError:
        pass
    final = {}
    for name, s in first.items():
        if s == "MissedMutant" and name in second:
            s = second[name]
        final[name] = s
    count = lambda s: sum(1 for v in final.values() if v == s)
    caught, timeout, missed, unviable = (count(s) for s in ("CaughtMutant", "Timeout", "MissedMutant", "Unviable"))
    other = len(final) - caught - timeout - missed - unviable
    viable = caught + timeout + missed
    lo, hi = wilson(caught + timeout, viable)
    score = (caught + timeout) / viable if viable else float("nan")
    unchecked = [n for n, s in first.items() if s == "MissedMutant" and n not in second]
    print(f"{out}: mutants {len(final)}, viable {viable}, caught {caught}, timeout {timeout}, missed {missed}, "
          f"unviable {unviable}, other {other}; score {100*score:.1f} %, 95 % Wilson [{100*lo:.1f}, {100*hi:.1f}] %")
    if times:
        print(f"  per viable mutant (pass 1, wall, niced on a shared machine): median {statistics.median(times):.1f} s "
              f"(build {statistics.median(builds):.1f} s), n = {len(times)}, min {min(times):.1f}, max {max(times):.1f}")
    if unchecked:
        print(f"  {len(unchecked)} pass-1 survivors not yet re-run with the whole suite (pass 2)")
    for n, s in sorted(final.items()):
        if s == "MissedMutant":
            print(f"  missed: {n}")
        elif s not in ("CaughtMutant", "Timeout", "Unviable"):
            print(f"  {s}: {n}")

main()
