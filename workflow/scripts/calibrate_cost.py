#!/usr/bin/python3
"""Calibrates and checks the workflow's cost model (workflow/scripts/edbd_cost.py).

  calibrate_cost.py record TABLE NAME=RESULTS=DRYRUN...   the measured jobs of finished runs -> TABLE
  calibrate_cost.py fit TABLE MODEL                 least-relative-error fit of TABLE -> MODEL
  calibrate_cost.py check TABLE MODEL [CONFIG]      every job of TABLE (of CONFIG) within a factor 2
  calibrate_cost.py estimate DRYRUN                 the estimated CPU hours of the jobs a dry run
                                                    (snakemake -n -p) printed, by kind

Each shell job's log ends with its wall and CPU time ('edbd workflow: job wall ...'), its peak
memory is in its benchmark file (the same path under benchmarks/ as the log under logs/), and
the work the model uses is in its printed shell command ('edbd workflow: job work {...}', also
the log's first line). The measured seconds
are the CPU time (user + system): the wall time of a job that has its core to itself."""
import csv
import glob
import json
import os
import re
import sys

import numpy as np
import yaml
from scipy.optimize import nnls

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import edbd_cost

DRY_WORK = re.compile(r"echo 'edbd workflow: job work (\{[^']*\})' > (\S+);")
TIME = re.compile(r"^edbd workflow: job wall ([0-9.]+) s, cpu ([0-9.]+) s user \+ ([0-9.]+) s system$")
FEATURES = sorted({f for fs in (edbd_cost.SECONDS_FEATURES, edbd_cost.MEMORY_FEATURES) for v in fs.values() for f in v})
FACTOR = 2.0  # the model must be this close to every recorded job


def dry_run_work(dry_run):
    """The work line of every job a dry run (snakemake -n -p) printed, by the job's log file."""
    work = {}
    for line in open(dry_run):
        m = DRY_WORK.search(line)
        if m:
            work[m.group(2)] = json.loads(m.group(1))
    return work


def record(table, sources):
    """Each source is NAME=RESULTS=DRYRUN: a finished run's results folder and a forced dry run
    (snakemake -n -p --forceall) of the same config, which gives every job's work as edbd-config
    computes it now."""
    rows = []
    for source in sources:
        name, results, dry_run = source.split("=", 2)
        work = dry_run_work(dry_run)
        for log in sorted(glob.glob(f"{results}/logs/**/*.log", recursive=True)):
            lines = open(log).read().splitlines()
            time = TIME.match(lines[-1]) if lines else None
            x = dict(work.get(os.path.normpath(log), {}))
            if not (time and x):
                continue  # a script job, a failed job, or one the dry run does not know
            job = os.path.relpath(log, f"{results}/logs")
            bench = f"{results}/benchmarks/{job[:-4]}.tsv"
            rss = float(list(csv.DictReader(open(bench), delimiter="\t"))[-1]["max_rss"]) if os.path.exists(bench) else ""
            rows.append(
                {"config": name, "job": job, "key": x.pop("key"), **{f: x.get(f, 0) for f in FEATURES},
                 "cpu_s": round(float(time.group(2)) + float(time.group(3)), 3), "wall_s": float(time.group(1)),
                 "max_rss_mb": rss}
            )
    with open(table, "w", newline="") as f:
        fields = ["config", "job", "key", *FEATURES, "cpu_s", "wall_s", "max_rss_mb"]
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"calibrate_cost: {len(rows)} jobs recorded in {table}")


def read(table):
    rows = list(csv.DictReader(open(table)))
    for r in rows:
        for f in FEATURES + ["cpu_s"]:
            r[f] = float(r[f])
        r["max_rss_mb"] = float(r["max_rss_mb"]) if r["max_rss_mb"] else None
    return rows


