"""Shared helpers of the figure, summary and validation scripts: the job's declared inputs and
log, reading the workflow's results, theory curves and reference data, and writing a figure as
PNG + PDF with its caption file.

The scripts run under Snakemake's `script:` directive (Snakemake's own Python, Debian's
/usr/bin/python3 with numpy, h5py, matplotlib, yaml) in a minimal shadow directory that holds only
the job's declared inputs. They only read what the edbd programs wrote: analysis results
(analysis.h5 and its CSV tables), theory curves (edbd-theory CSV), equilibrated state files and the
reference folder, and every path goes through `Inputs`, which raises for a file the rule did not
declare (so a missing declaration fails in every run, whatever the job order). No physics formula
is re-implemented here.
"""
import contextlib
import math
import os
import sys
import traceback
from dataclasses import dataclass, field

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

PROJECT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(PROJECT, "analysis"))
import edbd_reference  # noqa: E402


class UndeclaredInput(RuntimeError):
    """A script asked for a file its rule does not list among its inputs."""


class Inputs:
    """The declared inputs of one script job (snakemake.input): every file a script reads is
    looked up here, and an undeclared one raises `undeclared input <file> in <rule>`."""

    def __init__(self, smk):
        self.rule = smk.rule
        self.input = smk.input
        self.files = {os.path.normpath(str(f)) for f in smk.input}

    def __call__(self, *parts):
        """The path joined from parts, if the rule declares it."""
        path = os.path.normpath(os.path.join(*map(str, parts)))
        if path not in self.files:
            raise UndeclaredInput(f"undeclared input {path} in {self.rule}")
        return path

    def group(self, name):
        """The files of a named input group (empty if the rule has none of that name)."""
        return [str(f) for f in getattr(self.input, name, [])]

    def named(self, group, filename):
        """The file of a named input group with this file name."""
        found = [f for f in self.group(group) if os.path.basename(f) == filename]
        if not found:
            raise UndeclaredInput(f"undeclared input {group}/{filename} in {self.rule}")
        return found[0]


