"""The figure manifest results/figures/index.csv: every figure of the registry, whether this config
makes it (all its studies configured) or which studies it lacks, and its files."""
import csv
import os

from edbd_figures import logged


def write_index(smk):
    out = smk.output[0]
    with open(f"{out}.tmp", "w", newline="") as f:
        csv.writer(f).writerows([["figure", "made", "missing_studies", "files"], *smk.params.rows])
    os.replace(f"{out}.tmp", out)
    made = sum(row[1] == "yes" for row in smk.params.rows)
    print(f"{out}: {made} of {len(smk.params.rows)} figures made")


with logged(snakemake):  # noqa: F821 (provided by Snakemake's script directive)
    write_index(snakemake)  # noqa: F821
