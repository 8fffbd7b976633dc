# DRAFT (issue #34, Deliver 7): the order of mesh convergence of the σ0 = 5 MPa RFC case,
# which two meshes cannot give. `mesh_convergence_rfc` compares the paper mesh (h = 0.25 mm,
# l = 0.5 mm) with h/2, and h/4 there would be 140 800 elements. Here the phase-field
# length is that of the ci profiles, l = 2 mm, on the ci mesh (h = 1 mm in the band) and
# with every size divided by 2, 4 and 8 (h = l/2 down to l/16), to 1 000 s. With
# three successive meshes the observed order of a quantity f is
# log2((f_h − f_h/2) / (f_h/2 − f_h/4)). refine = 1 and 2 are `mesh_convergence_rfc`'s ci
# cases; refine = 8 (46 400 elements) takes about 1.5 h of a core. The figures and orders
# are in the README's limitations and docs/departures.md; the results in
# results/mesh_order_rfc/.
# Try: cargo run --release -- run studies/drafts/mesh_order_rfc.yaml --jobs 2
name: mesh_order_rfc
description: Sect. 6.1.1, RFC, σ0 = 5 MPa, l = 2 mm, on the ci mesh and with every size divided by 2, 4 and 8.
base:
  geometry: { width: "25 mm", height: "50 mm" }
  mesh:
    x: [{ length: "25 mm", size: "1 mm" }]
    y:
      - { length: "19.875 mm", size: "4 mm", grade_to: "1 mm" }
      - { length: "10.25 mm", size: "1 mm" }
      - { length: "19.875 mm", size: "1 mm", grade_to: "4 mm" }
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
  hydraulics: { residual_aperture: "1e-6 m" }
  fracture: { criterion: rankine, sigma_cr: "0.5 MPa", zeta: 1.0, length: "2 mm" }
  time: { end: "1000 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "50 s", max_pressure_turn: "0.04 MPa", min_turn_step: "0.1 s" }
  outputs:
    fields_at: ["500 s"]
metrics:
  times: ["1000 s", "2000 s", "4000 s"]
sweep:
  grid:
    mesh.refine: [1, 2, 4, 8]
checks:
  - name: on each mesh the fracture runs horizontally (isotropic stress, horizontal slot)
    kind: equals
    column: orientation
    value: horizontal
