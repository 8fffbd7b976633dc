# Sensitivity of Sect. 6.2.2's constant-volume case (k_n = infinite of
# `gas_boundary_stiffness`) to the storage of a fracturing element (MODEL.md, "Decisions
# taken after the gas studies ran"). The paper writes the saturation change by the chain
# rule, φ ∂S/∂p_c ṗ_c (Eqs. 50-51, 65-66), although S also depends on d through the
# blended entry value (Eqs. 54, 58); that form does not store the change of S through d,
# so the water of an element that desaturates as it fractures vanishes (and the gas that
# takes its place appears). `two_phase.saturation_storage: chain_rule` reproduces that
# form; the bundled studies keep the mass-conservative default. The question is whether
# the paper's Fig. 16b (the volumetric strain compressive and the water pressure peaking
# beside the fracture, its "local consolidation") comes from that lost water: the checks
# state Fig. 16b's shape, and the water inventory says how much water the form loses.
# A departure from the model's default, not a reading of the paper's set-up.
# Paper resolution by default (one to two hours); `--profile ci` is a 1 mm mesh with
# l = 2 mm, as the gas studies' ci profiles.
name: gas_cvc_chain_rule
description: Sect. 6.2.2 constant volume (k_n = infinite) with the paper's chain-rule saturation storage.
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
  two_phase: { saturation_storage: chain_rule }
  zones:
    injection: { kind: injection, fluid: gas, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"], rate: "0.001 kg/(m^3 s)" }
    slot: { kind: material, material: slot, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"] }
  initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "5.8 MPa", sigma_h: "5.8 MPa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: { kind: confining, stiffness: infinite }, flow: outflow, gas: outflow }
    top: { mechanical: { kind: confining, stiffness: infinite } }
    bottom: { mechanical: { kind: confining, stiffness: infinite } }
    fixed_points: [{ corner: bottom_left, direction: y }]
  hydraulics: { fracture: multiplier, multiplier: 10 }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm" }
  solver: { monotone_history: true, rtol: 1e-9 }
  time: { end: "20000 s", dt0: "5 s", dt_max: "200 s" }
  outputs:
    monitors:
      A: ["5 mm", "50 mm"]
    profiles:
      AB: { from: ["5 mm", "50 mm"], to: ["5 mm", "0 mm"], points: 401 }
    fields_at: ["10000 s"]
metrics:
  times: ["10000 s", "20000 s"]
  prominence: "0.2 MPa"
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
  # The step balances hold the residual's own storage, which the chain rule changes as
  # well: they still close. The inventory (the fluids held, from the state alone) does not.
  - name: water balance closes to 1e-6 in every step
    kind: bounds
    expr: mass_error_max_water
    max: 0.000001
  - name: gas balance closes to 1e-6 in every step
    kind: bounds
    expr: mass_error_max_gas
    max: 0.000001
  - name: "the chain rule loses water: the domain holds less than what entered minus what left"
    kind: bounds
    expr: mass_inventory_gap_water_kg_per_m
    max: 0.0
  - name: "and the gas that takes its place is created: the domain holds more gas than injected minus outflow"
    kind: bounds
    expr: mass_inventory_gap_gas_kg_per_m
    min: 0.0
  - name: "no node's gas pressure falls more than 0.15 MPa below the initial 1.05 MPa"
    kind: bounds
    expr: pg_min_mpa
    min: 0.9
  - name: "no node's gas pressure exceeds 1.1 x the zone's highest (where the gas enters)"
    kind: bounds
    expr: "pg_max_mpa - 1.1 * pg_inj_max_mpa"
    max: 0.0
  - name: fractures run horizontally
    kind: equals
    column: orientation
    value: horizontal
  - name: the fracture is gas-filled where it crosses A-B (S_w < 0.2)
    kind: bounds
    expr: AB_sw_crack
    max: 0.2
  # Fig. 16b's shape along A-B at 20000 s.
  - name: the volumetric strain is tensile where the fracture crosses A-B
    kind: bounds
    expr: AB_ev_crack
    min: 0.0
  - name: a compressive minimum of the volumetric strain above the fracture
    kind: bounds
    expr: AB_ev_min_before
    max: 0.0
  - name: that minimum above the fracture lies within 5 mm of it
    kind: bounds
    expr: AB_ev_min_before_mm
    max: 5.0
  - name: a compressive minimum of the volumetric strain below the fracture
    kind: bounds
    expr: AB_ev_min_after
    max: 0.0
  - name: that minimum below the fracture lies within 5 mm of it
    kind: bounds
    expr: AB_ev_min_after_mm
    max: 5.0
  - name: the water pressure along A-B peaks beside the fracture, 0.5-5 mm from it
    kind: bounds
    expr: AB_pw_peak_offset_mm
    min: 0.5
    max: 5.0
