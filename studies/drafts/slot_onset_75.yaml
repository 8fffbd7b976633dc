# DRAFT: the (7,5) injection slot before it cracks (README, "Known limitations"). The
# fracture criterion is switched off (σ_cr = 100 MPa) and the cut line `slot` samples
# pw and the effective stress of each element along the slot's row (y = 25 mm) at the
# `fields_at` times. Which of σ'_xx (vertical opening) and σ'_yy (horizontal opening)
# reaches σ_cr = 0.5 MPa first decides the orientation of the first crack. Cases: the
# paper's set-up, then one departure each: half the element size, steps of at most 1 s,
# no Eq. 68 stabilisation, a tenth of the permeability, ten times the injection rate.
# Try: cargo run --release -- run studies/drafts/slot_onset_75.yaml (about 3 minutes),
# then read <case>/profiles.csv.
name: slot_onset_75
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
  initial: { pw: "1 MPa", sigma_v: "7 MPa", sigma_h: "5 MPa" }
  boundaries:
    left: { mechanical: symmetry, flow: no_flow }
    right: { mechanical: confining, flow: drained }
    top: { mechanical: confining, flow: drained }
    bottom: { mechanical: confining, flow: drained }
    fixed_points: [{ corner: bottom_left, direction: y }]
  fracture: { criterion: rankine, sigma_cr: "100 MPa", zeta: 1.0, length: "0.5 mm" }
  # Stated so that the no_stabilisation case can override it.
  solver: { stabilisation: ppp }
  time: { end: "500 s", dt0: "1 s", dt_min: "1e-3 s", dt_max: "10 s" }
  outputs:
    fields_at: ["100 s", "200 s", "250 s", "300 s", "350 s", "400 s", "450 s"]
    profiles: { slot: { from: ["0.0625 mm", "25 mm"], to: ["3.9375 mm", "25 mm"], points: 32 } }
metrics:
  times: ["300 s"]
sweep:
  cases:
    - { label: paper, set: {} }
    - label: h_half
      set:
        "mesh.x[0].size": "0.125 mm"
        "mesh.y[0].grade_to": "0.125 mm"
        "mesh.y[1].size": "0.125 mm"
        "mesh.y[2].size": "0.125 mm"
        fracture.length: "0.25 mm"
    - { label: dt_1s, set: { time.dt_max: "1 s" } }
    - { label: no_stabilisation, set: { solver.stabilisation: none } }
    - { label: k_tenth, set: { materials.clay.permeability: "3.4e-22 m^2", time.end: "100 s", outputs.fields_at: ["10 s", "20 s", "40 s", "60 s", "80 s"] } }
    - { label: rate_x10, set: { zones.injection.rate: "3 kg/(m^3 s)", time.end: "50 s", time.dt_max: "1 s", outputs.fields_at: ["5 s", "8 s", "10 s", "12 s", "15 s", "20 s"] } }
