//! The two-phase (water + gas) model through the study layer: it reduces to the
//! single-phase model at full saturation, and a gas injection on a coarse paper mesh
//! conserves both fluids at every step.
//! Run: `cargo test --release --test two_phase`.

use bentofrac::case::build::build;
use bentofrac::model::hm::Balances;
use bentofrac::solver::staggered::Simulation;
use bentofrac::study::schema::CaseConfig;
use bentofrac::study::validate::validate;

fn simulation(yaml: &str) -> Simulation {
    let config: CaseConfig = serde_yaml::from_str(yaml).expect("case file");
    let spec = validate(&config).unwrap_or_else(|e| panic!("{e}"));
    build(&spec).expect("build").sim
}

/// Runs to `end`, returning the balances of every step.
fn run(sim: &mut Simulation, end: f64) -> Vec<Balances> {
    let mut out = Vec::new();
    while sim.state.t < end * (1.0 - 1e-12) {
        let (x0, d0) = (sim.state.x.clone(), sim.state.d.clone());
        let step = sim
            .advance(end)
            .unwrap_or_else(|e| panic!("t = {}: {e:?}", sim.state.t));
        let b = sim
            .hm
            .step(&x0, &sim.state.d, sim.state.t, step.dt)
            .with_start_damage(&d0)
            .balances(&sim.state.x);
        out.push(b);
    }
    out
}

/// The paper's domain on a 1.25 mm mesh (2.5 mm outside the band), with water injected
/// as in Sect. 6.1 and a GFC phase field; `flow`, `initial` and the side conditions are
/// filled in.
fn water_case(flow: &str, initial: &str, right: &str, top: &str) -> String {
    format!(
        r#"
geometry: {{ width: "25 mm", height: "50 mm" }}
mesh:
  x: [{{ length: "25 mm", size: "1.25 mm" }}]
  y:
    - {{ length: "20 mm", size: "2.5 mm" }}
    - {{ length: "10 mm", size: "1.25 mm" }}
    - {{ length: "20 mm", size: "2.5 mm" }}
materials:
  clay: {{ young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }}
default_material: clay
flow: {flow}
zones:
  injection: {{ kind: injection, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"], rate: "0.3 kg/(m^3 s)" }}
initial: {initial}
boundaries:
  left: {{ mechanical: symmetry }}
  right: {right}
  top: {top}
  bottom: {{ mechanical: confining, flow: drained }}
  fixed_points: [{{ corner: bottom_left, direction: y }}]
fracture: {{ criterion: griffith, gc: "1 J/m^2", length: "2.5 mm" }}
time: {{ end: "120 s", dt0: "5 s", dt_max: "20 s" }}
"#
    )
}

/// With the gas pressure 0.1 MPa below the water pressure (held at one side) the pores
/// stay full of water (p_c < 0: S_w = 1, dS_w/dp_c = 0) unless the water pressure drops
/// by that much, so π = p_w and the water balance of Eq. 65 is the single-phase one: the
/// same water pressures, displacements and phase field as `flow: water`, to the solver's
/// tolerance, while the gas pressure does not move.
#[test]
fn two_phase_at_full_saturation_reproduces_single_phase() {
    let drained = "{ mechanical: confining, flow: drained }";
    let water = water_case(
        "water",
        r#"{ pw: "1 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }"#,
        drained,
        drained,
    );
    let two = water_case(
        "two_phase",
        r#"{ pw: "1 MPa", pg: "0.9 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }"#,
        drained,
        "{ mechanical: confining, flow: drained, gas: drained }",
    );
    // Without the phase field: at a crack tip the dilatant suction lowers p_w by more
    // than 0.1 MPa and the clay desaturates (the two models then differ, as they should).
    let no_crack = |y: String| {
        y.replace(
            "fracture: { criterion: griffith, gc: \"1 J/m^2\", length: \"2.5 mm\" }",
            "",
        )
    };
    let (mut a, mut b) = (simulation(&no_crack(water)), simulation(&no_crack(two)));
    run(&mut a, 120.0);
    run(&mut b, 120.0);
    assert_eq!(a.state.t, b.state.t);
    let (ua, pa) = a.hm.split_state(&a.state.x);
    let (ub, pb) = b.hm.split_state(&b.state.x);
    let p_max = pa.iter().copied().fold(0.0, f64::max);
    assert!(p_max > 1.5e6, "the injection raised the pressure: {p_max}");
    assert!(a.state.d.iter().all(|&d| d == 0.0));
    let dp = pa.iter().zip(&pb).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let u_max = ua.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
    let du = ua
        .iter()
        .zip(&ub)
        .map(|(x, y)| (x[0] - y[0]).hypot(x[1] - y[1]))
        .fold(0.0, f64::max);
    let dd = a
        .state
        .d
        .iter()
        .zip(&b.state.d)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let pg = b.hm.gas_pressure(&b.state.x).unwrap();
    let dpg = pg.iter().map(|p| (p - 0.9e6).abs()).fold(0.0, f64::max);
    println!("max |Δpw| {dp:.3e} Pa of {p_max:.4e}, max |Δu| {du:.3e} of {u_max:.3e}, max |Δd| {dd:.3e}, max |pg − pg0| {dpg:.3e} Pa");
    assert!(dp <= 1e-6 * p_max, "water pressures differ by {dp} Pa");
    assert!(du <= 1e-6 * u_max, "displacements differ by {du} m");
    assert!(dd <= 1e-6, "phase fields differ by {dd}");
    assert!(dpg <= 1e-6 * 0.9e6, "the gas pressure moved by {dpg} Pa");
    assert!(b
        .hm
        .saturation(&b.state.x, &b.state.d)
        .unwrap()
        .iter()
        .all(|&s| s == 1.0));
}

/// Sect. 6.2 on a coarse mesh: gas injected into a zone of 10 Pa entry value in a matrix
/// of 18 MPa, both fluids leaving through the Eq. 69 right side. Each step's balance of
/// each fluid (injected = stored change + outflow) closes to 1e-6, the zone fills with
/// gas, and the gas pressure there rises.
#[test]
fn gas_injection_conserves_both_fluids() {
    let yaml = r#"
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
time: { end: "1000 s", dt0: "5 s", dt_max: "100 s" }
"#;
    let mut sim = simulation(yaml);
    let pg0 = sim.hm.max_gas_pressure(&sim.state.x).unwrap();
    let steps = run(&mut sim, 1000.0);
    let mut worst = [0.0f64; 2];
    for (i, b) in steps.iter().enumerate() {
        let (w, g) = (b.water.unwrap(), b.gas.unwrap());
        assert!(g.injected > 0.0);
        for (k, f) in [w, g].iter().enumerate() {
            worst[k] = worst[k].max(f.relative_error());
            assert!(f.relative_error() <= 1e-6, "step {i}: fluid {k}: {f:?}");
        }
    }
    let pg1 = sim.hm.max_gas_pressure(&sim.state.x).unwrap();
    let s = sim.hm.saturation(&sim.state.x, &sim.state.d).unwrap();
    let smin = s.iter().copied().fold(1.0, f64::min);
    println!(
        "{} steps; worst relative balance error water {:.2e}, gas {:.2e}; pg {:.4} → {:.4} MPa; min S_w {smin:.3e}",
        steps.len(),
        worst[0],
        worst[1],
        pg0 / 1e6,
        pg1 / 1e6
    );
    assert!(pg1 > pg0 + 0.1e6, "the injection raised the gas pressure: {pg1}");
    assert!(smin < 0.1, "the injection zone holds gas: min S_w = {smin}");
}
