# Froude-scaled rotor of Koratkar & Chopra (2000), sec. IV.A (hover tests of Ref. 11).
# Every value: unit, source (paper | assumed | derived | identified) and a note saying where it
# comes from.  Values marked `assumed` are engineering estimates for a 6-ft Froude-scaled model
# blade; those later tuned to the paper's calibration set are marked `identified` with the item.
name: froude
description: >
  Two-bladed, 6-ft-diameter Froude-scaled bearingless rotor with a 4-layer piezo bender driving a
  5 %-span trailing-edge flap at 0.95R (Koratkar & Chopra 2000, sec. IV; Ref. 11).

rotor:
  radius: {value: 3.0, unit: ft, source: paper, note: "6-ft (1.82-m) diameter, sec. IV.A"}
  n_blades: {value: 2, source: paper, note: "two-bladed rotor, sec. IV.A"}
  operating_speed: {value: 900, unit: rpm, source: paper, note: "Froude-scaled operating speed, sec. IV"}
  root_cutout: {value: 7.0, unit: in, source: assumed, note: "start of the airfoil section outboard of hub, flexbeam and cuff (about 0.19R, typical of bearingless model rotors)"}
  chord: {value: 3.0, unit: in, source: assumed, note: "Maryland Froude-scaled blades of this size have a 3-in NACA 0012 section (the same chord as the Mach blade, Table 1)"}
  twist: {value: 0.0, unit: deg, source: assumed, note: "untwisted model blade, as the Mach blade (Table 1)"}

hub:
  type: {value: bearingless, source: paper, note: "flexbeam + cuff bearingless hub after the NASA/Boeing ITR design, sec. IV.A"}
  root_offset: {value: 2.0, unit: in, source: assumed, note: "radius of the flexbeam clamp on the hub plate"}
  root_element_length: {value: 5.0, unit: in, source: assumed, note: "flexbeam-cuff span modelled as one element (sec. IV.A); ends at the root cutout"}
  root_flap_stiffness: {value: 2.0, unit: N*m**2, source: assumed, note: "averaged flexbeam flap stiffness (measured in Ref. 11, value not given in the paper); a glass-epoxy strip 1 in x 0.1 in has EI = 1.4 N m^2 (soft flexbeam = virtual flap hinge, gives 1st flap 1.08/rev)"}
  root_mass_per_length: {value: 0.6, unit: kg/m, source: assumed, note: "flexbeam + cuff + fittings, about 2.5x the blade mass per length"}
  root_torsion_stiffness: {value: 40.0, unit: N*m**2, source: assumed, note: "torsionally stiff cuff (sec. IV.A: flexbeam torsion stiffness negligible against the cuff)"}
  root_polar_inertia: {value: 1.5e-4, unit: kg*m, source: assumed, note: "pitch inertia per length of the cuff (tube of about 20-mm radius)"}

