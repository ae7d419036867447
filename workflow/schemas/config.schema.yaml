$schema: "https://json-schema.org/draft/2020-12/schema"
title: smartrotor workflow configuration
type: object
properties:
  raw_dir: {type: string, description: "folder with one sub-folder per campaign"}
  processed_dir: {type: string, description: "folder for ingested/processed outputs"}
  reports_dir: {type: string, description: "folder for the HTML reports"}
  rotors:
    type: array
    minItems: 1
    items: {type: string}
    description: "rotor configurations (bundled names or YAML paths) documented in the report"
required: [raw_dir, processed_dir, reports_dir, rotors]
additionalProperties: true
