#!/usr/bin/env python3
"""Confirms kills of mutation survivors by applying each mutant by hand (docs/mutants.md).

    scripts/mutant_by_hand.py CASES.tsv        (from the repository root)

Each line of CASES.tsv: FILE<TAB>LINE<TAB>OLD<TAB>NEW<TAB>CARGO-TEST-ARGS, e.g.
    model/src/so3.rs	84	theta * theta / 6.0	theta + theta / 6.0	-p model --lib -- log_inverts
For each line: replace the first OLD on that LINE by NEW (the same change cargo-mutants made), run
`cargo test CARGO-TEST-ARGS`, print KILLED (a test failed), SURVIVES (all passed) or DOES-NOT-COMPILE (any rustc error),
and restore the file whatever happened. Lines starting with # are skipped. A kill counts only as KILLED.
"""
import os, subprocess, sys

def main():
    for raw in open(sys.argv[1]):
        if not raw.strip() or raw.startswith("#"):
            continue
        f, line, old, new, args = raw.rstrip("\n").split("\t")
        src = open(f).read()
        lines = src.split("\n")
        i = int(line) - 1
        if old not in lines[i]:
            print(f"{f}:{line}: NOT FOUND {old!r}", flush=True)
            continue
        lines[i] = lines[i].replace(old, new, 1)
        open(f, "w").write("\n".join(lines))
        try:
            r = subprocess.run(f"cargo test {args}", shell=True, capture_output=True, text=True)
            out = r.stdout + r.stderr
            verdict = "KILLED" if r.returncode != 0 else "SURVIVES"
            if "error[E" in out or "could not compile" in out:  # a syntax error has no code
                verdict = "DOES-NOT-COMPILE"
            failed = [l for l in out.split("\n") if l.startswith("test ") and "FAILED" in l]
            print(f"{f}:{line}: {old!r} -> {new!r}: {verdict} {failed[:3]}", flush=True)
        finally:
            open(f, "w").write(src)

if __name__ == "__main__":
    main()
