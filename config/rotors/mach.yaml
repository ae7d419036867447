# Mach-scaled rotor of Koratkar & Chopra (2000), sec. V and Table 1.
# Every value: unit, source (paper | assumed | derived | identified) and a note saying where it
# comes from.  Values marked `assumed` are engineering estimates for a 6-ft Mach-scaled blade;
# those later tuned to the paper's calibration set are marked `identified` with the item.
name: mach
description: >
  Mach-scaled rotor (R = 3 ft, NACA 0012, 3-in chord, 2050 rpm) with an 8-layer tapered piezo
  bender, 80-mil linkage arm and a 20 %-chord, 5 %-span flap at 0.75R; F2-6 micro thrust bearing
  at the flap hinge (Koratkar & Chopra 2000, sec. V, Table 1).

rotor:
  radius: {value: 3.0, unit: ft, source: paper, note: "R = 3 ft (0.914 m), Table 1"}
  n_blades: {value: 2, source: paper, note: "two Mach-scaled blades were fabricated and tested, sec. I and V.D"}
  operating_speed: {value: 2050, unit: rpm, source: paper, note: "operating speed 2050 rpm, Table 1 (tests at 2000 rpm)"}
  root_cutout: {value: 7.0, unit: in, source: assumed, note: "aluminium root insert and grip inboard of the airfoil section (about 0.19R)"}
  chord: {value: 3.0, unit: in, source: paper, note: "airfoil chord 3 in (7.62 cm), Table 1"}
  twist: {value: 0.0, unit: deg, source: paper, note: "blade twist 0 deg, Table 1"}

hub:
  type: {value: hingeless, source: paper, note: "rigid, nonarticulated vacuum-chamber hub, sec. V.D"}
  root_offset: {value: 2.0, unit: in, source: assumed, note: "radius of the blade grip on the hub"}
  root_element_length: {value: 5.0, unit: in, source: assumed, note: "aluminium root insert, sec. V.B; ends at the root cutout"}
  root_flap_stiffness: {value: 400.0, unit: N*m**2, source: assumed, note: "machined aluminium insert, much stiffer than the blade"}
  root_mass_per_length: {value: 1.5, unit: kg/m, source: assumed, note: "aluminium insert with bolts"}
  root_torsion_stiffness: {value: 300.0, unit: N*m**2, source: assumed, note: "machined aluminium insert"}
  root_polar_inertia: {value: 4.0e-4, unit: kg*m, source: assumed, note: "aluminium insert of airfoil contour"}

blade:
  mass_per_length: {value: 0.40, unit: kg/m, source: assumed, note: "Mach-scaled blade with graphite spar, tantalum LE weights, foam core, glass skin; spar designed for 16.9 kN (sec. V.B), i.e. about 2.5x the centrifugal force of 0.4 kg/m"}
  flap_stiffness: {value: 60.0, unit: N*m**2, source: assumed, note: "graphite-epoxy D-spar of a 3-in-chord Mach-scaled blade"}
  torsion_stiffness: {value: 40.0, unit: N*m**2, source: assumed, note: "two-cell glass/graphite section"}
  polar_inertia: {value: 9.0e-5, unit: kg*m, source: assumed, note: "m k_m^2 with k_m of 0.2c"}
  mass_radius_flapwise: {value: 2.0, unit: mm, source: assumed, note: "thin section (12 % thick)"}
  mass_radius_chordwise: {value: 15.0, unit: mm, source: assumed, note: "about 0.2c, consistent with polar_inertia"}
  elastic_axis_from_leading_edge: {value: 0.75, unit: in, source: assumed, note: "quarter chord (D-spar)"}
  cg_aft_of_elastic_axis: {value: 0.0, unit: in, source: assumed, note: "tantalum LE weights mass balance the blade at the quarter chord (sec. V.B)"}
  ac_aft_of_elastic_axis: {value: 0.0, unit: in, source: assumed, note: "aerodynamic centre at the quarter chord"}
  actuator_added_mass_fraction: {value: 0.17, unit: "", source: paper, note: "actuator-flap assembly and LE balance weights add 17 % of blade mass, sec. II.A and III.D.2"}

airfoil:
  name: {value: NACA 0012, source: paper, note: "Table 1"}
  lift_slope: {value: 5.73, unit: 1/rad, source: assumed, note: "0.9 x 2 pi, incompressible NACA 0012 (compressibility applied by the model)"}
  profile_drag: {value: 0.01, unit: "", source: assumed, note: "NACA 0012 at Re of about 1e6"}

