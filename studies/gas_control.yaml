# MODEL.md case 8 (issue #16), the control the paper describes in Sect. 6.2: with the
# matrix entry value (18 MPa) in the injection zone the gas can hardly enter the pores
# there, so it adds little to the pore pressure π = p_g − S_w p_c the solid carries
# (Eq. 58), against the fracturing case's 10 Pa, where π ≈ p_g. σ0 = 5.8 MPa, constant
# confining pressure, otherwise as studies/gas_initial_stress.yaml. The zone's π
# is the series pi_inj_mpa (summary pi_inj_max_mpa).
# Paper resolution by default; `--profile ci` is a 1 mm mesh with l = 2 mm.
name: gas_control
description: MODEL.md case 8, gas injection at σ0 = 5.8 MPa with the injection zone's entry value at 10 Pa (fracturing) and at the matrix's 18 MPa (control).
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
    right: { mechanical: confining, flow: outflow, gas: outflow }
    top: { mechanical: confining }
    bottom: { mechanical: confining }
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
    fields_at: ["10000 s"]
metrics:
  times: ["10000 s", "20000 s"]
  prominence: "0.2 MPa"
sweep:
  cases:
    - { label: fracturing, set: { materials.slot.entry_value: "10 Pa" } }
    - { label: control, set: { materials.slot.entry_value: "18 MPa" } }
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
  - name: the fracturing case's second gas-pressure peak lies above pw0 + σ0 = 6.8 MPa
    kind: bounds
    expr: pg_peak2_mpa
    min: 6.8
    cases: [fracturing]
  - name: "the control zone's pore pressure stays below the fracturing zone's (500-20000 s)"
    kind: ordering
    series: pi_inj_mpa
    higher: fracturing
    lower: control
    from: 500
    to: 20000
  - name: the control's zone does not fracture by 20000 s
    kind: bounds
    expr: fracture_length_mm
    max: 0.0
    cases: [control]
  - name: "the control zone's pore pressure stays below pw0 + σ0 = 6.8 MPa, where the fracturing zone fails"
    kind: bounds
    expr: pi_inj_max_mpa
    max: 6.8
    cases: [control]
