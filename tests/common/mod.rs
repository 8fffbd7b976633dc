//! Case files shared by the integration tests.

/// Helium injected at 0.001 kg/(m³ s) into a slot of 10 Pa entry value on the paper's
/// domain at 1.25 mm (2.5 mm outside the band), outflow at the right side.
pub const GAS_INJECTION: &str = r#"
geometry: { width: "25 mm", height: "50 mm" }
mesh:
  x: [{ length: "25 mm", size: "1.25 mm" }]
  y:
    - { length: "20 mm", size: "2.5 mm" }
    - { length: "10 mm", size: "1.25 mm" }
    - { length: "20 mm", size: "2.5 mm" }
materials:
  clay: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }
  slot: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2", entry_value: "10 Pa" }
default_material: clay
flow: two_phase
zones:
  injection: { kind: injection, fluid: gas, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"], rate: "0.001 kg/(m^3 s)" }
  slot: { kind: material, material: slot, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"] }
initial: { pw: "1 MPa", pg: "1.05 MPa", sigma_v: "5.8 MPa", sigma_h: "5.8 MPa" }
boundaries:
  left: { mechanical: symmetry }
  right: { mechanical: confining, flow: outflow, gas: outflow }
  top: { mechanical: confining }
  bottom: { mechanical: confining }
  fixed_points: [{ corner: bottom_left, direction: y }]
hydraulics: { fracture: multiplier, multiplier: 10 }
fracture: { criterion: griffith, gc: "1 J/m^2", length: "2.5 mm" }
solver: { monotone_history: true }
time: { end: "2000 s", dt0: "5 s", dt_max: "100 s" }
"#;
