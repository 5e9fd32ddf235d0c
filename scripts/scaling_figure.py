#!/usr/bin/env python3
"""Throughput against shards (docs/figures/scaling.svg) from target/scaling/scaling.csv.

   scripts/scaling_figure.py [CSV] [SVG]

Points: the measured campaign throughput, every round (small) and the median (large). Line: the model of
docs/scaling.md, N · r · S / (S + r · N · T_merge), with r the median one-shard rate and T_merge the median
merge time, drawn to 64 shards on a log-log scale (the measured points are at 1 and 2 on this machine).
"""
import csv
import math
import statistics
import sys

src = sys.argv[1] if len(sys.argv) > 1 else "target/scaling/scaling.csv"
dst = sys.argv[2] if len(sys.argv) > 2 else "docs/figures/scaling.svg"
rows = list(csv.DictReader(open(src)))
by_n = {}
for r in rows:
    by_n.setdefault(int(r["shards"]), []).append(float(r["samples_per_s"]))
merge = statistics.median(float(r["merge_s"]) for r in rows)
rate = statistics.median(by_n[1])
samples = 1_000_000


def model(n):
    return n * rate * samples / (samples + rate * n * merge)


W, H, L, R, T, B = 640, 420, 80, 30, 40, 60
nmax, ymin = 64, 10 ** math.floor(math.log10(min(min(v) for v in by_n.values())))
ymax = 10 ** math.ceil(math.log10(model(nmax) * 1.5))


def px(n):
    return L + (W - L - R) * math.log(n) / math.log(nmax)


def py(y):
    return H - B - (H - T - B) * math.log(y / ymin) / math.log(ymax / ymin)


out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<text x="{W / 2}" y="20" text-anchor="middle" font-size="14">fuzz campaign throughput against shards '
       f'(1 M samples of (6.40), one thread per shard)</text>']
for n in [1, 2, 4, 8, 16, 32, 64]:
    out.append(f'<line x1="{px(n):.1f}" y1="{T}" x2="{px(n):.1f}" y2="{H - B}" stroke="#ddd"/>')
    out.append(f'<text x="{px(n):.1f}" y="{H - B + 16}" text-anchor="middle">{n}</text>')
e = int(math.log10(ymin))
while 10 ** e <= ymax:
    y = 10 ** e
    out.append(f'<line x1="{L}" y1="{py(y):.1f}" x2="{W - R}" y2="{py(y):.1f}" stroke="#ddd"/>')
    out.append(f'<text x="{L - 6}" y="{py(y) + 4:.1f}" text-anchor="end">1e{e}</text>')
    e += 1
out.append(f'<text x="{W / 2}" y="{H - 20}" text-anchor="middle">shards N (one core each)</text>')
out.append(f'<text x="18" y="{H / 2}" text-anchor="middle" transform="rotate(-90 18 {H / 2})">samples/s</text>')
pts = " ".join(f"{px(n):.1f},{py(model(n)):.1f}" for n in [1 + i * 63 / 200 for i in range(201)])
out.append(f'<polyline points="{pts}" fill="none" stroke="#1f77b4" stroke-dasharray="6 4"/>')
lin = " ".join(f"{px(n):.1f},{py(n * rate):.1f}" for n in [1, nmax])
out.append(f'<polyline points="{lin}" fill="none" stroke="#999" stroke-dasharray="2 3"/>')
for n, v in sorted(by_n.items()):
    for y in v:
        out.append(f'<circle cx="{px(n):.1f}" cy="{py(y):.1f}" r="2.5" fill="#d62728" opacity="0.6"/>')
    out.append(f'<circle cx="{px(n):.1f}" cy="{py(statistics.median(v)):.1f}" r="5" fill="#d62728"/>')
lx, ly = L + 12, T + 14
out += [f'<circle cx="{lx}" cy="{ly}" r="5" fill="#d62728"/>',
        f'<text x="{lx + 10}" y="{ly + 4}">measured here (median; small: each round)</text>',
        f'<line x1="{lx - 6}" y1="{ly + 18}" x2="{lx + 6}" y2="{ly + 18}" stroke="#1f77b4" stroke-dasharray="6 4"/>',
        f'<text x="{lx + 10}" y="{ly + 22}">model N·r·S/(S + r·N·T_merge), r = {rate:,.0f}/s, T_merge = {merge:.3f} s</text>',
        f'<line x1="{lx - 6}" y1="{ly + 36}" x2="{lx + 6}" y2="{ly + 36}" stroke="#999" stroke-dasharray="2 3"/>',
        f'<text x="{lx + 10}" y="{ly + 40}">linear N·r</text>', '</svg>']
open(dst, "w").write("\n".join(out) + "\n")
print(f"wrote {dst}: r = {rate:.0f}/s, T_merge = {merge:.3f} s, medians "
      + ", ".join(f"N={n}: {statistics.median(v):.0f}/s" for n, v in sorted(by_n.items())))