flap:
  span: {value: 1.75, unit: in, source: paper, note: "flap span 1.75 in (4.44 cm), Table 1"}
  chord_ratio: {value: 0.20, unit: "", source: paper, note: "flap chord 0.6 in of 3 in (Table 1); 20 % chord, sec. V.B"}
  radial_position_fraction: {value: 0.75, unit: "", source: paper, note: "flap at 0.75R, Table 1"}
  mass: {value: 1.5, unit: g, source: assumed, note: "Rohacell foam core with one 5-mil glass skin (sec. V.B), magnet arm, cusp and 1-mm shaft"}
  cg_aft_of_hinge: {value: 0.1, unit: in, source: assumed, note: "magnet on the hinge axis and metal shaft pull the c.g. towards the hinge"}
  inertia_about_hinge: {value: 5.0e-8, unit: kg*m**2, source: derived, note: "M x_cg^2 = 1.0e-8 plus the foam flap's own inertia (0.6-in chord)"}
  hinge_tube_inner_radius: {value: 0.5, unit: mm, source: paper, note: "flap shaft diameter 1 mm, sec. V.D.2"}
  hinge_tube_outer_radius: {value: 1.5, unit: mm, source: assumed, note: "outer radius of the rubbing sleeve end face"}
  bearing_inner_radius: {value: 1.0, unit: mm, source: paper, note: "F2-6 bore 2 mm, sec. V.D.2"}
  bearing_outer_radius: {value: 3.0, unit: mm, source: paper, note: "F2-6 outside diameter 6 mm, sec. V.D.2"}
  load_effectiveness: {value: 0.7, unit: "", source: assumed, note: "measured / thin-airfoil flap lift, moment and hinge moment, one factor for all three (docs/aero.md): plain flaps fall below thin-airfoil theory through the hinge gap and the trailing-edge boundary layer (Ames & Sears 1941, NACA Rep. 721; Abbott & von Doenhoff 1959, sec. 8.6; ESDU 94028 efficiency factor; Leishman 2006, flap effectiveness coefficients); for a 20 %-chord plain flap with an unsealed gap about 0.8 for lift and 0.6-0.7 for the hinge moment; range 0.55-0.85; not fitted to any test item"}

