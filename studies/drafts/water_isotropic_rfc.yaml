# DRAFT (issue #5): the paper's Sect. 6.1.1 RFC cases. Not yet runnable through crack
# initiation (README, "Known limitations"), so CI does not run it (it only runs
# studies/*.yaml). Try: cargo run --release -- run studies/drafts/water_isotropic_rfc.yaml --profile ci
name: water_isotropic_rfc
description: Sect. 6.1.1, RFC, isotropic initial stress 3, 5, 7 MPa.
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
  fracture: { criterion: rankine, sigma_cr: "0.5 MPa", zeta: 1.0, length: "0.5 mm" }
  time: { end: "5000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s" }
  outputs:
    fields_at: ["2000 s"]
metrics:
  times: ["2000 s"]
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
    "outputs.fields_at[0]": "500 s"
