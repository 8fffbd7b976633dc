# Verification of the two-phase (water + gas) model (issue #15), two cases:
#
# column: helium pushed into a water-filled rigid column, the 1-D problem of
#   `src/verify/two_phase_1d.rs`. L = 50 mm, φ = 0.3, k = 1e-15 m², P_e = 0.2 MPa,
#   m = 0.45, power-law gas permeability; initially p_w = 1 MPa, p_g = 1.05 MPa; p_g held
#   at 1.5 MPa at x = 0 (no water flow there), p_w = 1 MPa and p_g = 1.05 MPa at x = L.
#   Rigid: all four sides on rollers, E = 1e15 Pa, one element high. The independent
#   finite-volume reference (800 cells, 0.1 s steps, itself accurate to about 2e-4 in
#   S_w and 150 Pa) gives at 400 s: S_w(L/4) = 0.7934, S_w(L/2) = 0.8548,
#   p_g(L/4) = 1.4360 MPa, p_g(L/2) = 1.3187 MPa. The finite-element model converges to
#   it at first order (tests/two_phase.rs: max |ΔS_w| over the column 2.7e-2 on 100
#   elements, 1.5e-2 on 200; max |Δp_g| 20 and 11 kPa); the checks hold the monitors to
#   the 100-element maxima, 0.03 in S_w and 0.02 MPa in p_g.
#
# injection: Sect. 6.2 on a coarse mesh (1.25 mm in the band): helium injected at
#   0.001 kg/(m³ s) into a 3.75 × 2.5 mm zone of 10 Pa entry value in clay of 18 MPa,
#   σ0 = 5.8 MPa, both fluids leaving through the Eq. 69 right side, GFC, to 2000 s. The
#   checks: each fluid's balance (injected = stored change + outflow) to 1e-6 in every
#   step, the gas pressure rising in the zone, and the clay fracturing. The history is
#   kept monotone within a step (`solver.monotone_history`): without it the staggered
#   iteration cycles once the zone fails. The gas pressure must stay physical: no node
#   more than 0.15 MPa below the initial 1.05 MPa, none above 1.1 × the injection
#   zone's highest mean. Newton rejects a state with p_g ≤ 0 (the step is then retried
#   from the last accepted state): a run of this case with its steps crossing the zone's
#   failure as 846 → 946 s converged from the extrapolated start to p_g = −58 MPa at
#   the slot's edge before that, and ended with −127 MPa at nodes re-filled by water.
#
# Run: cargo run --release -- run studies/verify_two_phase.yaml
name: verify_two_phase
description: Two-phase flow against a 1-D finite-volume reference, and both fluids' balances under gas injection.
base:
  geometry: { width: "50 mm", height: "0.5 mm" }
  mesh:
    x: [{ length: "50 mm", size: "0.25 mm" }]
    y: [{ length: "0.5 mm", size: "0.5 mm" }]
  materials:
    sand: { young: "1e15 Pa", poisson: 0.0, porosity: 0.3, permeability: "1e-15 m^2", entry_value: "0.2 MPa" }
  default_material: sand
  flow: two_phase
  zones: {}
  initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "0 Pa", sigma_h: "0 Pa" }
  boundaries:
    left: { mechanical: symmetry, gas: { kind: pressure, pressure: "1.5 MPa" } }
    right:
      mechanical: symmetry
      flow: { kind: pressure, pressure: "1 MPa" }
      gas: { kind: pressure, pressure: "1.05 MPa" }
    top: { mechanical: symmetry }
    bottom: { mechanical: symmetry }
  hydraulics: { porosity_update: false, permeability: constant, fracture: none }
  fracture: null
  solver: { monotone_history: true }
  time: { end: "400 s", dt0: "1 s", dt_max: "1 s" }
  outputs:
    monitors:
      quarter: ["12.5 mm", "0.25 mm"]
      half: ["25 mm", "0.25 mm"]
metrics:
  times: ["400 s"]
sweep:
  cases:
    - { label: column, set: {} }
    - label: injection
      set:
        geometry: { width: "25 mm", height: "50 mm" }
        mesh:
          x: [{ length: "25 mm", size: "1.25 mm" }]
          y:
            - { length: "20 mm", size: "2.5 mm" }
            - { length: "10 mm", size: "1.25 mm" }
            - { length: "20 mm", size: "2.5 mm" }
        materials:
          clay: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }
          slot: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2", entry_value: "10 Pa" }
        default_material: clay
        zones:
          injection: { kind: injection, fluid: gas, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"], rate: "0.001 kg/(m^3 s)" }
          slot: { kind: material, material: slot, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"] }
        initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "5.8 MPa", sigma_h: "5.8 MPa" }
        boundaries:
          left: { mechanical: symmetry }
          right: { mechanical: confining, flow: outflow, gas: outflow }
          top: { mechanical: confining }
          bottom: { mechanical: confining }
          fixed_points: [{ corner: bottom_left, direction: y }]
        hydraulics: { fracture: multiplier, multiplier: 10 }
        fracture: { criterion: griffith, gc: "1 J/m^2", length: "2.5 mm" }
        time: { end: "2000 s", dt0: "5 s", dt_max: "100 s" }
        outputs:
          monitors:
            slot: ["1.25 mm", "25 mm"]
profiles:
  # 100 elements along the column; the injection case is coarse already.
  ci:
    "mesh.x[0].size": "0.5 mm"
checks:
  - name: "column: S_w at L/4 matches the reference 0.7934 within 0.03"
    kind: bounds
    expr: "quarter_sw_at_400s - 0.7934"
    min: -0.03
    max: 0.03
    cases: [column]
  - name: "column: S_w at L/2 matches the reference 0.8548 within 0.03"
    kind: bounds
    expr: "half_sw_at_400s - 0.8548"
    min: -0.03
    max: 0.03
    cases: [column]
  - name: "column: p_g at L/4 matches the reference 1.4360 MPa within 0.02 MPa"
    kind: bounds
    expr: "quarter_pg_mpa_at_400s - 1.4360"
    min: -0.02
    max: 0.02
    cases: [column]
  - name: "column: p_g at L/2 matches the reference 1.3187 MPa within 0.02 MPa"
    kind: bounds
    expr: "half_pg_mpa_at_400s - 1.3187"
    min: -0.02
    max: 0.02
    cases: [column]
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
  - name: "injection: the gas pressure in the zone rises above 2 MPa by 400 s"
    kind: bounds
    expr: pg_inj_mpa_at_400s
    min: 2.0
    cases: [injection]
  - name: "injection: the gas pressure fractures the clay"
    kind: bounds
    expr: fracture_length_mm
    min: 1.0
    cases: [injection]
  - name: "column: the gas pressure stays above 1 MPa (its least held value is 1.05 MPa; a consistent saturation storage drove it to -1.4 MPa)"
    kind: bounds
    expr: pg_min_mpa
    min: 1.0
    cases: [column]
  - name: "column: p_g never exceeds its highest imposed value, 1.5 MPa (within 1 kPa)"
    kind: bounds
    expr: "pg_max_mpa - 1.5"
    max: 0.001
    cases: [column]
  - name: "injection: no node's gas pressure falls more than 0.15 MPa below the initial 1.05 MPa"
    kind: bounds
    expr: pg_min_mpa
    min: 0.9
    cases: [injection]
  - name: "injection: no node's gas pressure exceeds 1.1 x the zone's highest (where the gas enters)"
    kind: bounds
    expr: "pg_max_mpa - 1.1 * pg_inj_max_mpa"
    max: 0.0
    cases: [injection]