def fit_linear(rows, names, target, previous):
    """Non-negative coefficients of constant + sum c_k x_k minimising the squared relative error.
    A feature that is zero in every recorded job cannot be fitted: it keeps its coefficient of
    `previous` (the model's entry before the fit, where such a coefficient was set by hand)."""
    rows = [r for r in rows if r[target]]
    fitted = [n for n in names if any(r[n] for r in rows)]
    a = np.array([[1.0] + [r[n] for n in fitted] for r in rows])
    y = np.array([r[target] for r in rows])
    scale = a.max(axis=0)
    c, _ = nnls(a / scale / y[:, None], np.ones(len(y)))
    c = dict(zip(["constant", *fitted], c / scale))
    return {n: float(f"{c[n]:.4g}") if n in c else previous.get(n, 0.0) for n in ["constant", *names]}


def fit(table, model_path):
    rows = read(table)
    model = edbd_cost.load(model_path)
    jobs = {}
    # Every kind of job recorded (theory:<curve> on its own), and each stage over all its jobs (the
    # fallback of a curve not recorded).
    for key in sorted({r["key"] for r in rows} | {r["key"].split(":")[0] for r in rows}):
        stage = key.split(":")[0]
        group = [r for r in rows if r["key"] == key or (key == stage and r["key"].startswith(f"{stage}:"))]
        before = model["jobs"].get(key, {})
        jobs[key] = {
            "seconds": fit_linear(group, edbd_cost.SECONDS_FEATURES[stage], "cpu_s", before.get("seconds", {})),
            "mem_mb": fit_linear(group, edbd_cost.MEMORY_FEATURES[stage], "max_rss_mb", before.get("mem_mb", {})),
            "calibrated_on": len(group),
        }
    model["jobs"] = jobs
    header = "".join(l for l in open(model_path) if l.startswith("#"))
    with open(model_path, "w") as f:
        f.write(header)
        yaml.safe_dump(model, f, sort_keys=False)
    print(f"calibrate_cost: {len(jobs)} job kinds fitted on {len(rows)} jobs -> {model_path}")


def check(table, model_path, config=None):
    model = edbd_cost.load(model_path)
    rows = [r for r in read(table) if config in (None, r["config"])]
    if not rows:
        sys.exit(f"calibrate_cost: no recorded jobs of config {config} in {table}")
    bad, worst = [], (1.0, None)
    for r in rows:
        seconds, _ = edbd_cost.estimate(model, r["key"], r)
        ratio = seconds / r["cpu_s"] if r["cpu_s"] > 0 else float("inf")
        spread = max(ratio, 1 / ratio)
        if spread > worst[0]:
            worst = (spread, r)
        if spread > FACTOR:
            bad.append(f"{r['config']} {r['job']}: estimate {seconds:.3g} s, measured {r['cpu_s']:.3g} s")
    for line in bad:
        print(f"calibrate_cost: off by more than a factor {FACTOR}: {line}", file=sys.stderr)
    total = sum(r["cpu_s"] for r in rows)
    estimated = sum(edbd_cost.estimate(model, r["key"], r)[0] for r in rows)
    print(f"calibrate_cost: {len(rows) - len(bad)} of {len(rows)} jobs within a factor {FACTOR} "
          f"(worst {worst[0]:.2f}: {worst[1]['job'] if worst[1] else '-'}); "
          f"measured {total:.0f} CPU s in all, estimated {estimated:.0f} s")
    sys.exit(1 if bad else 0)


def estimate(dry_run):
    """Sums the estimates of the job work lines in a dry run's printed shell commands."""
    total = {}
    for line in open(dry_run):
        i = line.find("edbd workflow: job work {")
        if i >= 0:
            x = json.loads(line[i + len("edbd workflow: job work "):line.index("}", i) + 1])
            n, s = total.get(x["key"], (0, 0.0))
            total[x["key"]] = (n + 1, s + x["estimate_s"])
    for key, (n, s) in sorted(total.items()):
        print(f"{key}: {n} jobs, {s / 3600:.3g} CPU hours")
    print(f"all: {sum(n for n, _ in total.values())} jobs, {sum(s for _, s in total.values()) / 3600:.3g} CPU hours")


if __name__ == "__main__":
    command, args = sys.argv[1], sys.argv[2:]
    commands = {"record": lambda: record(args[0], args[1:]), "fit": lambda: fit(*args), "check": lambda: check(*args),
                "estimate": lambda: estimate(*args)}
    commands[command]()
