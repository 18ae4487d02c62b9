# State points, runs and shared states of the configured studies (no rules here).
#
# A point's edbd parameters are defaults < study parameters < its vary combination or explicit
# point. One edbd-config call checks every point against the programs' parameter registry when
# the DAG is built and says which parameters each stage reads (src/cli/stage_parameters.cpp);
# every job gets exactly those as --set options through `params`, so a changed value reruns
# exactly the jobs that read it. Init and equilibration read the system, init and equilibrate
# sections (and the dynamics when the equilibration uses the production dynamics): points that
# agree there share one equilibrated state per seed under results/states/<state>/, so adding a
# friction value or a production parameter runs only production and analysis for the new branch.
import glob
import hashlib
import itertools
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile

BIN = config["programs"]
# Settings that do not change any result (progress lines, checkpoint intervals) are taken from the
# defaults and reach the programs through one settings file (RUN_SETTINGS), not through params or
# the points' parameters: changing them reruns nothing.
RUN_SETTINGS_KEYS = ("run.progress_interval_s", "run.checkpoint_interval_s")
RESULTS = config.get("results", "results")
REFERENCE = config.get("reference", "analysis/reference")

# The reference folder is validated before anything runs: a malformed file stops the workflow
# with one line naming the file and the field (analysis/reference/SCHEMA.md).
sys.path.insert(0, os.path.join(workflow.basedir, "..", "analysis"))
import edbd_reference

sys.path.insert(0, os.path.join(workflow.basedir, "scripts"))
import edbd_cost


def stop(message):
    """Ends the workflow before any job with one line on the error stream (a raised exception
    would add Snakemake's traceback through these files to it)."""
    print(message, file=sys.stderr, flush=True)
    os._exit(2)


try:
    edbd_reference.load_reference(REFERENCE)
except edbd_reference.ReferenceDataError as error:
    stop(f"edbd workflow: error: reference data: {error}")


# The code every script job runs (declared, so a changed helper reruns the jobs; the job's shadow
# directory holds only declared files) and the reference files the figures read.
SCRIPT_CODE = ["workflow/scripts/edbd_figures.py", "analysis/edbd_reference.py", "analysis/reference/schema.json"]
REFERENCE_FILES = sorted(glob.glob(f"{REFERENCE}/*.yaml") + glob.glob(f"{REFERENCE}/*.csv"))


def program(name):
    return f"{BIN}/edbd-{name}"


def format_value(value):
    """A config value as edbd's --set expects it (YAML notation, infinity as .inf)."""
    if isinstance(value, bool):  # YAML true/false: no edbd parameter takes one (edbd-config says so)
        return str(value).lower()
    if isinstance(value, float):
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    return str(value)


def point_name(values):
    """Folder name of a point: 'friction-0.5', 'packing_fraction-0.45_radius-1.0'."""
    parts = [f"{key.split('.')[-1]}-{format_value(v).replace(' ', '')}" for key, v in values.items()]
    return "_".join(parts) or "base"


def covers(patterns, key):
    """Whether a stage that reads these sections and keys (edbd-config) reads "section.key"."""
    return key in patterns or key.split(".")[0] in patterns


def state_parameters(point):
    """The parameters the init and equilibrate stages of a point read (the shared state's key)."""
    reads = point["stages"]["init"] + point["stages"]["equilibrate"]
    return {k: v for k, v in sorted(point["parameters"].items()) if covers(reads, k)}


def state_name(point):
    sets = state_parameters(point)
    digest = hashlib.sha256(repr(sorted((k, format_value(v)) for k, v in sets.items())).encode()).hexdigest()[:10]
    phi = format_value(point["parameters"].get("system.packing_fraction", "default"))
    return f"phi-{phi}_{digest}"


def plan_points(studies):
    """Checks every point's parameters (defaults < study < point, and the run settings) against the
    programs' parameter registry before any job runs, with one edbd-config call for the whole
    config, and adds what the plan says of each point: the parameters each stage reads and the
    work of each stage (the cost model's inputs). A bad value stops the workflow with one line
    naming the study, the point, the key and the value."""
    points = [p for s in studies.values() for p in s["points"].values()]
    settings = {k: v for k, v in config["defaults"].items() if k in RUN_SETTINGS_KEYS}
    request = [
        {
            "label": p["label"],
            "parameters": {k: format_value(v) for k, v in {**p["parameters"], **settings}.items()},
            "origins": p["origins"],
        }
        for p in points
    ]
    checker = program("config")
    if not os.path.exists(checker):
        stop(f"edbd workflow: error: {checker} not found: build the programs first (bash scripts/build.sh)")
    with tempfile.NamedTemporaryFile("w", suffix=".json", prefix="edbd-points-") as f:
        json.dump(request, f)
        f.flush()
        run = subprocess.run([checker, "--check", f.name], capture_output=True, text=True)
    if run.returncode != 0:
        stop(run.stderr.strip() or f"edbd workflow: error: {checker} failed (exit {run.returncode})")
    for p, planned in zip(points, json.loads(run.stdout)["points"]):
        p["stages"], p["work"] = planned["stages"], planned["work"]
        p["state"] = state_name(p)


