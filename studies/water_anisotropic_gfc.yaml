# Sect. 6.1.2 with the GFC (Eq. 40) under (σ_v, σ_h) = (3,5) and (5,7) MPa: the spurious
# damage under fully compressive stress that the paper derives in Sect. 3.3 (MODEL.md,
# case 3). For (3,5), σ_h/σ_v > (1−ν)/ν = 1.5, so ε̃ has a tensile principal value and the
# energy criterion damages the clay everywhere at the first step: from the initial strain
# alone d = H/(1+H) with H = 2ψ⁺l/Gc, 0.084 for the paper's l = 0.5 mm and 0.27 for the ci
# profile's l = 2 mm; the softened clay then strains more and d settles higher (0.48 at
# 1 s on the ci mesh).
# `--profile ci`: 1 mm mesh, l = 2 mm, 1000 s.
name: water_anisotropic_gfc
description: Sect. 6.1.2 with the GFC (Gc = 1 J/m²) under (3,5) and (5,7) MPa.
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
  # Steps shrink where p_inj turns, so that the summary's peaks are resolved in time
  # (README, "Resolved peaks"; the ci profile keeps the sampled steps).
  time: { end: "4000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s", max_pressure_turn: "0.04 MPa", min_turn_step: "0.1 s" }
  outputs:
    fields_at: ["1 s", "2000 s"]
    # Far from the injection zone, to see the damage of the Poisson effect at t = 0+.
    monitors: { far: ["20 mm", "10 mm"] }
metrics:
  times: ["1 s", "1000 s", "2000 s"]
sweep:
  cases:
    - { label: "3-5", set: { initial.sigma_v: "3 MPa", initial.sigma_h: "5 MPa" } }
    - { label: "5-7", set: { initial.sigma_v: "5 MPa", initial.sigma_h: "7 MPa" } }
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
    "outputs.fields_at": ["1 s", "500 s"]
checks:
  - name: "(3,5): the GFC damages the clay far from the injection zone at the first step (d > 0.05)"
    kind: bounds
    expr: far_d_at_1s
    min: 0.05
    cases: ["3-5"]
  - name: "(5,7): no damage far from the injection zone at the first step (ε̃ fully compressive)"
    kind: bounds
    expr: far_d_at_1s
    max: 0.001
    cases: ["5-7"]
