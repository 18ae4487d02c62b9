# The simulation chain: init -> equilibrate (shared per state and seed) -> produce (optionally in
# checkpointed segments) -> analyse (ensemble of one point). Every rule runs one edbd program,
# which is an input (a rebuilt program reruns what it made); its progress lines and errors go to
# the job's log (`logged`: a failure also prints the program's one-line error), its wall time and
# memory to the job's benchmark file.

rule init:
    input:
        prog=program("init"),
    output:
        f"{RESULTS}/states/{{state}}/seed-{{seed}}/init.h5",
    params:
        work=job_work("init"),
        sets=state_sets("init"),
    log:
        f"{RESULTS}/logs/states/{{state}}/seed-{{seed}}/init.log",
    benchmark:
        f"{RESULTS}/benchmarks/states/{{state}}/seed-{{seed}}/init.tsv",
    resources:
        runtime=cost_runtime("init"),
        mem_mb=cost_mem_mb("init"),
    shell:
        logged("{input.prog} {params.sets} --seed {wildcards.seed} --output {output}")


rule equilibrate:
    input:
        prog=program("equilibrate"),
        state=rules.init.output,
    output:
        f"{RESULTS}/states/{{state}}/seed-{{seed}}/equilibrated.h5",
    params:
        work=job_work("equilibrate"),
        sets=state_sets("equilibrate"),
    log:
        f"{RESULTS}/logs/states/{{state}}/seed-{{seed}}/equilibrate.log",
    benchmark:
        f"{RESULTS}/benchmarks/states/{{state}}/seed-{{seed}}/equilibrate.tsv",
    resources:
        runtime=cost_runtime("equilibrate"),
        mem_mb=cost_mem_mb("equilibrate"),
    shell:
        logged("{input.prog} {params.sets} --seed {wildcards.seed} --input {input.state} --output {output}")


# Segment k < SEGMENTS of a production run: runs to k/SEGMENTS of the duration, leaves the
# checkpoint and partial trajectory for segment k + 1 and marks itself done.
rule produce_segment:
    input:
        prog=program("produce"),
        start=start_state,
        previous=lambda wc: previous_segment(wc, int(wc.k)),
    output:
        touch(f"{RESULTS}/{{study}}/{{point}}/seed-{{seed}}/segment-{{k}}.done"),
    wildcard_constraints:
        k="[0-9]+",
    params:
        work=job_work("produce"),
        sets=stage_sets("produce"),
        trajectory=lambda wc: f"{RESULTS}/{wc.study}/{wc.point}/seed-{wc.seed}/trajectory.h5md",
        # A retry (--restart-times) of segment 1 continues its own checkpoint; later segments
        # must continue the one before.
        resume=lambda wc: "--resume" if int(wc.k) > 1 else "--restart",
        stop=lambda wc: repr(production_duration(wc) * int(wc.k) / SEGMENTS),
    log:
        f"{RESULTS}/logs/{{study}}/{{point}}/seed-{{seed}}/produce-{{k}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{study}}/{{point}}/seed-{{seed}}/produce-{{k}}.tsv",
    resources:
        runtime=cost_runtime("produce"),
        mem_mb=cost_mem_mb("produce"),
    shell:
        logged("{input.prog} {params.sets} --seed {wildcards.seed} --input {input.start} "
        "--output {params.trajectory} {params.resume} --stop-after {params.stop}")


rule produce:
    input:
        prog=program("produce"),
        start=start_state,
        previous=lambda wc: previous_segment(wc, SEGMENTS),
    output:
        f"{RESULTS}/{{study}}/{{point}}/seed-{{seed}}/trajectory.h5md",
    params:
        work=job_work("produce"),
        sets=stage_sets("produce"),
        resume="--resume" if SEGMENTS > 1 else "--restart",
    log:
        f"{RESULTS}/logs/{{study}}/{{point}}/seed-{{seed}}/produce-{SEGMENTS}.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{study}}/{{point}}/seed-{{seed}}/produce-{SEGMENTS}.tsv",
    resources:
        runtime=cost_runtime("produce"),
        mem_mb=cost_mem_mb("produce"),
    shell:
        logged("{input.prog} {params.sets} --seed {wildcards.seed} --input {input.start} "
        "--output {output} {params.resume}")


