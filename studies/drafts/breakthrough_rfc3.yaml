# DRAFT (issue #5), not run by CI (7 min): the breakthrough of the RFC σ0 = 3 MPa case of
# water_isotropic_rfc on a 0.5 mm mesh (l = 1 mm) run to 9000 s. It used to fail where
# its fracture came within about a millimetre of the drained right side (t = 3917 s,
# 23.75 mm: staggered cap at the minimum step; Newton wandering at relative flow
# residuals of 0.6-1.0 on the way there). With the 1 µm residual aperture and the
# minimum-step rules of the staggered scheme (6× cap, history kept over the iterations)
# it runs through: the fracture reaches the side at t = 3769 s and the injection
# pressure falls from 4.39 to 2.27 MPa within 0.3 s, then to 1.27 MPa at 4000 s and
# 1.34 MPa at 9000 s (266 steps, 38 rejected, 410 s wall). Run:
#   cargo run --release -- run studies/drafts/breakthrough_rfc3.yaml --profile ci
name: breakthrough_rfc3
description: Breakthrough of the RFC σ0 = 3 MPa case (0.5 mm mesh, to 9000 s).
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
  time: { end: "5000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s" }
  outputs:
    fields_at: ["2000 s", "4000 s"]
metrics:
  times: ["1000 s", "2000 s", "4000 s"]
sweep:
  zip:
    initial.sigma_v: ["3 MPa"]
    initial.sigma_h: ["3 MPa"]
profiles:
  ci:
    "mesh.x[0].size": "0.5 mm"
    "mesh.y[0].size": "2 mm"
    "mesh.y[0].grade_to": "0.5 mm"
    "mesh.y[1].size": "0.5 mm"
    "mesh.y[2].size": "0.5 mm"
    "mesh.y[2].grade_to": "2 mm"
    fracture.length: "1 mm"
    time.end: "9000 s"
    "outputs.fields_at": ["500 s"]
