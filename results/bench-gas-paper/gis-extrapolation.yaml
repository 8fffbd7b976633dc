# Bench variant (stop 49): studies/gas_initial_stress.yaml with extrapolation: true added to its solver line; see results/bench-gas-paper/bench-extrapolation.csv.
# Bundled (issue #37): the ci profile passes every check (28; the second-peak slope is
# skipped at ci, 1.29 on the 1 mm mesh against 1.05 and 1.13 at paper resolution, MODEL.md).
# The committed paper-resolution results are the exact two-phase storage's (README,
# gas-driven studies). `--profile chain_rule` runs the paper's saturation storage at
# paper resolution.
# Sect. 6.2.1: helium injected into saturated bentonite under isotropic initial stress
# σ0 = 4.8, 5.8, 6.8 MPa, constant confining pressure (k_n = 0), GFC (MODEL.md case 5).
# Two-phase flow (water + gas): the injection zone (3 × 0.25 mm) has an entry value of
# 10 Pa against the clay's 18 MPa, a developed fracture 5 Pa; pw0 = 1 MPa, pg0 = 1.05 MPa;
# both fluids leave through the Eq. 69 right side, top and bottom are impermeable;
# fracture permeability k_f = 10 k_p. To 20000 s.
# Paper resolution by default (h = 0.25 mm in the band around mid-height, l = 0.5 mm);
# `--profile ci` is a 1 mm mesh with l = 2 mm, to the same end time.
# The peaks are those of the injection zone's mean gas pressure (`pg_peak1_mpa`,
# `pg_peak2_mpa`) with a prominence of at least 0.2 MPa: the first is the zone's failure,
# the second the peak before the fracture propagates; the smaller wiggles while a crack
# advances by one element are not the paper's peaks.
name: gas_initial_stress
description: Sect. 6.2.1, gas injection (GFC, k_f = 10 k_p), isotropic initial stress 4.8, 5.8, 6.8 MPa, constant confining pressure.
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
  two_phase: { saturation_storage: conservative }
  zones:
    injection: { kind: injection, fluid: gas, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"], rate: "0.001 kg/(m^3 s)" }
    slot: { kind: material, material: slot, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"] }
  initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "5.8 MPa", sigma_h: "5.8 MPa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: confining, flow: outflow, gas: outflow }
    top: { mechanical: confining }
    bottom: { mechanical: confining }
    fixed_points: [{ corner: bottom_left, direction: y }]
  hydraulics: { fracture: multiplier, multiplier: 10 }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm" }
  # Gas-driven fracture needs the monotone history (README, two-phase flow). rtol 1e-9:
  # with the default 1e-8 the water balance of the ci cases closed to 1.3e-6 at 24 s,
  # when hardly any water has moved yet (2.0e-8 with 1e-9).
  solver: { extrapolation: true, monotone_history: true, rtol: 1e-9 }
  time: { end: "20000 s", dt0: "5 s", dt_max: "200 s" }
  outputs:
    monitors:
      A: ["5 mm", "50 mm"]
    fields_at: ["10000 s"]
metrics:
  times: ["10000 s", "20000 s"]
  prominence: "0.2 MPa"
sweep:
  zip:
    initial.sigma_v: ["4.8 MPa", "5.8 MPa", "6.8 MPa"]
    initial.sigma_h: ["4.8 MPa", "5.8 MPa", "6.8 MPa"]
profiles:
  ci:
    "mesh.x[0].size": "1 mm"
    "mesh.y[0].size": "4 mm"
    "mesh.y[0].grade_to": "1 mm"
    "mesh.y[1].size": "1 mm"
    "mesh.y[2].size": "1 mm"
    "mesh.y[2].grade_to": "4 mm"
    fracture.length: "2 mm"
  # The paper's saturation storage (MODEL.md, "Decisions taken after the gas studies
  # ran"), at paper resolution: every Sect. 6.2.1 figure under both forms.
  chain_rule:
    two_phase.saturation_storage: chain_rule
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
    profiles: { chain_rule: { skip: "the chain rule does not store the saturation's change through d: its inventory gap is the water it loses (mass_inventory_gap_water_kg_per_m)" } }
  - name: "gas inventory closes against injected - outflow to 1e-6 at every step"
    kind: bounds
    expr: mass_inventory_error_max_gas
    max: 0.000001
    profiles: { chain_rule: { skip: "the chain rule does not store the saturation's change through d: its inventory gap is the gas it creates" } }
  - name: "no node's gas pressure falls more than 0.15 MPa below the initial 1.05 MPa"
    kind: bounds
    expr: pg_min_mpa
    min: 0.9
  - name: "no node's gas pressure exceeds 1.1 x the zone's highest (where the gas enters)"
    kind: bounds
    expr: "pg_max_mpa - 1.1 * pg_inj_max_mpa"
    max: 0.0
  - name: the second gas-pressure peak lies above pw0 + σ0 (MODEL.md case 5)
    kind: bounds
    expr: "pg_peak2_mpa - 1 - sigma_v_mpa"
    min: 0.0
  - name: the second gas-pressure peak steps with σ0 (slope 1 ± 0.15)
    kind: slope
    x: sigma_v_mpa
    y: pg_peak2_mpa
    expected: 1.0
    tolerance: 0.15
    profiles: { ci: { skip: "on the 1 mm mesh the slope is 1.29 (1.05 and 1.13 at paper resolution): MODEL.md, decisions after the gas studies" } }
  - name: a higher σ0 gives a shorter fracture at 20000 s
    kind: monotonic
    x: sigma_v_mpa
    y: fracture_length_mm_at_20000s
    direction: decreasing
  - name: under constant confining pressure the gas pressure falls after the second peak
    kind: bounds
    expr: "pg_inj_mpa_end - pg_peak2_mpa"
    max: 0.0
  - name: fractures run horizontally (isotropic stress, a horizontal slot)
    kind: equals
    column: orientation
    value: horizontal