rule analyse:
    input:
        prog=program("analyse"),
        trajectories=lambda wc: trajectories(wc.study, wc.point),
    output:
        h5=f"{RESULTS}/{{study}}/{{point}}/analysis.h5",
        tables=multiext(f"{RESULTS}/{{study}}/{{point}}/analysis", *[f".{t}.csv" for t in ANALYSIS_TABLES]),
    params:
        work=job_work("analyse"),
        sets=stage_sets("analyse"),
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/{{study}}/{{point}}/analyse.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{study}}/{{point}}/analyse.tsv",
    resources:
        runtime=cost_runtime("analyse"),
        mem_mb=cost_mem_mb("analyse"),
    shell:
        logged("{input.prog} {params.sets} --seed {params.seed} --input {input.trajectories} "
        "--output {output.h5}")


# Theory curves from the C++ theory library: per point (at its parameters) and global.
POINT_THEORY = f"{RESULTS}/{{study}}/{{point}}/theory/{{curve}}.csv"
POINT_THEORY_LOG = f"{RESULTS}/logs/{{study}}/{{point}}/theory-{{curve}}.log"
POINT_THEORY_BENCHMARK = f"{RESULTS}/benchmarks/{{study}}/{{point}}/theory-{{curve}}.tsv"
POINT_THEORY_SHELL = logged("{input.prog} --curve {wildcards.curve} {params.sets} {params.states} --output {output}")


rule theory_point:
    input:
        prog=program("theory"),
    output:
        POINT_THEORY,
    params:
        work=job_work("theory"),
        sets=stage_sets("theory"),
        states="",
    log:
        POINT_THEORY_LOG,
    benchmark:
        POINT_THEORY_BENCHMARK,
    resources:
        runtime=cost_runtime("theory"),
        mem_mb=cost_mem_mb("theory"),
    shell:
        POINT_THEORY_SHELL


# The cooling curve starts from the mean T_tr and T_rot of the point's start states. A rule of its
# own: it follows the equilibration, so it must stay out of the cluster profile's "setup" group
# of theory_point and init (a group both before and after a job outside it can never run).
ruleorder: theory_cooling > theory_point


rule theory_cooling:
    input:
        prog=program("theory"),
        states=lambda wc: equilibrated_states(wc.study, wc.point),
    output:
        POINT_THEORY,
    wildcard_constraints:
        curve="cooling",
    params:
        work=job_work("theory"),
        sets=stage_sets("theory"),
        states=lambda wc, input: " ".join(["--input", *input.states]),
    log:
        POINT_THEORY_LOG,
    benchmark:
        POINT_THEORY_BENCHMARK,
    resources:
        runtime=cost_runtime("theory"),
        mem_mb=cost_mem_mb("theory"),
    shell:
        POINT_THEORY_SHELL


rule theory_global:
    input:
        prog=program("theory"),
    output:
        f"{RESULTS}/theory/{{curve}}.csv",
    params:
        work=job_work("theory"),
    log:
        f"{RESULTS}/logs/theory/{{curve}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/theory/{{curve}}.tsv",
    resources:
        runtime=cost_runtime("theory"),
        mem_mb=cost_mem_mb("theory"),
    shell:
        logged("{input.prog} --curve {wildcards.curve} --output {output}")


rule summarise:
    input:
        code=SCRIPT_CODE,
        analyses=lambda wc: [f"{p['dir']}/analysis.h5" for p in STUDIES[wc.study]["points"].values()],
    output:
        f"{RESULTS}/{{study}}/summary.csv",
    params:
        study=lambda wc: study_metadata(wc.study),
    log:
        f"{RESULTS}/logs/{{study}}/summarise.log",
    benchmark:
        f"{RESULTS}/benchmarks/{{study}}/summarise.tsv",
    shadow:
        "minimal"
    script:
        "../scripts/summarise.py"
