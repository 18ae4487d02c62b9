"""The workflow's cost model: the one-core seconds and the memory of each job, linear in the work
edbd-config reports for its point (src/pipeline/plan.hpp StageWork: N, the compression's
contact-value integral, collisions and redraws, the particle steps and pair-force steps of time-stepping Brownian dynamics,
frames times N, structure frames), with coefficients calibrated on measured job logs
(workflow/cost_model.yaml, written by workflow/scripts/calibrate_cost.py).

The seconds are those of a job that has its core to itself: the CPU time (user + system) its log
records. A job's `runtime` resource is the estimate times the model's margin, at least
min_runtime_min (times the attempt, so a retry gets more), its `mem_mb` the memory estimate times
the margin, at least min_mem_mb."""
import math

import yaml

# The rules the model covers and the work each one's time and memory grow with (the names of
# features() below); every rule also has a constant term.
SECONDS_FEATURES = {
    "init": ["particles", "compression"],
    "equilibrate": ["events", "particle_steps", "pair_steps"],
    "produce": ["events", "particle_steps", "pair_steps", "frame_particles"],
    "analyse": ["frame_particles", "structure"],
    "theory": [],
}
MEMORY_FEATURES = {
    "init": ["particles"],
    "equilibrate": ["particles"],
    "produce": ["particles"],
    "analyse": ["frame_particles"],
    "theory": [],
}


def features(stage, work, ensemble=1, fraction=1.0):
    """The work of one job of a stage: `work` is edbd-config's for its point (or state), `ensemble`
    the number of trajectories an analysis reads, `fraction` the part of the production run a
    segment does."""
    if stage == "init":
        return {"particles": work["init_particles"], "compression": work["init_compression"]}
    if stage == "equilibrate":
        return {"particles": work["init_particles"], "events": work["equilibrate_events"],
                "particle_steps": work["equilibrate_particle_steps"], "pair_steps": work["equilibrate_pair_steps"]}
    if stage == "produce":
        return {
            "particles": work["init_particles"],
            "events": fraction * work["produce_events"],
            "particle_steps": fraction * work["produce_particle_steps"],
            "pair_steps": fraction * work["produce_pair_steps"],
            "frame_particles": fraction * work["produce_frame_particles"],
        }
    if stage == "analyse":
        return {
            "frame_particles": ensemble * work["analyse_frame_particles"],
            "structure": ensemble * work["analyse_structure"],
        }
    if stage == "theory":
        return {}
    raise ValueError(f"no cost model for stage {stage}")


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def linear(coefficients, x):
    return coefficients["constant"] + sum(coefficients[k] * x[k] for k in coefficients if k != "constant")


def estimate(model, key, x):
    """(one-core seconds, MB) of a job; `key` is the stage, or "theory:<curve>" (a curve calibrated
    on its own, else the stage's)."""
    entry = model["jobs"].get(key) or model["jobs"][key.split(":")[0]]
    return linear(entry["seconds"], x), linear(entry["mem_mb"], x)


def resources(model, key, x, attempt=1):
    """The job's `runtime` (minutes) and `mem_mb`: the estimate times the margin, at least the
    model's least time and memory; a retry (attempt 2, 3, ...) gets that many times the time."""
    seconds, mb = estimate(model, key, x)
    margin = model["margin"]
    return (
        attempt * max(model["min_runtime_min"], math.ceil(margin * seconds / 60.0)),
        max(model["min_mem_mb"], math.ceil(margin * mb)),
    )