blade:
  mass_per_length: {value: 0.25, unit: kg/m, source: assumed, note: "Froude-scaled blade of 3-in chord (balsa/foam core, glass skin, LE weights): 0.15-0.3 kg/m"}
  flap_stiffness: {value: 10.0, unit: N*m**2, source: identified, note: "C5 (2nd flap near 3/rev at 900 rpm): gives 3.21/rev; glass-epoxy spar of a Froude model blade, EI of order 10 N m^2 (2nd flap is CF-dominated: EI 6-20 spans 3.1-3.5/rev)"}
  torsion_stiffness: {value: 7.75, unit: N*m**2, source: identified, note: "C4 (1st torsion 5.4/rev at 900 rpm) with the section polar inertia below (9.1e-5 kg m, from the section mass model) plus the pitch inertia of the actuator system at the flap (flap 47 mm aft of the EA, bender, balance weights): 7.75 gives 5.40/rev; C4 fixes GJ over the pitch inertia, the split comes from the polar inertia (docs/blade.md); a few N m^2, typical of a torsionally soft Froude-scaled blade (glass skin of 0.15-0.25 mm: 4-8 N m^2 by Bredt-Batho)"}
  polar_inertia: {value: 9.1e-5, unit: kg*m, source: derived, note: "m (k_m1^2 + k_m2^2) with the mass radii below (about the elastic axis); equal to the Mach blade's (Froude and Mach scaling of one blade at equal Lock number give the same mass per length and pitch inertia)"}
  mass_radius_flapwise: {value: 2.0, unit: mm, source: assumed, note: "thin section (12 % thick): mass concentrated near the chord line"}
  mass_radius_chordwise: {value: 19.0, unit: mm, source: assumed, note: "0.25c: section mass model of a foam-core, glass-skin NACA 0012 blade of 0.25 kg/m balanced at c/4 by leading-edge weights (construction of sec. V.B): a 0.15-0.25 mm skin gives 0.22c-0.27c (docs/blade.md); was 0.2c (15 mm) before issue 14"}
  elastic_axis_from_leading_edge: {value: 0.75, unit: in, source: assumed, note: "quarter chord, the usual design point of a mass-balanced blade"}
  cg_aft_of_elastic_axis: {value: 0.0, unit: in, source: assumed, note: "blade mass balanced at the quarter chord with LE weights"}
  ac_aft_of_elastic_axis: {value: 0.0, unit: in, source: assumed, note: "aerodynamic centre at the quarter chord (thin-airfoil theory), on the elastic axis"}
  actuator_added_mass_fraction: {value: 0.17, unit: "", source: paper, note: "actuation system and LE balance weights about 17 % of blade mass, sec. III.D.2 (the analysis used for the Froude results of sec. IV); spread over the element spanning the flap"}

airfoil:
  name: {value: NACA 0012, source: assumed, note: "symmetric section of the Maryland model blades (Table 1 for the Mach blade)"}
  lift_slope: {value: 5.73, unit: 1/rad, source: assumed, note: "0.9 x 2 pi, NACA 0012 at model Reynolds numbers"}
  profile_drag: {value: 0.01, unit: "", source: assumed, note: "NACA 0012 at Re of about 4e5"}

flap:
  span: {value: 1.8, unit: in, source: paper, note: "5 % of the 36-in radius, sec. IV"}
  chord_ratio: {value: 0.20, unit: "", source: assumed, note: "20 % chord, as the Mach blade flap (sec. V.B)"}
  radial_position_fraction: {value: 0.95, unit: "", source: paper, note: "flap at 95 % radius, sec. IV"}
  mass: {value: 3.75, unit: g, source: paper, note: "flap weighs 3.75 g, sec. IV"}
  cg_aft_of_hinge: {value: 0.2, unit: in, source: paper, note: "c.g. 0.2 in behind the hinge (not mass balanced), sec. IV"}
  inertia_about_hinge: {value: 1.4e-7, unit: kg*m**2, source: derived, note: "M x_cg^2 = 0.97e-7 plus the flap's own inertia about its c.g. (0.6-in chord, about M c_f^2/18)"}
  hinge_tube_inner_radius: {value: 0.25, unit: mm, source: assumed, note: "the flap pivots on a 1-mm pin whose shoulder takes the centrifugal load; contact annulus 0.25-0.5 mm"}
  hinge_tube_outer_radius: {value: 0.5, unit: mm, source: assumed, note: "1-mm pin (radius 0.5 mm), see hinge_tube_inner_radius"}
  bearing_inner_radius: {value: 1.0, unit: mm, source: paper, note: "F2-6 bearing bore 2 mm (sec. V.D.2); not fitted on the Froude rotor, kept for studies"}
  bearing_outer_radius: {value: 3.0, unit: mm, source: paper, note: "F2-6 bearing OD 6 mm (sec. V.D.2)"}
  load_effectiveness: {value: 0.7, unit: "", source: assumed, note: "measured / thin-airfoil flap lift, moment and hinge moment, one factor for all three (docs/aero.md): plain flaps fall below thin-airfoil theory through the hinge gap and the trailing-edge boundary layer (Ames & Sears 1941, NACA Rep. 721; Abbott & von Doenhoff 1959, sec. 8.6; ESDU 94028 efficiency factor; Leishman 2006, flap effectiveness coefficients); for a 20 %-chord plain flap with an unsealed gap about 0.8 for lift and 0.6-0.7 for the hinge moment; range 0.55-0.85; not fitted to any test item"}