@contextlib.contextmanager
def logged(smk):
    """Runs a script job with its messages (stdout, stderr, warnings) in its log, snakemake.log[0].
    A failure writes the traceback to the log and one line `<rule>: error: <what>` to the log and
    to the terminal, and ends the job with exit status 1."""
    terminal = sys.stderr
    with open(smk.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        try:
            yield
        except BaseException as error:  # noqa: B902 (every failure, also sys.exit with a message)
            if isinstance(error, SystemExit) and error.code in (None, 0):
                raise
            what = error.code if isinstance(error, SystemExit) else f"{type(error).__name__}: {error}"
            if not isinstance(error, (SystemExit, UndeclaredInput)):
                traceback.print_exc(file=log)
            line = f"{smk.rule}: error: {' '.join(str(what).split())} (log: {smk.log[0]})"
            print(line, file=log)
            print(line, file=terminal)
            log.flush()
            sys.exit(1)


def read_csv(path):
    """A CSV table with a header row as a dict of numpy columns."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    data = np.atleast_1d(data)
    return {name: np.asarray(data[name]) for name in data.dtype.names}


@dataclass
class Point:
    """One state point of a study: its folder, its edbd parameters and the effective config."""

    study: str
    name: str
    dir: str
    values: dict
    parameters: dict
    ensemble: int
    state: str = ""
    seeds: tuple = ()
    states_dir: str = "results/states"
    inputs: Inputs = field(default=None, repr=False)
    _config: dict = field(default=None, repr=False)
    _scalars: dict = field(default=None, repr=False)

    @property
    def config(self):
        """The full effective edbd config of the analysis (defaults included), from its provenance."""
        if self._config is None:
            with h5py.File(self.file("analysis.h5"), "r") as f:
                text = f["provenance/config_yaml"][()]
            self._config = yaml.safe_load(text.decode() if isinstance(text, bytes) else text)
        return self._config

    def param(self, key):
        section, name = key.split(".")
        return self.config[section][name]

    @property
    def sigma(self):
        return 2.0 * float(self.param("system.radius"))

    @property
    def D0(self):
        """Free translational diffusion coefficient of the scheme, kT dt_t / (2m): edbd-analyse's exact
        scalar (Brownian runs), not a ratio of fits (a failed fit would make it NaN)."""
        return self.scalar("D0")[0]

    @property
    def tau_t(self):
        """tau_t = a^2 / D_0 (physics.md sec. 4): edbd-analyse's scalar."""
        return self.scalar("tau_t")[0]

    def file(self, *parts):
        """A file of the point's folder, if the job declares it (Inputs)."""
        return self.inputs(self.dir, *parts)

    def table(self, name):
        return read_csv(self.file(f"analysis.{name}.csv"))

    def theory(self, curve):
        """A theory curve at the point's parameters (edbd-theory --curve)."""
        return read_csv(self.file("theory", f"{curve}.csv"))

    def state_point(self, column):
        """One reference number of the theory library at the point's phi and kT (a column of the
        one-row curve edbd-theory --curve state-point, e.g. Z_carnahan_starling, q6_perfect_fcc)."""
        return float(self.theory("state-point")[column][0])

    def scalar(self, name):
        """(value, error) of a fitted scalar of analysis.h5 (NaN if the analysis has none)."""
        if self._scalars is None:
            self._scalars = {}
            with h5py.File(self.file("analysis.h5"), "r") as f:
                for key, item in f["scalars"].items():
                    self._scalars[key] = (float(item.attrs["value"]), float(item.attrs["error"]))
        return self._scalars.get(name, (math.nan, math.nan))

    def column(self, table, name):
        """(values, error) of a table column: the spread across the ensemble (_se) when there are
        several systems, else the single system's own error estimate (_err, if any)."""
        values = table[name]
        se = table.get(name + "_se")
        if se is not None and self.ensemble > 1:
            return values, se
        err = table.get(name + "_err")
        return values, err

    def equilibrated_states(self):
        return [self.inputs(self.states_dir, self.state, f"seed-{s}", "equilibrated.h5") for s in self.seeds]

    def label(self):
        return ", ".join(f"{SYMBOLS.get(k, k.split('.')[-1])} = {format_number(v)}" for k, v in self.values.items())


def study_points(studies, inputs):
    """The Points of each study from the workflow's study metadata (rules/common.smk study_metadata);
    they read only the job's declared inputs."""
    return {
        study: [
            Point(study, p["name"], p["dir"], p["values"], p["parameters"], meta["ensemble"], p["state"],
                  tuple(meta["seeds"]), meta["states_dir"], inputs)
            for p in meta["points"]
        ]
        for study, meta in studies.items()
    }


SYMBOLS = {
    "system.packing_fraction": r"$\phi$",
    "system.radius": r"$a$",
    "dynamics.friction": r"$\mu$",
    "dynamics.impulse_angle": r"$g'$",
    "dynamics.dt_t": r"$\Delta t_t$",
    "dynamics.dt_r": r"$\Delta t_r$",
    "produce.duration": r"$t_{run}$",
}


def format_number(v):
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


class Figure:
    """The snakemake context of one figure script: its studies, reference data and outputs."""

    def __init__(self, smk):
        self.smk = smk
        self.name = smk.params.figure
        self.inputs = Inputs(smk)
        self.studies = study_points(smk.params.studies, self.inputs)
        self.reference = edbd_reference.load_reference(self.inputs.group("reference"), declared=self.inputs)
        self.sources = []  # caption lines: the source of every reference or theory curve drawn
        self.drawn = set()  # keys of the reference sources whose curves were drawn

    def points(self, study, **select):
        """The points of a study, optionally only those whose values match, e.g. packing_fraction=[0.45]."""
        out = []
        for p in self.studies.get(study, []):
            ok = True
            for key, allowed in select.items():
                value = p.parameters.get(key.replace("__", "."))
                if value is None or not any(math.isclose(float(value), float(a), rel_tol=1e-9) for a in allowed):
                    ok = False
            if ok:
                out.append(p)
        return out

    def points_along(self, study, key):
        """The points of a study sorted by the number `key` (e.g. "system.packing_fraction"), and those numbers."""
        points = sorted(self.points(study), key=lambda p: float(p.param(key)))
        return points, np.array([float(p.param(key)) for p in points])

    def lange_points(self):
        """Lange's standard system: the smooth series at phi = 0.45 and 0.494, or its two densest points."""
        points = self.points("smooth_phi_series", system__packing_fraction=[0.45, 0.494])
        if not points:
            points = sorted(self.points("smooth_phi_series"), key=lambda p: p.param("system.packing_fraction"))[-2:]
        return points

    def global_theory(self, curve):
        """A theory curve independent of the points (edbd-theory --curve with the default config)."""
        return read_csv(self.inputs.named("theory", f"{curve}.csv"))

    def cite(self, line):
        if line not in self.sources:
            self.sources.append(line)

    def reference_curves(self, ax, quantity, x_quantity=None, **conditions):
        """Overlays every reference curve of this quantity (with matching conditions) on ax."""
        curves = self.reference.curves(quantity, x_quantity=x_quantity, **conditions)
        for c in curves:
            x, y = np.asarray(c.x, float), np.asarray(c.y, float)
            yerr = None if c.y_err is None else np.asarray(c.y_err, float)
            ax.errorbar(x, y, yerr=yerr, fmt="s", ms=3.5, mfc="none", lw=0.8, label=f"{c.label} ({c.source.short})")
            self.cite(f"{c.label}: {c.source.citation}; {c.how_obtained}")
            self.drawn.add(c.source.key)
        return curves

    def absent(self, keys=("Lange et al. 2009", "Tomilov et al. 2012", "Schuetter et al. 2017")):
        """Caption lines naming the reference sources of which no curve could be drawn."""
        missing = [k for k in keys if k not in self.drawn]
        if not missing:
            return []
        return [f"No matching curve data of {', '.join(missing)} in the reference folder, so none drawn "
                "(analysis/README.md: how to add digitised or author-provided curves)."]

    def versions(self):
        """The edbd versions (git describe) of the analyses behind this figure."""
        found = set()
        for points in self.studies.values():
            for p in points:
                with h5py.File(p.file("analysis.h5"), "r") as f:
                    found.add(str(f["provenance"].attrs["version"]))
        return ", ".join(sorted(found)) or "unknown"

    def save(self, fig, title, description, parameters=None, extra=()):
        """Writes PNG, PDF and the caption file (parameters, ensemble size, sources, versions)."""
        out = self.smk.output
        software = f"edbd {self.versions()} (workflow figure {self.name})"
        fig.savefig(out.png, dpi=150, bbox_inches="tight", metadata={"Software": software})
        fig.savefig(out.pdf, bbox_inches="tight", metadata={"Creator": software})
        plt.close(fig)
        lines = [f"{self.name}: {title}", "", description, "", f"Made with {software}."]
        lines.append("Studies and ensembles:")
        for study, points in self.studies.items():
            if not points:
                continue
            names = ", ".join(p.name for p in points)
            lines.append(f"  {study}: {len(points)} points ({names}), {points[0].ensemble} independent systems each")
        if parameters:
            lines.append("Parameters: " + parameters)
        lines += list(extra)
        lines.append("Sources of the reference and theory curves:")
        lines += [f"  - {s}" for s in self.sources] or ["  - none"]
        with open(out.caption, "w") as f:
            f.write("\n".join(lines) + "\n")


def common_parameters(points, keys):
    """'key = value' for the keys whose value is the same at every point (effective config)."""
    parts = []
    for key in keys:
        values = {format_number(p.param(key)) for p in points}
        if len(values) == 1:
            parts.append(f"{key} = {values.pop()}")
    return "; ".join(parts)


STANDARD_KEYS = [
    "system.n_particles",
    "system.radius",
    "system.mass",
    "system.kT",
    "system.inertia_factor",
    "system.packing_fraction",
    "dynamics.mode",
    "dynamics.rule",
    "dynamics.friction",
    "dynamics.dt_t",
    "dynamics.dt_r",
    "produce.duration",
]


def errorband(ax, x, y, err, **kw):
    line = ax.plot(x, y, **kw)[0]
    if err is not None and np.any(err > 0):
        ax.fill_between(x, y - err, y + err, color=line.get_color(), alpha=0.25, lw=0)
    return line


def grid(nrows, ncols, width=4.2, height=3.3):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows), squeeze=False,
                             constrained_layout=True)
    return fig, axes


def missing(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=9, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])
