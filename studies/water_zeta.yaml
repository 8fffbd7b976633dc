# Sect. 6.1.2, the RFC's ζ (Eq. 49): ζ = 1 and 0.1 under (σ_v, σ_h) = (3,5) and (5,7) MPa
# (MODEL.md, case 4). Both fractures run horizontally, so the fine band is MODEL.md's
# 10.25 mm one of the isotropic studies (y = 19.875 to 30.125 mm), not the 30.25 mm band
# that water_anisotropic_rfc needs for (7,5): a third of the elements, and on the ci mesh
# the d ≥ 0.1 region stays within 4.1 mm of mid-height. `--profile ci`: 1 mm mesh, 1000 s.
#
# The phase field has a small viscosity, η = 1 s (`fracture.viscosity`; the paper's model
# has none). Without it the (5,7), ζ = 0.1 case on the ci mesh approaches the onset of
# unstable growth at 528 s through ever smaller converged steps and runs for over 10
# minutes (README, "Known limitations"); with it the whole study takes 47 s. η = 1 s is
# small here: on water_isotropic_rfc's ci profile it moves the peaks by less than
# 0.001 MPa and leaves lengths, steps and checks unchanged, while η = 5 s already shifts
# the σ0 = 7 MPa peak by 0.15 MPa (8.78 → 8.92 MPa).
name: water_zeta
description: Sect. 6.1.2, RFC with ζ = 1 and 0.1 under (3,5) and (5,7) MPa.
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
  fracture: { criterion: rankine, sigma_cr: "0.5 MPa", zeta: 1.0, length: "0.5 mm", viscosity: "1 s" }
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
    - { label: "5-7", set: { initial.sigma_v: "5 MPa", initial.sigma_h: "7 MPa" } }
  grid:
    fracture.zeta: [1.0, 0.1]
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
  - name: "(3,5): ζ = 0.1 gives a shorter fracture at 1000 s (a smaller driving force above the threshold)"
    kind: monotonic
    x: zeta
    y: fracture_length_mm_at_1000s
    direction: increasing
    where: { label: "3-5" }
  - name: "(3,5): ζ = 0.1 gives a narrower band"
    kind: monotonic
    x: zeta
    y: band_width_mm
    direction: increasing
    where: { label: "3-5" }
  - name: "(3,5): the ζ = 1 fracture is never shorter than the ζ = 0.1 one"
    kind: ordering
    series: fracture_length_mm
    higher: 3-5_zeta=1.0
    lower: 3-5_zeta=0.1
    monotone: true
  - name: "(5,7): the ζ = 1 fracture is never shorter than the ζ = 0.1 one"
    kind: ordering
    series: fracture_length_mm
    higher: 5-7_zeta=1.0
    lower: 5-7_zeta=0.1
    monotone: true
  - name: "(5,7): damage grows more slowly with ζ = 0.1 (largest d never above the ζ = 1 case's)"
    kind: ordering
    series: max_d
    higher: 5-7_zeta=1.0
    lower: 5-7_zeta=0.1
    monotone: true
