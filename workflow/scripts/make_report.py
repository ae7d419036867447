"""Snakemake script: write reports/index.html."""

import json

from smartrotor.report import write_index

smk = snakemake  # noqa: F821  (injected by Snakemake)
tables = [json.load(open(path, encoding="utf-8")) for path in smk.input.rotors]
write_index(smk.output[0], tables)
