# Validate each rotor configuration (JSON schema, units, physical ranges) and store its SI table.

def rotor_file(wildcards):
    from smartrotor.config import resolve_rotor_path

    return str(resolve_rotor_path(wildcards.rotor))


rule validate_rotor:
    input:
        rotor=rotor_file,
        schema="workflow/schemas/rotor.schema.json",
    output:
        PROCESSED / "rotors" / "{rotor}.json",
    script:
        "../scripts/validate_rotor.py"
