# DRAFT: a notched plate pulled apart (pure mechanics, GFC): the smallest case that shows
# the staggered iteration crawling under unstable crack growth (README, "Known
# limitations"). Try: cargo run --release -- run studies/drafts/notch_gfc.yaml
name: notch_gfc
base:
  geometry: { width: "10 mm", height: "10 mm" }
  mesh:
    x: [{ length: "10 mm", size: "0.25 mm" }]
    y: [{ length: "10 mm", size: "0.25 mm" }]
  materials:
    clay: { young: "307 MPa", poisson: 0.3, porosity: 0.044, permeability: "3.4e-21 m^2" }
  default_material: clay
  flow: none
  zones:
    notch: { kind: damage, x: ["0 mm", "2 mm"], y: ["4.875 mm", "5.125 mm"] }
  initial: { pw: "0 MPa", sigma_v: "0 MPa", sigma_h: "0 MPa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: free }
    bottom: { mechanical: symmetry }
    top: { mechanical: { kind: displacement, rate: "1e-6 m" } }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm" }
  time: { end: "30 s", dt0: "0.5 s", dt_min: "1e-3 s", dt_max: "0.5 s", max_dd: 1.0 }
  solver: { max_staggered: 200 }
