# Bundled (issue #37): the ci profile passes every check (66, five skipped at ci); the
# committed paper-resolution results (every case with the exact two-phase storage) pass
# all but four, which are marked known deviations with their evidence.
# Sect. 6.2.2: helium injected into saturated bentonite under σ0 = 5.8 MPa with normal
# springs on top, bottom and right (MODEL.md case 6): k_n = 0 (constant confining
# pressure, CCC), 60, 120, 240, 480 GPa/m and infinite (constant volume, CVC); the
# springs act on top of the confining pressure σ0 + π0 and have no shear stiffness.
# Otherwise as gas_initial_stress.yaml. Monitor A = (5 mm, 50 mm) on the top side.
# Paper resolution by default; `--profile ci` is a 1 mm mesh with l = 2 mm.
name: gas_boundary_stiffness
description: Sect. 6.2.2, gas injection (GFC, k_f = 10 k_p), σ0 = 5.8 MPa, boundary springs k_n from 0 to infinite.
base:
  geometry: { width: "25 mm", height: "50 mm" }
  mesh:
    x: [{ length: "25 mm", size: "0.25 mm" }]
    y:
      - { length: "19.875 mm", size: "2 mm", grade_to: "0.25 mm" }
      - { length: "10.25 mm", size: "0.25 mm" }
      - { length: "19.875 mm", size: "0.25 mm", grade_to: "2 mm" }
  materials:
    clay: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }
    slot: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2", entry_value: "10 Pa" }
  default_material: clay
  flow: two_phase
  zones:
    injection: { kind: injection, fluid: gas, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"], rate: "0.001 kg/(m^3 s)" }
    slot: { kind: material, material: slot, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"] }
  initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "5.8 MPa", sigma_h: "5.8 MPa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: { kind: confining, stiffness: "0 GPa/m" }, flow: outflow, gas: outflow }
    top: { mechanical: { kind: confining, stiffness: "0 GPa/m" } }
    bottom: { mechanical: { kind: confining, stiffness: "0 GPa/m" } }
    fixed_points: [{ corner: bottom_left, direction: y }]
  hydraulics: { fracture: multiplier, multiplier: 10 }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm" }
  # Gas-driven fracture needs the monotone history (README, two-phase flow). rtol 1e-9:
  # with the default 1e-8 the water balance of the ci cases closed to 1.3e-6 at 24 s,
  # when hardly any water has moved yet (2.0e-8 with 1e-9).
  solver: { monotone_history: true, rtol: 1e-9 }
  time: { end: "20000 s", dt0: "5 s", dt_max: "200 s" }
  outputs:
    monitors:
      A: ["5 mm", "50 mm"]
    # The cut line A-B at x = 5 mm from the top to the bottom side, crossing the fracture
    # (profiles.csv at 10000 s and at the end; its AB_* summary columns at the end).
    profiles:
      AB: { from: ["5 mm", "50 mm"], to: ["5 mm", "0 mm"], points: 401 }
    fields_at: ["10000 s"]
metrics:
  times: ["10000 s", "20000 s"]
  prominence: "0.2 MPa"
sweep:
  # One stiffness on the three sides (one summary column, stiffness_gpa_per_m, where the
  # constant-volume case reads inf, so that the trends with k_n take all six cases).
  zip:
    boundaries.top.mechanical.stiffness: ["0 GPa/m", "60 GPa/m", "120 GPa/m", "240 GPa/m", "480 GPa/m", "inf GPa/m"]
    boundaries.bottom.mechanical.stiffness: ["0 GPa/m", "60 GPa/m", "120 GPa/m", "240 GPa/m", "480 GPa/m", "inf GPa/m"]
    boundaries.right.mechanical.stiffness: ["0 GPa/m", "60 GPa/m", "120 GPa/m", "240 GPa/m", "480 GPa/m", "inf GPa/m"]
profiles:
  ci:
    "mesh.x[0].size": "1 mm"
    "mesh.y[0].size": "4 mm"
    "mesh.y[0].grade_to": "1 mm"
    "mesh.y[1].size": "1 mm"
    "mesh.y[2].size": "1 mm"
    "mesh.y[2].grade_to": "4 mm"
    fracture.length: "2 mm"
checks:
  - name: water balance closes to 1e-6 in every step
    kind: bounds
    expr: mass_error_max_water
    max: 0.000001
  - name: gas balance closes to 1e-6 in every step
    kind: bounds
    expr: mass_error_max_gas
    max: 0.000001
  - name: "water inventory (held, from the state alone) closes against inflow - outflow to 1e-6 at every step"
    kind: bounds
    expr: mass_inventory_error_max_water
    max: 0.000001
  - name: "gas inventory closes against injected - outflow to 1e-6 at every step"
    kind: bounds
    expr: mass_inventory_error_max_gas
    max: 0.000001
  - name: "no node's gas pressure falls more than 0.15 MPa below the initial 1.05 MPa"
    kind: bounds
    expr: pg_min_mpa
    min: 0.9
  - name: "no node's gas pressure exceeds 1.1 x the zone's highest (where the gas enters)"
    kind: bounds
    expr: "pg_max_mpa - 1.1 * pg_inj_max_mpa"
    max: 0.0
  # The trends with k_n at 20000 s over all six cases (constant volume is k_n = inf), and
  # the constant-volume case against the stiffest spring over the whole series.
  - name: stiffer springs give a higher water pressure at A at 20000 s (MODEL.md case 6)
    kind: monotonic
    x: stiffness_gpa_per_m
    y: A_pw_mpa_at_20000s
    direction: increasing
  - name: "constant volume gives a higher water pressure at A than k_n = 480 GPa/m (1000-20000 s)"
    kind: ordering
    series: A_pw_mpa
    higher: stiffness=infGPa-m
    lower: stiffness=480GPa-m
    from: 1000
    to: 20000
  - name: stiffer springs give a smaller vertical displacement at A at 20000 s
    kind: monotonic
    x: stiffness_gpa_per_m
    y: A_uy_mm_at_20000s
    direction: decreasing
  - name: "constant volume holds A in place: smaller vertical displacement than k_n = 480 GPa/m (1000-20000 s)"
    kind: ordering
    series: A_uy_mm
    higher: stiffness=480GPa-m
    lower: stiffness=infGPa-m
    from: 1000
    to: 20000
  - name: "the gas pressure under constant volume stays above that under constant confining pressure (1000-20000 s)"
    kind: ordering
    series: pg_inj_mpa
    higher: stiffness=infGPa-m
    lower: stiffness=0GPa-m
    from: 1000
    to: 20000
  # Sect. 6.2.2's late phase (MODEL.md, "Decisions taken after the gas studies ran"): at
  # paper resolution the constant-volume gas pressure climbs without a prominent second
  # peak, so the trend is read from 10000 s to 20000 s.
  - name: "in the late phase (10000-20000 s) the gas pressure rises under constant volume"
    kind: bounds
    expr: "pg_inj_mpa_at_20000s - pg_inj_mpa_at_10000s"
    min: 0.0
    cases: [stiffness=infGPa-m]
  - name: "in the late phase (10000-20000 s) the gas pressure falls under constant confining pressure"
    kind: bounds
    expr: "pg_inj_mpa_at_20000s - pg_inj_mpa_at_10000s"
    max: 0.0
    cases: [stiffness=0GPa-m]
  - name: stiffer springs give a shorter fracture at 20000 s
    kind: monotonic
    x: stiffness_gpa_per_m
    y: fracture_length_mm_at_20000s
    direction: decreasing
    profiles: { ci: { skip: "1 mm elements quantise the length: 8.5 mm for every k_n of 120 GPa/m and more" } }
    known_deviation: "k_n = 60 and 120 GPa/m both end at 13.625 mm (paper resolution, exact storage, 6a3d396): the length is the farthest cracked element's centroid, in steps of 0.25 mm, and the nodal d = 0.9 contour puts the two tips at 13.783 and 13.775 mm, 0.03 of an element apart, so the model resolves no difference between these springs; over the sweep the length falls as in Fig. 14b (14.625, 13.625, 13.625, 13.125, 12.375, 11.125 mm for 0, 60, 120, 240, 480 GPa/m and inf)"
  - name: "the constant-confining fracture is never shorter than the constant-volume one"
    kind: ordering
    series: fracture_length_mm
    higher: stiffness=0GPa-m
    lower: stiffness=infGPa-m
    monotone: true
  - name: fractures run horizontally
    kind: equals
    column: orientation
    value: horizontal
  # MODEL.md cases 6 and 7 at A and along A-B at 20000 s.
  - name: stiffer springs give a higher total vertical stress at A at 20000 s
    kind: monotonic
    x: stiffness_gpa_per_m
    y: A_sv_mpa_at_20000s
    direction: increasing
  - name: "constant volume gives a higher total vertical stress at A than k_n = 480 GPa/m (1000-20000 s)"
    kind: ordering
    series: A_sv_mpa
    higher: stiffness=infGPa-m
    lower: stiffness=480GPa-m
    from: 1000
    to: 20000
  - name: "under constant confining pressure the total vertical stress at A stays at σ0 + π0 = 6.8 MPa (equilibrium with the load)"
    kind: bounds
    expr: "A_sv_mpa_at_20000s - 6.8"
    min: -0.05
    max: 0.05
    cases: [stiffness=0GPa-m]
  - name: the fracture is gas-filled where it crosses A-B (S_w < 0.2)
    kind: bounds
    expr: AB_sw_crack
    max: 0.2
  - name: the clay 2 mm from the fracture stays saturated (S_w > 0.95)
    kind: bounds
    expr: AB_sw_2mm
    min: 0.95
  - name: the volumetric strain is tensile where the fracture crosses A-B (constant volume)
    kind: bounds
    expr: AB_ev_crack
    min: 0.0
    cases: [stiffness=infGPa-m]
  - name: "a compressive minimum of the volumetric strain above the fracture (constant volume)"
    kind: bounds
    expr: AB_ev_min_before
    max: 0.0
    cases: [stiffness=infGPa-m]
    profiles: { ci: { skip: "with l = 2 mm the damaged band spreads the dilation over ±5 mm: ε_v ≥ 0 along A-B" } }
  - name: "that minimum above the fracture lies within 5 mm of it (constant volume)"
    kind: bounds
    expr: AB_ev_min_before_mm
    max: 5.0
    cases: [stiffness=infGPa-m]
    known_deviation: "Fig. 16b is not reproduced with the mass-conservative storage: at paper resolution (CVC, 2f7dc44, exact storage) the strain is tensile out to about 15 mm each side and its minima (-7.3e-5) lie at A and B, 25.1 mm above the fracture; under the paper's chain-rule storage, which loses the water of fracturing elements, 2.25 mm (gas_cvc_chain_rule)"
    profiles: { ci: { skip: "with l = 2 mm the damaged band spreads the dilation over ±5 mm: ε_v ≥ 0 along A-B" } }
  - name: "a compressive minimum of the volumetric strain below the fracture (constant volume)"
    kind: bounds
    expr: AB_ev_min_after
    max: 0.0
    cases: [stiffness=infGPa-m]
    profiles: { ci: { skip: "with l = 2 mm the damaged band spreads the dilation over ±5 mm: ε_v ≥ 0 along A-B" } }
  - name: "that minimum below the fracture lies within 5 mm of it (constant volume)"
    kind: bounds
    expr: AB_ev_min_after_mm
    max: 5.0
    cases: [stiffness=infGPa-m]
    known_deviation: "Fig. 16b is not reproduced with the mass-conservative storage: at paper resolution (CVC, 2f7dc44, exact storage) the strain is tensile out to about 15 mm each side and its minima (-7.3e-5) lie at A and B, 23.0 mm below the fracture; under the paper's chain-rule storage 2.375 mm (gas_cvc_chain_rule)"
    profiles: { ci: { skip: "with l = 2 mm the damaged band spreads the dilation over ±5 mm: ε_v ≥ 0 along A-B" } }
  - name: "the water pressure along A-B peaks beside the fracture, 0.5-5 mm from it (constant volume)"
    kind: bounds
    expr: AB_pw_peak_offset_mm
    min: 0.5
    max: 5.0
    cases: [stiffness=infGPa-m]
    known_deviation: "Fig. 16b is not reproduced with the mass-conservative storage: at paper resolution (CVC, 2f7dc44, exact storage) p_w is highest on the fracture (0.25 mm, the first sample: 4.16 MPa against 3.34 at A); under the paper's chain-rule storage, which loses the water of fracturing elements, it peaks 0.75 mm beside it (gas_cvc_chain_rule)"
    profiles: { ci: { skip: "with l = 2 mm the water pressure peaks on the damaged band itself" } }
