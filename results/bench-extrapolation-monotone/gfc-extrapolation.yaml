# Bench variant (stop 48): studies/water_isotropic_gfc.yaml with `solver: { monotone_history: true, extrapolation: true }`; see results/bench-extrapolation-monotone/bench.csv.
# Sect. 6.1.1 with the Griffith-type criterion (GFC, Eq. 40): water injected into saturated
# bentonite under isotropic initial stress σ0 = 3, 5, 7 MPa (MODEL.md, case 1).
# Paper resolution by default (h = 0.25 mm in the band around mid-height, l = 0.5 mm);
# `--profile ci` is a 1 mm mesh with l = 2 mm to 1500 s (past the σ0 = 7 MPa propagation
# peak), too short for the breakthrough, whose checks it skips.
name: water_isotropic_gfc
description: Sect. 6.1.1, GFC (Gc = 1 J/m²), isotropic initial stress 3, 5, 7 MPa.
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
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm" }
  # d only grows over a step's iterations: with resolved peaks the σ0 = 3 MPa breakthrough
  # otherwise falls into staggered two-cycles at 2-20 ms steps (README, water_isotropic_gfc).
  solver: { monotone_history: true, extrapolation: true }
  # Steps shrink where p_inj turns, so that the summary's peaks are resolved in time
  # (README, "Resolved peaks"; the ci profile keeps the sampled steps).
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
    time.end: "1500 s"
    # The ci steps sample the peaks as they land (no turn limit): its checks were set on
    # those, and on the 1 mm mesh a resolved onset overshoots (README, "Resolved peaks").
    time.max_pressure_turn: null
    time.min_turn_step: null
    "outputs.fields_at": ["500 s"]
checks:
  # The paper's first peak is the failure of the injection zone, its second the propagation
  # peak. Where the failed zone's dilation does not outpace the injection (σ0 = 7 MPa; 5 MPa
  # with sampled steps) the pressure keeps rising past the failure (a shoulder), so the first
  # prominent peak (`peak1_mpa`) is the failure in one case and the propagation peak in
  # another. The checks use the measures that hold either way: `p_fail_mpa` (the highest
  # pressure up to the first d ≥ 0.9) and `p_prop_mpa` (the highest peak after it).
  - name: "the injection zone fails above pw0 + σ0 and within 1 MPa of it (GFC: the energy criterion fails it once its effective stress turns tensile)"
    kind: bounds
    expr: "excess_fail_mpa"
    min: 0.0
    max: 1.0
  - name: the failure pressure steps with σ0 (slope 1 ± 0.15)
    kind: slope
    x: sigma_v_mpa
    y: p_fail_mpa
    expected: 1.0
    tolerance: 0.15
  - name: the propagation peak steps with σ0 (slope 1 ± 0.15; the paper's curves after the second peak run about 2 MPa apart)
    kind: slope
    x: sigma_v_mpa
    y: p_prop_mpa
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
  - name: the σ0 = 3 MPa fracture reaches the drained right side before 5000 s (MODEL.md case 1)
    kind: bounds
    expr: boundary_reached_s
    min: 0
    max: 5000
    where: { sigma_v_mpa: 3 }
    profiles: { ci: { skip: "ci ends at 1500 s, before any breakthrough" } }
  - name: after breakthrough the σ0 = 3 MPa fracture drains, its pressure at the end below pw0 + σ0 (the paper's abrupt drop)
    kind: bounds
    expr: "p_inj_mpa_end - 1 - sigma_v_mpa"
    max: 0.0
    where: { sigma_v_mpa: 3 }
    profiles: { ci: { skip: "ci ends at 1500 s, before any breakthrough" } }