def build_studies():
    studies = {}
    for study, spec in config["studies"].items():
        local = [k for k in RUN_SETTINGS_KEYS if k in spec.get("parameters", {})]
        local += [k for p in spec.get("points", []) for k in RUN_SETTINGS_KEYS if k in p]
        if local:
            stop(f"edbd workflow: error: study {study}: {local[0]} belongs in defaults (one run settings file)")
        base = {**config["defaults"], **spec.get("parameters", {})}
        origins = {k: "defaults" for k in config["defaults"]}
        origins.update({k: f"studies.{study}.parameters" for k in spec.get("parameters", {})})
        variations = []
        keys = list(spec.get("vary", {}))
        if keys:
            for combo in itertools.product(*(spec["vary"][k] for k in keys)):
                variations.append(dict(zip(keys, combo)))
        explicit = [dict(p) for p in spec.get("points", [])]
        # Explicit points are named by their first key(s), as few as keep the names unique.
        width = next(
            (w for w in range(1, 1 + max((len(p) for p in explicit), default=0))
             if len({point_name(dict(list(p.items())[:w])) for p in explicit}) == len(explicit)),
            None,
        )
        named = [(point_name(v), v, "vary") for v in variations]
        named += [(point_name(dict(list(p.items())[:width]) if width else p), p, "points") for p in explicit]
        if not named:
            named = [("base", {}, "")]
        points = {}
        for name, values, source in named:
            if name in points:
                stop(f"edbd workflow: error: study {study}: two points are both named {name}")
            parameters = {k: v for k, v in {**base, **values}.items() if k not in RUN_SETTINGS_KEYS}
            points[name] = {
                "name": name,
                "label": f"study {study}, point {name}",
                "values": values,
                "parameters": parameters,
                "origins": {**origins, **{k: f"studies.{study}.{source}" for k in values}},
                "dir": f"{RESULTS}/{study}/{name}",
            }
        studies[study] = {
            "name": study,
            "ensemble": spec.get("ensemble", config["ensemble"]),
            "points": points,
        }
    return studies


STUDIES = build_studies()
plan_points(STUDIES)
STATES = {}
for _study in STUDIES.values():
    for _point in _study["points"].values():
        STATES.setdefault(
            _point["state"], {"parameters": state_parameters(_point), "stages": _point["stages"], "work": _point["work"]}
        )


def seeds(study):
    return [config["seed"] + s for s in range(STUDIES[study]["ensemble"])]


def point(wildcards):
    return STUDIES[wildcards.study]["points"][wildcards.point]


RUN_SETTINGS = f"{RESULTS}/run-settings.yaml"


def write_run_settings():
    settings = {k.split(".")[1]: v for k, v in config["defaults"].items() if k in RUN_SETTINGS_KEYS}
    lines = ["# Written by the workflow from the config's defaults; changing it reruns nothing.", "run:"]
    lines += [f"  {k}: {format_value(v)}" for k, v in sorted(settings.items())] or ["  {}"]
    text = "\n".join(lines) + "\n"
    old = open(RUN_SETTINGS).read() if os.path.exists(RUN_SETTINGS) else None
    if old != text:
        os.makedirs(os.path.dirname(RUN_SETTINGS) or ".", exist_ok=True)
        with open(f"{RUN_SETTINGS}.tmp", "w") as f:
            f.write(text)
        os.replace(f"{RUN_SETTINGS}.tmp", RUN_SETTINGS)


write_run_settings()

def as_sets(parameters, reads=None):
    """The --set options of these parameters (only those the stage reads), the run settings file first."""
    chosen = {k: v for k, v in sorted(parameters.items()) if reads is None or covers(reads, k)}
    sets = " ".join(shlex.quote(f"--set={k}={format_value(v)}") for k, v in chosen.items())
    return f"--config {shlex.quote(RUN_SETTINGS)} {sets}"


def state_sets(stage):
    """The --set options of a shared state's job of this stage (init or equilibrate)."""
    return lambda wildcards: as_sets(STATES[wildcards.state]["parameters"], STATES[wildcards.state]["stages"][stage])


def stage_sets(stage):
    """The --set options of a point's job of this stage: the parameters the stage reads."""
    return lambda wildcards: as_sets(point(wildcards)["parameters"], point(wildcards)["stages"][stage])


def trajectories(study, name):
    return [f"{RESULTS}/{study}/{name}/seed-{s}/trajectory.h5md" for s in seeds(study)]


def equilibrated_states(study, name):
    state = STUDIES[study]["points"][name]["state"]
    return [f"{RESULTS}/states/{state}/seed-{s}/equilibrated.h5" for s in seeds(study)]


ANALYSIS_TABLES = ["dynamics", "energies", "rdf", "structure_factor"]


