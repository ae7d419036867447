# Workflow settings (validated against workflow/schemas/config.schema.yaml).
raw_dir: data/raw            # one folder per campaign: campaign.yaml, runsheet.csv, records
processed_dir: data/processed
reports_dir: reports
rotors: [froude, mach]       # bundled configurations documented in the report
