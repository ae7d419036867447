# SYNTHETIC CAMPAIGN FROM THE VIRTUAL RIG -- records computed by smartrotor.rig.signals (the coupled
# model: FET periodic solution with hinge friction, hub loads by force summation, bench
# ring-downs by matrix exponential) through the sensor model of smartrotor.rig.sensors.
# NOT measurements: the model is the test. Regenerate with workflow/scripts/make_rig_campaign.py.
name: rig-froude-hover
synthetic: true
generator: "smartrotor.rig.campaign (seed 11)"
description: >-
  Virtual-rig campaign of the froude rotor on the hover stand: 11 response records, 3 bench ring-downs and 2 with the hinge loaded (rpm > 0).
facility: hover_stand
rotor: froude
min_revolutions: 5
adc_range:
  Hall: [-10, 10]
  OncePerRev: [-10, 10]
  Drive: [-10, 10]
channels:
  Hall: flap
  OncePerRev: once_per_rev
  Drive: drive
  Bal1: balance_1
  Bal2: balance_2
  Bal3: balance_3
calibration:
  flap:
    polynomial: [-20.0, 7.6, 0.08]
    input_unit: V
    unit: deg
  drive:
    gain: 100.0
    input_unit: V
    unit: V
  balance:
    inputs: [balance_1, balance_2, balance_3]
    input_unit: mV
    offsets: [1.5, -0.8, 0.4]
    matrix:
      - [2.0, 0.05, 0.0]
      - [0.01, 0.25, 0.02]
      - [0.0, 0.03, 0.2]
    units: [N, N*m, N*m]
