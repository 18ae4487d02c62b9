#!/usr/bin/python3
"""Side-by-side benchmark of two edbd-bench binaries on a noisy machine.

Runs the baseline and the candidate alternately (order swapped every repeat), the same cases and
arguments, and prints every key=value line it got plus, per case and per speed figure, the
median of the per-repeat ratios candidate/baseline with their range. Ratios from one run are
the only figures worth reporting on a shared machine.

usage: bench/compare.py [--repeats N] BASELINE CANDIDATE [--] [edbd-bench arguments ...]
(--repeats must come first: everything after the two binaries goes to edbd-bench)
"""
import argparse
import statistics
import subprocess
import sys

# Figures compared, and whether larger is better.
FIGURES = {
    "collisions_per_s": True,
    "ns_per_collision": False,
    "wall_s": False,
    "cpu_s": False,
    "wall_s_smooth_translational_only": False,
    "random_floor_s": False,
    "ns_per_normal_triple": False,
    "frames_per_s": True,
    "bytes_per_particle": False,
    "rss_bytes_per_particle": False,
}


def run(binary, args):
    out = subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout
    lines = {}
    for line in out.splitlines():
        fields = dict(f.split("=", 1) for f in line.split() if "=" in f)
        if "case" in fields:
            lines[fields["case"]] = fields
            print(f"[{binary}] {line}", flush=True)
    return lines


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("baseline")
    p.add_argument("candidate")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("bench_args", nargs=argparse.REMAINDER)
    a = p.parse_args()
    args = [x for x in a.bench_args if x != "--"]
    ratios = {}  # (case, figure) -> [candidate/baseline per repeat]
    for r in range(a.repeats):
        order = [a.baseline, a.candidate] if r % 2 == 0 else [a.candidate, a.baseline]
        got = {b: run(b, args) for b in order}
        for case, base in got[a.baseline].items():
            cand = got[a.candidate].get(case)
            if cand is None:
                continue
            for fig in FIGURES:
                if fig in base and fig in cand and float(base[fig]) > 0:
                    ratios.setdefault((case, fig), []).append(float(cand[fig]) / float(base[fig]))
    print(f"\ncandidate / baseline, median of {a.repeats} interleaved repeats [min, max]:")
    for (case, fig), rs in sorted(ratios.items()):
        better = "higher is better" if FIGURES[fig] else "lower is better"
        print(f"case={case} figure={fig} ratio={statistics.median(rs):.3f} "
              f"min={min(rs):.3f} max={max(rs):.3f} repeats={len(rs)} ({better})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