bender:
  free_length: {value: 1.0, unit: in, source: paper, note: "actuator cantilevered length 1 in, sec. V.D"}
  width_root: {value: 1.35, unit: in, source: identified, note: "tapered bender (Fig. 19); 0.75-in first guess scaled by the factor 1.8 identified on the Froude bender (C2, 0.5 -> 0.9 in), which keeps the block-force ratio C10 (1.97)"}
  width_tip: {value: 0.72, unit: in, source: identified, note: "taper of Fig. 19 (0.4-in first guess) scaled with width_root"}
  root_aft_of_elastic_axis: {value: 0.55, unit: in, source: assumed, note: "clamp placed so the 1-in bender ends just ahead of the flap hinge at 0.8c"}
  shim_material: {value: brass, source: paper, note: "brass shim, sec. II"}
  shim_thickness: {value: 3.0, unit: mil, source: identified, note: "tuned with the sheet lengths to C7 (+-10 deg at 0 rpm, 10 Hz, 95 V rms, 3:1 ac bias; 5 mil gave 9.44 deg) and C10 (block force 1.97x the 4-layer bender, stroke 0.80x); thin brass shim, within 2-6 mil"}
  linkage_arm: {value: 80, unit: mil, source: paper, note: "linkage arm 80 mil, sec. V.D"}
  layers:
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "eight 7.5-mil sheets, sec. V.C"}, side: {value: top, source: paper, note: "sheets 1-4 on one side, sec. V.C / Fig. 22"}, signal: {value: s1, source: paper, note: "S1 drives sheets 1-4, sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: assumed, note: "innermost sheet full length"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: top, source: paper, note: "sec. V.C"}, signal: {value: s1, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.75, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: top, source: paper, note: "sec. V.C"}, signal: {value: s1, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.5, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: top, source: paper, note: "sec. V.C"}, signal: {value: s1, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.25, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: bottom, source: paper, note: "sheets 5-8 on the other side, sec. V.C"}, signal: {value: s2, source: paper, note: "S2 drives sheets 5-8, sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: assumed, note: "innermost sheet full length"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: bottom, source: paper, note: "sec. V.C"}, signal: {value: s2, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.75, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: bottom, source: paper, note: "sec. V.C"}, signal: {value: s2, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.5, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H, sec. V.C"}, thickness: {value: 7.5, unit: mil, source: paper, note: "sec. V.C"}, side: {value: bottom, source: paper, note: "sec. V.C"}, signal: {value: s2, source: paper, note: "sec. V.C"}, length_fraction: {value: 0.25, unit: "", source: identified, note: "linear stepped thickness taper 1, 0.75, 0.5, 0.25 conforming to the NACA 0012 mould (Fig. 19); steps tuned to C7 and C10 (1, 0.9, 0.8, 0.7 gave 0.58x stroke and 4.3x block force of the 4-layer bender)"}}

materials:
  pzt5h:
    youngs_modulus: {value: 62, unit: GPa, source: assumed, note: "PZT-5H short-circuit modulus, vendor sheets 61-62 GPa"}
    density: {value: 7800, unit: kg/m**3, source: assumed, note: "PZT-5H vendor data 7500-7800 kg/m^3"}
    d31: {value: -296, unit: pm/V, source: identified, note: "tuned to C1 (Froude +-10 deg at 0 rpm, 15 Hz, 95 V rms sine): -274 small-signal gave 9.26 deg; within the vendor range -274 to -320 pm/V (d31 rises with drive field)"}
    depoling_field: {value: 140, unit: V/(7.5*mil), source: paper, note: "140 V against the polarization on 7.5-mil sheets (sec. V.C)"}
  brass:
    youngs_modulus: {value: 105, unit: GPa, source: assumed, note: "brass 100-110 GPa"}
    density: {value: 8500, unit: kg/m**3, source: assumed, note: "brass"}
    d31: {value: 0.0, unit: m/V, source: assumed, note: "passive"}
    depoling_field: {value: 0.0, unit: V/m, source: assumed, note: "passive"}

drive:
  rated_voltage_rms: {value: 95, unit: V, source: paper, note: "95 V rms, sec. V.C-D"}
  ac_bias: {value: 3, unit: "", source: paper, note: "3:1 ac bias (N = 3), sec. V.D.3"}

friction:
  mu_no_bearing: {value: 0.37, unit: "", source: identified, note: "re-identified on C9 (+-3.2 deg half peak-to-peak at 2000 rpm, 10 Hz, vacuum, no bearing) after the bender width (C2, C10): 0.37 gives 3.17 deg (0.41 with the 1.5-in bender before); dry steel shaft on aluminium sleeve, 0.3-0.6; docs/calibration.md"}
  mu_bearing: {value: 0.05, unit: "", source: paper, note: "ideal F2-6 thrust bearing, sec. V.D.2"}
  bearing_installed: {value: true, source: paper, note: "F2-6 thrust bearing fitted after the first vacuum tests, sec. V.D.2-3"}

damping:
  actuator_modal_damping: {value: 0.2, unit: "", source: assumed, note: "measured 0.2 on the Froude bender-flap system (sec. III.B, C6); same pins and linkage"}
  blade_structural_damping: {value: 0.015, unit: "", source: assumed, note: "modal structural damping of the blade modes, of order 1 % of critical for composite rotor blades (Johnson, Rotorcraft Aeromechanics, 2013; 0.5-2 % in tap tests of composite model blades); hingeless hub"}

analysis:
  n_blade_elements: {value: 10, source: assumed, note: "spatial elements along the blade"}
  n_bender_elements: {value: 8, source: assumed, note: "spatial elements along the bender"}
  n_flap_modes: {value: 4, source: paper, note: "four flap modes, sec. III.D.3"}
  n_torsion_modes: {value: 2, source: paper, note: "two torsion modes, sec. III.D.3"}
  n_actuator_modes: {value: 4, source: paper, note: "four actuator modes, sec. III.D.3"}
  n_time_elements: {value: 8, source: paper, note: "eight time elements, sec. III.D.3"}
  time_element_order: {value: 5, source: paper, note: "fifth-order Lagrange polynomials, sec. III.D.3"}
  flap_indicial: {value: mach-blended, source: assumed, note: "Jones (Theodorsen) indicial constants below M = 0.1, the compressible set of Beddoes and Leishman above M = 0.5 where it was validated against exact linear theory, interpolated between (docs/aero.md)"}
  blade_compressibility: {value: true, source: assumed, note: "Prandtl-Glauert lift slope a/sqrt(1-M^2) of the blade sections (Glauert 1928); attached subsonic flow, tip Mach 0.56-0.58"}
  blade_apparent_mass: {value: true, source: assumed, note: "Theodorsen noncirculatory (apparent-mass) lift and moment of the blade sections (NACA Rep. 496)"}
  flap_span_loads: {value: lifting-surface, source: assumed, note: "the flap is 0.6 chords in span (its outer edge 2.5 chords from the tip): its lift, moment and hinge moment are scaled by the finite-span / strip ratios of a steady vortex lattice of the blade (smartrotor.physics.aero.lifting_surface; docs/aero.md); strip = two-dimensional flap loads, as in the paper's analysis"}
  blade_lift_deficiency: {value: quasi-steady, source: assumed, note: "C(k) = 1 on the blade sections' circulatory lift, as in the paper (sec. III.C: quasi-steady aerodynamics, linear inflow); theodorsen (shed wake) and loewy (returning wake of the one active blade, Loewy 1957) are ablations at the drive frequency (docs/aero.md)"}
