"""The cost model's fit (workflow/scripts/calibrate_cost.py fit): on jobs whose CPU time is an
exact linear function of their work it recovers the coefficients, and a coefficient that no
recorded job can fit (its feature is zero in every row, e.g. the hand-set Brownian-dynamics
steps) keeps the model's value instead of becoming zero."""
import csv
import pathlib
import shutil
import subprocess
import tempfile
import unittest

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "workflow/scripts/calibrate_cost.py"
MODEL = ROOT / "workflow/cost_model.yaml"
COLUMNS = ["config", "job", "key", "compression", "events", "frame_particles", "pair_steps",
           "particle_steps", "particles", "structure", "cpu_s", "wall_s", "max_rss_mb"]


def row(key, k, **work):
    r = {c: 0 for c in COLUMNS}
    r.update(config="synthetic", job=f"{key}-{k}.log", key=key, **work)
    return r


class Fit(unittest.TestCase):
    def test_recovers_exact_coefficients_and_keeps_unfittable_ones(self):
        with tempfile.TemporaryDirectory() as d:
            table, model = pathlib.Path(d, "table.csv"), pathlib.Path(d, "model.yaml")
            shutil.copy(MODEL, model)
            before = yaml.safe_load(MODEL.read_text())["jobs"]["equilibrate"]["seconds"]
            rows = []
            for k, compression in enumerate([0.0, 5e3, 1.2e4, 2.4e4]):
                rows.append(row("init", k, particles=500, compression=compression,
                                cpu_s=0.03 + 5e-6 * compression, wall_s=1, max_rss_mb=3.0))
            for k, events in enumerate([1e5, 1e6, 1e7]):
                rows.append(row("equilibrate", k, particles=500, events=events,
                                cpu_s=0.1 + 7e-7 * events, wall_s=1, max_rss_mb=20.0))
            with open(table, "w", newline="") as f:
                w = csv.DictWriter(f, COLUMNS)
                w.writeheader()
                w.writerows(rows)
            subprocess.run(["/usr/bin/python3", str(SCRIPT), "fit", str(table), str(model)],
                           check=True, capture_output=True)
            jobs = yaml.safe_load(model.read_text())["jobs"]
        init, equilibrate = jobs["init"]["seconds"], jobs["equilibrate"]["seconds"]
        # 4 significant digits are written.
        self.assertAlmostEqual(init["constant"] / 0.03, 1, delta=1e-3)
        self.assertAlmostEqual(init["compression"] / 5e-6, 1, delta=1e-3)
        self.assertAlmostEqual(equilibrate["constant"] / 0.1, 1, delta=1e-3)
        self.assertAlmostEqual(equilibrate["events"] / 7e-7, 1, delta=1e-3)
        for feature in ("particle_steps", "pair_steps"):
            self.assertGreater(before[feature], 0)
            self.assertEqual(equilibrate[feature], before[feature])


if __name__ == "__main__":
    unittest.main()
