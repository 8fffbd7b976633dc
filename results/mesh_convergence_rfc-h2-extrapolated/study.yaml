# Mesh convergence of Sect. 6.1.1's RFC case at σ0 = 5 MPa (issue #34, Deliver 7): the
# case of `water_isotropic_rfc` on its own mesh (h = 0.25 mm in the band, l = 0.5 mm) and
# with every element size halved (`mesh.refine: 2`, h = 0.125 mm, four times the elements), at
# the same phase-field length, so that the difference shows how far the paper-resolution
# results are from the mesh limit. The refined case takes hours of a core (README,
# limitations). The ci profile does the same on the 1 mm ci mesh with l = 2 mm.
name: mesh_convergence_rfc
description: Sect. 6.1.1, RFC, σ0 = 5 MPa on the paper mesh and on the mesh with every size halved.
base:
  geometry: { width: "25 mm", height: "50 mm" }
  mesh:
    x: [{ length: "25 mm", size: "0.25 mm" }]
    y:
      - { length: "19.875 mm", size: "2 mm", grade_to: "0.25 mm" }
      - { length: "10.25 mm", size: "0.25 mm" }
      - { length: "19.875 mm", size: "0.25 mm", grade_to: "2 mm" }
    refine: 1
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
    fields_at: ["500 s"]
metrics:
  times: ["1000 s", "2000 s", "4000 s"]
sweep:
  grid:
    mesh.refine: [1, 2]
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
    "outputs.fields_at": ["500 s"]
# The case's own checks are `water_isotropic_rfc`'s. What this study measures is the
# change with h, which the README reports: a bound on it would be a number chosen, not a
# claim of the paper. Measured on the ci profile: peak1 6.766 → 6.832 MPa, the
# propagation peak 6.875 → 6.933 MPa, L at 1000 s 4.5 → 4.75 mm.
checks:
  - name: on each mesh the fracture runs horizontally (isotropic stress, horizontal slot)
    kind: equals
    column: orientation
    value: horizontal