def analysis_files(study, name):
    d = STUDIES[study]["points"][name]["dir"]
    return [f"{d}/analysis.h5"] + [f"{d}/analysis.{t}.csv" for t in ANALYSIS_TABLES]


def point_theory_files(study, name, curves):
    """The theory curves of a point: edbd-theory at the point's parameters (made by theory_point, the cooling curve by theory_cooling)."""
    return [f"{STUDIES[study]['points'][name]['dir']}/theory/{c}.csv" for c in curves]


def study_metadata(study):
    """What a figure script needs to know of a study: its points, their folders and parameters."""
    s = STUDIES[study]
    return {
        "name": study,
        "ensemble": s["ensemble"],
        "states_dir": f"{RESULTS}/states",
        "seeds": seeds(study),
        "points": [
            {k: p[k] for k in ("name", "values", "parameters", "dir", "state")} for p in s["points"].values()
        ],
    }


SEGMENTS = config["segments"]


def production_duration(wildcards):
    """The point's effective production duration (edbd-config: its value or the default)."""
    return point(wildcards)["work"]["produce_duration"]


def start_state(wildcards):
    return f"{RESULTS}/states/{point(wildcards)['state']}/seed-{wildcards.seed}/equilibrated.h5"


def previous_segment(wildcards, k):
    run = f"{RESULTS}/{wildcards.study}/{wildcards.point}/seed-{wildcards.seed}"
    return [f"{run}/segment-{k - 1}.done"] if k > 1 else []


def figure_studies(fig):
    return [s for s in fig["studies"] + fig.get("optional", []) if s in STUDIES]


def figure_inputs(fig):
    """The files a figure's script may read, by group (edbd_figures.Inputs refuses any other)."""
    groups = dict(
        code=[f"workflow/scripts/{fig['script']}", *SCRIPT_CODE],
        reference=REFERENCE_FILES,
        theory=[f"{RESULTS}/theory/{c}.csv" for c in fig.get("theory", [])],
        analyses=[],
        point_theory=[],
        states=[],
    )
    for study in figure_studies(fig):
        for name in STUDIES[study]["points"]:
            groups["analyses"] += analysis_files(study, name)
            groups["point_theory"] += point_theory_files(study, name, fig.get("point_theory", []))
            if fig.get("states"):
                groups["states"] += equilibrated_states(study, name)
    return groups


def figure_outputs(name):
    return [f"{RESULTS}/figures/{name}.{ext}" for ext in ("png", "pdf", "txt")]


# The cost model: each job's runtime (minutes) and mem_mb from the work of its point
# (workflow/cost_model.yaml, calibrated on measured job logs by workflow/scripts/calibrate_cost.py).
COST_MODEL = edbd_cost.load(os.path.join(workflow.basedir, "cost_model.yaml"))


def job_cost(wildcards, stage):
    """(model key, work) of a job of a stage: init, equilibrate, produce (one segment), analyse, theory."""
    if stage in ("init", "equilibrate"):
        return stage, edbd_cost.features(stage, STATES[wildcards.state]["work"])
    if stage == "theory":
        return f"theory:{wildcards.curve}", {}
    p = point(wildcards)
    return stage, edbd_cost.features(stage, p["work"], ensemble=len(seeds(wildcards.study)), fraction=1.0 / SEGMENTS)


def cost_runtime(stage):
    return lambda wildcards, attempt: edbd_cost.resources(COST_MODEL, *job_cost(wildcards, stage), attempt)[0]


def cost_mem_mb(stage):
    return lambda wildcards: edbd_cost.resources(COST_MODEL, *job_cost(wildcards, stage))[1]


def job_work(stage):
    """The first line of a job's log: the work the cost model uses and its estimate (calibrate_cost.py)."""

    def line(wildcards):
        key, work = job_cost(wildcards, stage)
        seconds, mb = edbd_cost.estimate(COST_MODEL, key, work)
        record = {"key": key, **work, "estimate_s": round(seconds, 3), "estimate_mb": round(mb, 1)}
        return shlex.quote(f"edbd workflow: job work {json.dumps(record)}")

    return line


def logged(command):
    """A job's shell command with both streams in its log, which starts with the job's work and
    cost estimate (params.work) and ends with the job's wall and CPU time (bash's time; the cost
    model is calibrated on these lines). A failure also prints the program's one-line error (the
    line before the time) with the log's name."""
    timing = "TIMEFORMAT='edbd workflow: job wall %3R s, cpu %3U s user + %3S s system'"
    error = 'echo "$(tail -n 2 {log} | head -n 1) (log: {log})" >&2'
    run = f"{{{{ time {command} >> {{log}} 2>&1; }}}} 2>> {{log}}"
    return f"{timing}; echo {{params.work}} > {{log}}; {run} || {{{{ status=$?; {error}; exit $status; }}}}"


wildcard_constraints:
    study="[a-z][a-z0-9_]*",
    point="[^/]+",
    state="[^/]+",
    seed="[0-9]+",
    curve="[a-z-]+",
