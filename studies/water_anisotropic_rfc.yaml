# Sect. 6.1.2: water injection under anisotropic initial stress with the RFC (MODEL.md,
# case 3). The (7,5) fracture turns vertical, so that case has a 30.25 mm fine band
# (y = 9.875 to 40.125 mm). The four with σ_h > σ_v run horizontally and keep MODEL.md's
# 10.25 mm band (y = 19.875 to 30.125 mm) of the isotropic studies: a third of the
# elements. On the ci mesh the choice of band moved the horizontal cases' summaries by
# less than 3e-4 relative (water_zeta, where both were run). `--profile ci`: 1 mm mesh,
# l = 2 mm, 1000 s.
name: water_anisotropic_rfc
description: Sect. 6.1.2, RFC, (σ_v, σ_h) = (3,5), (4,5), (5,6), (5,7), (7,5) MPa.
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
  default_material: clay
  flow: water
  zones:
    injection: { kind: injection, x: ["0 mm", "3 mm"], y: ["24.875 mm", "25.125 mm"], rate: "0.3 kg/(m^3 s)" }
  initial: { pw: "1 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }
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
  # Steps shrink where p_inj turns, so that the summary's peaks are resolved in time
  # (README, "Resolved peaks"; the ci profile keeps the sampled steps).
  time: { end: "4000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s", max_pressure_turn: "0.04 MPa", min_turn_step: "0.1 s" }
  outputs:
    fields_at: ["2000 s"]
metrics:
  times: ["1000 s", "2000 s"]
sweep:
  cases:
    - { label: "3-5", set: { initial.sigma_v: "3 MPa", initial.sigma_h: "5 MPa" } }
    - { label: "4-5", set: { initial.sigma_v: "4 MPa", initial.sigma_h: "5 MPa" } }
    - { label: "5-6", set: { initial.sigma_v: "5 MPa", initial.sigma_h: "6 MPa" } }
    - { label: "5-7", set: { initial.sigma_v: "5 MPa", initial.sigma_h: "7 MPa" } }
    - label: "7-5"
      set:
        initial.sigma_v: "7 MPa"
        initial.sigma_h: "5 MPa"
        "mesh.y[0].length": "9.875 mm"
        "mesh.y[1].length": "30.25 mm"
        "mesh.y[2].length": "9.875 mm"
profiles:
  ci:
    "mesh.x[0].size": "1 mm"
    "mesh.y[0].size": "4 mm"
    "mesh.y[0].grade_to": "1 mm"
    "mesh.y[1].size": "1 mm"
    "mesh.y[2].size": "1 mm"
    "mesh.y[2].grade_to": "4 mm"
    fracture.length: "2 mm"
    time.end: "1000 s"
    # The ci steps sample the peaks as they land (no turn limit): its checks were set on
    # those, and on the 1 mm mesh a resolved onset overshoots (README, "Resolved peaks").
    time.max_pressure_turn: null
    time.min_turn_step: null
    "outputs.fields_at": ["500 s"]
checks:
  - name: "σ_h > σ_v: peak within 0.3 MPa of pw0 + σ_v + σ_cr, the horizontal slot opening against σ_v"
    kind: bounds
    expr: "peak1_mpa - 1 - sigma_v_mpa - 0.5"
    min: -0.3
    max: 0.3
    cases: ["3-5", "4-5", "5-6", "5-7"]
    # On the 1 mm ci mesh the 0.25 mm slot lies inside one row of elements, whose stress
    # at the slot end is smoothed over 1 mm, so the threshold is reached at a higher
    # pressure (0.34-0.38 MPa above it).
    profiles: { ci: { max: 0.5 } }
  # (7,5): the paper's curve peaks "as high as 8.5 MPa" = pw0 + σ_v + σ_cr. Here the
  # injection zone's σ'_xx reaches σ_cr (p ≈ 7.8 MPa) before its σ'_yy would (≈ 8.4), so
  # the zone fails vertically first; the peak is 8.30 MPa on the ci mesh and 8.15 at
  # paper resolution (README, "Known limitations"), with the paper's stated rate and
  # permeability (MODEL.md). As decided in issue #19, the checks state the physics: the
  # peak lies between the vertical-opening level pw0 + σ_h + σ_cr and the horizontal one
  # pw0 + σ_v + σ_cr (as a fraction of the way from the first to the second), and the
  # pressure then falls by at least 0.5 MPa as the fracture opens against σ_h. The
  # paper's 8.5 MPa is reproduced with ten times the rate (studies/water_75_rate_x10.yaml).
  - name: "(7,5): the peak lies between pw0 + σ_h + σ_cr and pw0 + σ_v + σ_cr"
    kind: bounds
    expr: "(peak1_mpa - 1 - 0.5 - sigma_h_mpa) / (sigma_v_mpa - sigma_h_mpa)"
    min: 0.0
    max: 1.0
    cases: ["7-5"]
  - name: "(7,5): the pressure falls by at least 0.5 MPa after the peak"
    kind: bounds
    expr: "peak1_mpa - p_inj_mpa_end"
    min: 0.5
    cases: ["7-5"]
  - name: horizontal fracture when σ_h > σ_v (perpendicular to the least principal stress)
    kind: equals
    column: orientation
    value: horizontal
    cases: ["3-5", "4-5", "5-6", "5-7"]
  - name: vertical fracture for (7,5)
    kind: equals
    column: orientation
    value: vertical
    cases: ["7-5"]
  - name: "(7,5): once vertical the fracture opens against σ_h: the pressure at 2000 s is nearer pw0 + σ_h + σ_cr than pw0 + σ_v + σ_cr (the paper's decline after the peak)"
    kind: bounds
    expr: "p_inj_mpa_at_2000s - 1 - 0.5 - (sigma_v_mpa + sigma_h_mpa) / 2"
    max: 0.0
    cases: ["7-5"]
    profiles: { ci: { expr: "p_inj_mpa_at_1000s - 1 - 0.5 - (sigma_v_mpa + sigma_h_mpa) / 2" } }
  - name: "at σ_v = 5 MPa the propagation pressure hardly depends on σ_h (within 0.3 MPa per MPa of σ_h)"
    kind: slope
    x: sigma_h_mpa
    y: p_inj_mpa_at_1000s
    expected: 0.0
    tolerance: 0.3
    cases: ["5-6", "5-7"]
  - name: the propagation pressure follows σ_v at σ_h = 5 MPa (slope 1 ± 0.15)
    kind: slope
    x: sigma_v_mpa
    y: peak1_mpa
    expected: 1.0
    tolerance: 0.15
    cases: ["3-5", "4-5"]
