# Bench variant (stop 47): studies/water_isotropic_rfc.yaml with `solver: { extrapolation: true }`; see results/bench-extrapolation/bench.csv.
# Sect. 6.1.1 with the Rankine-type criterion (RFC, Eq. 49): water injected into saturated
# bentonite under isotropic initial stress σ0 = 3, 5, 7 MPa (MODEL.md, case 2).
# Paper resolution by default (h = 0.25 mm in the band around mid-height, l = 0.5 mm);
# `--profile ci` is a 1 mm mesh with l = 2 mm to 1000 s. Its σ0 = 3 MPa fracture is only
# 20.5 mm long at 5000 s (measured), so the breakthrough checks are skipped there;
# studies/drafts/breakthrough_rfc3.yaml runs the breakthrough on a 0.5 mm mesh (7 min).
name: water_isotropic_rfc
description: Sect. 6.1.1, RFC (σ_cr = 0.5 MPa, ζ = 1), isotropic initial stress 3, 5, 7 MPa.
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
  # Steps shrink where p_inj turns, so that the summary's peaks are resolved in time
  # (README, "Resolved peaks"; the ci profile keeps the sampled steps).
  solver: { extrapolation: true }
  time: { end: "5000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s", max_pressure_turn: "0.04 MPa", min_turn_step: "0.1 s" }
  outputs:
    fields_at: ["2000 s", "4000 s"]
metrics:
  times: ["1000 s", "2000 s", "4000 s"]
sweep:
  zip:
    initial.sigma_v: ["3 MPa", "5 MPa", "7 MPa"]
    initial.sigma_h: ["3 MPa", "5 MPa", "7 MPa"]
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
  - name: "peak within 0.3 MPa of pw0 + σ0 + σ_cr (RFC: the stress criterion fails the clay at σ_cr above the confinement)"
    kind: bounds
    expr: "peak1_mpa - 1 - sigma_v_mpa - 0.5"
    min: -0.3
    max: 0.3
  - name: peaks step with σ0 (slope 1 ± 0.15)
    kind: slope
    x: sigma_v_mpa
    y: peak1_mpa
    expected: 1.0
    tolerance: 0.15
  - name: a higher σ0 gives a shorter fracture at 1000 s
    kind: monotonic
    x: sigma_v_mpa
    y: fracture_length_mm_at_1000s
    direction: decreasing
  - name: the σ0 = 3 MPa fracture is never shorter than the 5 MPa one
    kind: ordering
    series: fracture_length_mm
    higher: sigma_v=3MPa_sigma_h=3MPa
    lower: sigma_v=5MPa_sigma_h=5MPa
  - name: fractures run horizontally (isotropic stress, the injection zone is a horizontal slot)
    kind: equals
    column: orientation
    value: horizontal
    where: { sigma_v_mpa: 3 }
  - name: the σ0 = 3 MPa fracture reaches the drained right side before 5000 s (paper, Sect. 6.1.1)
    kind: bounds
    expr: boundary_reached_s
    min: 0
    max: 5000
    where: { sigma_v_mpa: 3 }
    profiles: { ci: { skip: "ci ends at 1000 s, and its coarse fracture reaches only 20.5 mm by 5000 s" } }
  - name: after breakthrough the σ0 = 3 MPa fracture drains, its pressure below pw0 + σ0 at 4000 s (the paper's abrupt drop)
    kind: bounds
    expr: "p_inj_mpa_at_4000s - 1 - sigma_v_mpa"
    max: 0
    where: { sigma_v_mpa: 3 }
    profiles: { ci: { skip: "ci ends at 1000 s, before any breakthrough" } }
