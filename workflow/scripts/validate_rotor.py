"""Snakemake script: validate a rotor file and write its parameter table (SI) as JSON."""

import json

import jsonschema
import yaml

from smartrotor.config import load_rotor, parameter_table
from smartrotor.fileio import atomic_write_text

smk = snakemake  # noqa: F821  (injected by Snakemake)
raw = yaml.safe_load(open(smk.input.rotor, encoding="utf-8"))
schema = json.load(open(smk.input.schema, encoding="utf-8"))
try:
    jsonschema.validate(raw, schema)
except jsonschema.ValidationError as exc:
    where = ".".join(str(p) for p in exc.absolute_path) or "<top>"
    raise SystemExit(f"{smk.input.rotor}: {where}: {exc.message}") from None
table = parameter_table(load_rotor(smk.input.rotor))
atomic_write_text(smk.output[0], json.dumps(table, indent=1))