bender:
  free_length: {value: 1.0, unit: in, source: paper, note: "actuator cantilevered length 1 in, sec. IV.A"}
  width_root: {value: 0.9, unit: in, source: identified, note: "identified on C2 with strip-theory flap loads (kept since: the hinge friction takes C2 with the finite-span flap loads, mu_no_bearing) (+-4 deg half peak-to-peak at 900 rpm, 15 Hz, 0 deg) with the flap-load effectiveness, the Mach-blended indicial set and the blade section aerodynamics of issue 14: 0.9 in gives 4.00 deg (1.0 in gave 4.27, the 0.5-in first guess 2.4 before); width sets stiffness and block force, not free stroke (C1 unchanged); Mach widths scaled by the same factor to keep C10; docs/calibration.md"}
  width_tip: {value: 0.9, unit: in, source: identified, note: "uniform bender (Fig. 1), equal to width_root"}
  root_aft_of_elastic_axis: {value: 0.55, unit: in, source: assumed, note: "clamp placed so the 1-in bender ends just ahead of the flap hinge at 0.8c"}
  shim_material: {value: brass, source: paper, note: "brass shim, sec. II"}
  shim_thickness: {value: 5.0, unit: mil, source: assumed, note: "thin brass shim (sec. II: very thin); 4-6 mil typical"}
  linkage_arm: {value: 54, unit: mil, source: paper, note: "linkage arm 54 mil, sec. IV.A"}
  layers:
    - {material: {value: pzt5h, source: paper, note: "PZT-5H sheets, sec. II"}, thickness: {value: 7.5, unit: mil, source: assumed, note: "standard 7.5-mil PZT-5H sheet, as on the Mach bender (sec. V.C)"}, side: {value: top, source: paper, note: "two sheets each side of the shim, Fig. 1"}, signal: {value: s1, source: paper, note: "top sheets on one signal, sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: paper, note: "uniform bender, Fig. 1"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H sheets, sec. II"}, thickness: {value: 7.5, unit: mil, source: assumed, note: "standard 7.5-mil PZT-5H sheet"}, side: {value: top, source: paper, note: "Fig. 1"}, signal: {value: s1, source: paper, note: "sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: paper, note: "uniform bender, Fig. 1"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H sheets, sec. II"}, thickness: {value: 7.5, unit: mil, source: assumed, note: "standard 7.5-mil PZT-5H sheet"}, side: {value: bottom, source: paper, note: "Fig. 1"}, signal: {value: s2, source: paper, note: "sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: paper, note: "uniform bender, Fig. 1"}}
    - {material: {value: pzt5h, source: paper, note: "PZT-5H sheets, sec. II"}, thickness: {value: 7.5, unit: mil, source: assumed, note: "standard 7.5-mil PZT-5H sheet"}, side: {value: bottom, source: paper, note: "Fig. 1"}, signal: {value: s2, source: paper, note: "sec. V.C"}, length_fraction: {value: 1.0, unit: "", source: paper, note: "uniform bender, Fig. 1"}}

materials:
  pzt5h:
    youngs_modulus: {value: 62, unit: GPa, source: assumed, note: "PZT-5H short-circuit modulus 1/s11E, vendor sheets 61-62 GPa"}
    density: {value: 7800, unit: kg/m**3, source: assumed, note: "PZT-5H vendor data 7500-7800 kg/m^3"}
    d31: {value: -296, unit: pm/V, source: identified, note: "tuned to C1 (Froude +-10 deg at 0 rpm, 15 Hz, 95 V rms sine): -274 small-signal gave 9.26 deg; within the vendor range -274 to -320 pm/V (d31 rises with drive field)"}
    depoling_field: {value: 140, unit: V/(7.5*mil), source: paper, note: "140 V against the polarization on 7.5-mil sheets (sec. V.C)"}
  brass:
    youngs_modulus: {value: 105, unit: GPa, source: assumed, note: "brass 100-110 GPa"}
    density: {value: 8500, unit: kg/m**3, source: assumed, note: "brass"}
    d31: {value: 0.0, unit: m/V, source: assumed, note: "passive"}
    depoling_field: {value: 0.0, unit: V/m, source: assumed, note: "passive"}

drive:
  rated_voltage_rms: {value: 95, unit: V, source: paper, note: "bender excited at 95 V rms, sec. IV"}
  ac_bias: {value: 1, unit: "", source: paper, note: "pure sine on the Froude rotor (ac bias introduced for the Mach rotor, sec. V.C)"}

friction:
  mu_no_bearing: {value: 0.10, unit: "", source: identified, note: "identified on C2 (+-4 deg half peak-to-peak at 900 rpm, 15 Hz, 0 deg) after the finite-span flap loads (analysis.flap_span_loads): 0.10 gives 3.98 deg (root 0.097); greased steel pin in a brass bush, boundary lubrication 0.05-0.15 (0.05 assumed before); the bender width, identified on C2 before, is kept: re-identified instead (0.70 in) it makes the rotor flutter at 900 rpm, which the test contradicts (docs/calibration.md)"}
  mu_bearing: {value: 0.05, unit: "", source: paper, note: "F2-6 micro thrust bearing, sec. V.D.2"}
  bearing_installed: {value: false, source: paper, note: "no thrust bearing on the Froude rotor (introduced for the Mach rotor, sec. V.D.2)"}

damping:
  actuator_modal_damping: {value: 0.2, unit: "", source: paper, note: "first-mode damping ratio 0.2 by moving block on a ring-down, sec. III.B (C6)"}
  blade_structural_damping: {value: 0.015, unit: "", source: assumed, note: "modal structural damping of the blade modes, of order 1 % of critical for composite rotor blades (Johnson, Rotorcraft Aeromechanics, 2013, the usual value in comprehensive analyses; 0.5-2 % in tap tests of composite model blades); 1.5 % as on the Mach blade; not identified: stability is a check of the model (docs/calibration.md)"}

analysis:
  n_blade_elements: {value: 10, source: assumed, note: "spatial elements along the blade (converged for 4 flap + 2 torsion modes)"}
  n_bender_elements: {value: 8, source: assumed, note: "spatial elements along the bender"}
  n_flap_modes: {value: 4, source: paper, note: "four flap modes, sec. III.D.3"}
  n_torsion_modes: {value: 2, source: paper, note: "two torsion modes, sec. III.D.3"}
  n_actuator_modes: {value: 4, source: paper, note: "four actuator modes, sec. III.D.3"}
  n_time_elements: {value: 8, source: paper, note: "eight time elements, sec. III.D.3"}
  time_element_order: {value: 5, source: paper, note: "fifth-order Lagrange polynomials, sec. III.D.3"}
  flap_indicial: {value: mach-blended, source: assumed, note: "Jones (Theodorsen) indicial constants below M = 0.1, the compressible set of Beddoes and Leishman above M = 0.5 where it was validated against exact linear theory, interpolated between (docs/aero.md)"}
  blade_compressibility: {value: true, source: assumed, note: "Prandtl-Glauert lift slope a/sqrt(1-M^2) of the blade sections (Glauert 1928); attached subsonic flow, tip Mach 0.25"}
  blade_apparent_mass: {value: true, source: assumed, note: "Theodorsen noncirculatory (apparent-mass) lift and moment of the blade sections (NACA Rep. 496)"}
  flap_span_loads: {value: lifting-surface, source: assumed, note: "the flap is 0.6 chords in span (its outer edge 0.3 chords from the tip): its lift, moment and hinge moment are scaled by the finite-span / strip ratios of a steady vortex lattice of the blade (smartrotor.physics.aero.lifting_surface; docs/aero.md); strip = two-dimensional flap loads, as in the paper's analysis"}
  blade_lift_deficiency: {value: quasi-steady, source: assumed, note: "C(k) = 1 on the blade sections' circulatory lift, as in the paper (sec. III.C: quasi-steady aerodynamics, linear inflow); theodorsen (shed wake) and loewy (returning wake of the one active blade, Loewy 1957) are ablations at the drive frequency (docs/aero.md)"}
