# Sensitivity of the (7,5) case of `water_anisotropic_rfc` to the injection rate: ten
# times the paper's (3 kg/(m^3 s)), run to 400 s, the mass injected by 4000 s at the
# paper's rate. It tests the README's explanation of the (7,5) peak ("Known limitations"):
# with the slot's pressure confined ten times better than the paper's parameters give, the
# slot cracks along its length first and the fracture then turns vertical from its end,
# at the paper's 8.5 MPa. A departure from the paper's set-up, not a reading of it.
# Paper resolution by default (about 45 minutes). `--profile ci` (about 2 minutes) keeps
# h = 0.25 mm where the slot's stress and the vertical fracture's onset are decided
# (x < 4 mm, |y - 25 mm| < 2.125 mm), 0.5 mm along the fracture's path (5 mm further up
# and down) and graded to 2 mm beyond, to 200 s. The 1 mm mesh of the other ci profiles
# cannot resolve the slot: there the fracture stays horizontal. Measured on this ci mesh:
# peaks 8.1710 MPa at 9.41 s and 8.5499 MPa at 26.17 s, against 8.1708 and 8.5498 MPa at
# the same times on the paper's mesh.
name: water_75_rate_x10
description: (7,5) RFC with ten times the injection rate.
base:
  geometry: { width: "25 mm", height: "50 mm" }
  mesh:
    x: [{ length: "25 mm", size: "0.25 mm" }]
    y:
      - { length: "9.875 mm", size: "2 mm", grade_to: "0.25 mm" }
      - { length: "30.25 mm", size: "0.25 mm" }
      - { length: "9.875 mm", size: "0.25 mm", grade_to: "2 mm" }
  materials:
    clay: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }
  default_material: clay
  flow: water
  zones:
    injection: { kind: injection, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"], rate: "3 kg/(m^3 s)" }
  initial: { pw: "1 MPa", sigma_v: "7 MPa", sigma_h: "5 MPa" }
  boundaries:
    left: { mechanical: symmetry, flow: no_flow }
    right: { mechanical: confining, flow: drained }
    top: { mechanical: confining, flow: drained }
    bottom: { mechanical: confining, flow: drained }
    fixed_points: [{ corner: bottom_left, direction: y }]
  # A shut crack keeps a 1 µm hydraulic aperture (Eq. 57 gives none): without it the
  # fracture could not drain through its mouth at the drained side (see README, breakthrough).
  hydraulics: { residual_aperture: "1e-6 m" }
  fracture: { criterion: rankine, sigma_cr: "0.5 MPa", zeta: 1.0, length: "0.5 mm" }
  # At paper resolution the (7,5) vertical fracture brings the staggered iteration into
  # two-cycles (max|Δd| ≈ 1e-4 to 1e-3 repeating) from about 1870 s on. Cutting the step
  # ended each one only below 0.5 s (2000 s were left after 55 minutes); switching to a
  # monotone history only at the cap (an option since removed) held the step at 0.9 s
  # with 53 iterations each. So the history is monotone over every step's iterations,
  # and d cannot cycle.
  solver: { monotone_history: true }
  time: { end: "400 s", dt0: "0.1 s", dt_min: "1e-4 s", dt_max: "5 s" }
  outputs:
    fields_at: ["30 s", "40 s", "50 s", "60 s", "100 s", "200 s"]
metrics:
  times: ["100 s", "200 s"]
sweep:
  cases:
    - { label: "7-5", set: {} }
profiles:
  ci:
    mesh:
      x:
        - { length: "4 mm", size: "0.25 mm" }
        - { length: "21 mm", size: "0.25 mm", grade_to: "2 mm" }
      y:
        - { length: "17.875 mm", size: "2 mm", grade_to: "0.5 mm" }
        - { length: "5 mm", size: "0.5 mm" }
        - { length: "4.25 mm", size: "0.25 mm" }
        - { length: "5 mm", size: "0.5 mm" }
        - { length: "17.875 mm", size: "0.5 mm", grade_to: "2 mm" }
    time.end: "200 s"
    "outputs.fields_at": ["30 s", "60 s", "100 s"]
checks:
  - name: "vertical fracture at the end"
    kind: equals
    column: orientation
    value: vertical
  - name: "the highest (second) peak within 0.3 MPa of the paper's 8.5 MPa"
    kind: bounds
    expr: "peak2_mpa - 8.5"
    min: -0.3
    max: 0.3
  - name: "once vertical the pressure at 200 s is nearer pw0 + σ_h + σ_cr than pw0 + σ_v + σ_cr"
    kind: bounds
    expr: "p_inj_mpa_at_200s - 1 - 0.5 - (7 + 5) / 2"
    max: 0.0
