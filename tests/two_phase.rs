//! The two-phase (water + gas) model through the study layer: it reduces to the
//! single-phase model at full saturation, and a gas injection on a coarse paper mesh
//! conserves both fluids at every step.
//! Run: `cargo test --release --test two_phase`.

mod common;

use bentofrac::case::build::build;
use bentofrac::case::inventory::{Counted, Inventory};
use bentofrac::model::hm::{Balances, FluidBalance};
use bentofrac::solver::simulation::Simulation;
use bentofrac::study::schema::CaseConfig;
use bentofrac::study::validate::validate;
use common::GAS_INJECTION;

fn simulation(yaml: &str) -> Simulation {
    let config: CaseConfig = serde_yaml::from_str(yaml).expect("case file");
    let spec = validate(&config).unwrap_or_else(|e| panic!("{e}"));
    build(&spec).expect("build").sim
}

/// Runs to `end`, returning the balances of every step.
fn run(sim: &mut Simulation, end: f64) -> Vec<Balances> {
    let mut out = Vec::new();
    while sim.state.t < end * (1.0 - 1e-12) {
        out.push(step(sim, end));
    }
    out
}

/// One accepted step towards `end`, and its balances.
fn step(sim: &mut Simulation, end: f64) -> Balances {
    let (x0, d0) = (sim.state.x.clone(), sim.state.d.clone());
    let step = sim
        .advance(end)
        .unwrap_or_else(|e| panic!("t = {}: {e:?}", sim.state.t));
    sim.hm
        .step(&x0, &sim.state.d, sim.state.t, step.dt)
        .with_start_damage(&d0)
        .balances(&sim.state.x)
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

/// [`water_case`] with `flow: water`, p_w0 = 1 MPa, σ0 = 5 MPa and drained sides.
fn drained_water_case() -> String {
    let drained = "{ mechanical: confining, flow: drained }";
    water_case(
        "water",
        r#"{ pw: "1 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }"#,
        drained,
        drained,
    )
}

/// With the gas pressure 0.1 MPa below the water pressure (held at one side) the pores
/// stay full of water (p_c < 0: S_w = 1, dS_w/dp_c = 0) unless the water pressure drops
/// by that much, so π = p_w and the water balance of Eq. 65 is the single-phase one: with
/// incompressible water, the same water pressures, displacements and phase field as
/// `flow: water`, to the solver's tolerance, while the gas pressure does not move. With
/// compressible water the two-phase storage is the exact change of φ S_w (1 + p_w/K_w),
/// which the single-phase rate form Δε_v + φ Δp_w/K_w approximates: they then differ by
/// the density change p_w/K_w of the water that the solid's volume change moves, so by
/// less than (largest pressure change / K_w) × the largest pressure.
#[test]
fn two_phase_at_full_saturation_reproduces_single_phase() {
    let drained = "{ mechanical: confining, flow: drained }";
    // Without the phase field: at a crack tip the dilatant suction lowers p_w by more
    // than 0.1 MPa and the clay desaturates (the two models then differ, as they should).
    let no_crack = |y: String| {
        y.replace(
            "fracture: { criterion: griffith, gc: \"1 J/m^2\", length: \"2.5 mm\" }",
            "",
        )
    };
    for (bulk, k_w) in [("1e20 Pa", 1e20), ("2.2 GPa", 2.2e9)] {
        let with_fluid = |y: String| format!("{}fluid: {{ bulk_modulus: \"{bulk}\" }}\n", no_crack(y));
        let water = drained_water_case();
        let two = water_case(
            "two_phase",
            r#"{ pw: "1 MPa", pg: "0.9 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }"#,
            drained,
            "{ mechanical: confining, flow: drained, gas: drained }",
        );
        let (mut a, mut b) = (simulation(&with_fluid(water)), simulation(&with_fluid(two)));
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
        println!(
            "K_w {bulk}: max |Δpw| {dp:.3e} Pa of {p_max:.4e}, max |Δu| {du:.3e} of {u_max:.3e}, \
             max |Δd| {dd:.3e}, max |pg − pg0| {dpg:.3e} Pa"
        );
        if k_w > 1e19 {
            assert!(dp <= 1e-6 * p_max, "water pressures differ by {dp} Pa");
            assert!(du <= 1e-6 * u_max, "displacements differ by {du} m");
        } else {
            let density_change = (p_max - 1e6) / k_w;
            assert!(dp <= density_change * p_max, "water pressures differ by {dp} Pa");
            assert!(du <= density_change * u_max, "displacements differ by {du} m");
        }
        assert!(dd <= 1e-6, "phase fields differ by {dd}");
        assert!(dpg <= 1e-6 * 0.9e6, "the gas pressure moved by {dpg} Pa");
        assert!(b
            .hm
            .saturation(&b.state.x, &b.state.d)
            .unwrap()
            .iter()
            .all(|&s| s == 1.0));
    }
}

/// Each fluid's inventory of `sim` (kept in step with it by [`Inventories::check`]).
struct Inventories {
    water: Inventory,
    gas: Inventory,
    totals: [FluidBalance; 2],
}

const WATER: Counted = Counted::Water { density: 1000.0 };

impl Inventories {
    fn new(sim: &Simulation) -> Self {
        let c = sim.hm.fluid_content(&sim.state.x, &sim.state.d).unwrap();
        Self {
            water: Inventory::new(&c, WATER),
            gas: Inventory::new(&c, Counted::Gas),
            totals: Default::default(),
        }
    }

    /// Adds a step's balances and checks the state after it.
    fn check(&mut self, sim: &Simulation, b: &Balances) {
        for (t, f) in self.totals.iter_mut().zip([b.water.unwrap(), b.gas.unwrap()]) {
            t.injected += f.injected;
            t.outflow += f.outflow;
        }
        let c = sim.hm.fluid_content(&sim.state.x, &sim.state.d).unwrap();
        self.water.check(&c, WATER, &self.totals[0]);
        self.gas.check(&c, Counted::Gas, &self.totals[1]);
    }
}

/// Sect. 6.2 on a coarse mesh: gas injected into a zone of 10 Pa entry value in a matrix
/// of 18 MPa, both fluids leaving through the Eq. 69 right side, to 2000 s, through the
/// zone's failure (about 900 s). Each step's balance of each fluid (injected = stored
/// change + outflow) closes to 1e-6, and so does each fluid's inventory (the mass held,
/// from the state alone, against what entered and left since t = 0) after every step; the
/// zone fills with gas, the gas pressure there rises and the clay fractures. With the history monotone within a step (`monotone_history`):
/// otherwise the staggered iteration cycles once the zone fails (d lowers the entry value,
/// the clay desaturates, π and with it the driving force change, and d falls back).
/// The gas pressure stays physical at every step: no node falls more than 0.15 MPa below
/// the initial 1.05 MPa (gas only enters; expanding pores may lower it a little), and no
/// node holds more than 1.1 × the highest gas pressure in the injection zone, where all
/// the gas enters. Before Newton rejected states with p_g ≤ 0, the step 846 → 946 s of
/// this run converged from its extrapolated start to p_g = −58 MPa at the slot's edge and
/// the field ended with −127 MPa at water-filled nodes and 27 MPa below the slot.
#[test]
fn gas_injection_conserves_both_fluids() {
    let mut sim = simulation(GAS_INJECTION);
    let pg0 = sim.hm.max_gas_pressure(&sim.state.x).unwrap();
    let zone: Vec<usize> = (0..sim.hm.dofs.n_nodes())
        .filter(|&n| {
            let [x, y] = sim.hm.setup.mesh.nodes()[n];
            x <= 3.75e-3 * (1.0 + 1e-9) && (23.75e-3 * (1.0 - 1e-9)..=26.25e-3 * (1.0 + 1e-9)).contains(&y)
        })
        .collect();
    assert_eq!(zone.len(), 4 * 3, "the zone's nodes");
    let (mut pg_low, mut pg_high) = (f64::INFINITY, 0.0f64);
    let mut steps = Vec::new();
    let mut inventories = Inventories::new(&sim);
    while sim.state.t < 2000.0 * (1.0 - 1e-12) {
        steps.push(step(&mut sim, 2000.0));
        inventories.check(&sim, steps.last().unwrap());
        let pg = sim.hm.gas_pressure(&sim.state.x).unwrap();
        let (low, high) = sim.hm.gas_pressure_range(&sim.state.x).unwrap();
        let zone_high = zone.iter().map(|&n| pg[n]).fold(0.0f64, f64::max);
        assert!(low >= 0.9e6, "t = {}: p_g fell to {low} Pa", sim.state.t);
        assert!(
            high <= 1.1 * zone_high,
            "t = {}: p_g reached {high} Pa outside the zone (zone {zone_high} Pa)",
            sim.state.t
        );
        pg_low = pg_low.min(low);
        pg_high = pg_high.max(high);
    }
    let mut worst = [0.0f64; 2];
    for (i, b) in steps.iter().enumerate() {
        let (w, g) = (b.water.unwrap(), b.gas.unwrap());
        assert!(g.injected > 0.0);
        for (k, f) in [w, g].iter().enumerate() {
            worst[k] = worst[k].max(f.relative_error());
            assert!(f.relative_error() <= 1e-6, "step {i}: fluid {k}: {f:?}");
        }
    }
    let (iw, ig) = (&inventories.water, &inventories.gas);
    println!(
        "inventory: water gap {:.3e} kg/m (largest relative {:.2e}), gas gap {:.3e} kg/m (largest relative {:.2e})",
        iw.gap,
        iw.max_relative_error.unwrap(),
        ig.gap,
        ig.max_relative_error.unwrap()
    );
    assert!(iw.max_relative_error.unwrap() <= 1e-6, "water inventory: {iw:?}");
    assert!(ig.max_relative_error.unwrap() <= 1e-6, "gas inventory: {ig:?}");
    let pg1 = sim.hm.max_gas_pressure(&sim.state.x).unwrap();
    let s = sim.hm.saturation(&sim.state.x, &sim.state.d).unwrap();
    let smin = s.iter().copied().fold(1.0, f64::min);
    println!(
        "{} steps; worst relative balance error water {:.2e}, gas {:.2e}; pg {:.4} → {:.4} MPa, \
         nodal range over the steps {:.4}–{:.4} MPa; min S_w {smin:.3e}",
        steps.len(),
        worst[0],
        worst[1],
        pg0 / 1e6,
        pg1 / 1e6,
        pg_low / 1e6,
        pg_high / 1e6
    );
    assert!(pg1 > pg0 + 0.1e6, "the injection raised the gas pressure: {pg1}");
    assert!(smin < 0.1, "the injection zone holds gas: min S_w = {smin}");
    let dmax = sim.state.d.iter().copied().fold(0.0, f64::max);
    assert!(dmax > 0.95, "the gas pressure fractured the clay: max d = {dmax}");
}

/// The same case with the paper's chain-rule storage (`saturation_storage: chain_rule`):
/// the step balances still close (they hold the residual's own storage), but the
/// inventory shows what that form does not store: water vanishes (a negative gap) and
/// gas appears (a positive one) as the zone and the clay beside it desaturate with d,
/// by far more than the 1e-6 the conservative storage closes to.
#[test]
fn the_chain_rule_storage_loses_water_that_the_inventory_finds() {
    let yaml = GAS_INJECTION.replace(
        "flow: two_phase\n",
        "flow: two_phase\ntwo_phase: { saturation_storage: chain_rule }\n",
    );
    assert_ne!(yaml, GAS_INJECTION);
    let mut sim = simulation(&yaml);
    let mut inventories = Inventories::new(&sim);
    let mut worst_step = 0.0f64;
    while sim.state.t < 2000.0 * (1.0 - 1e-12) {
        let b = step(&mut sim, 2000.0);
        worst_step = worst_step
            .max(b.water.unwrap().relative_error())
            .max(b.gas.unwrap().relative_error());
        inventories.check(&sim, &b);
    }
    let (iw, ig) = (&inventories.water, &inventories.gas);
    println!(
        "chain rule: worst step balance {worst_step:.2e}; inventory water gap {:.3e} kg/m ({:.2e}), gas gap {:.3e} kg/m ({:.2e})",
        iw.gap,
        iw.max_relative_error.unwrap(),
        ig.gap,
        ig.max_relative_error.unwrap()
    );
    assert!(worst_step <= 1e-6, "the step balances close: {worst_step}");
    assert!(
        iw.gap < 0.0 && iw.max_relative_error.unwrap() > 1e-3,
        "water vanished: {iw:?}"
    );
    assert!(
        ig.gap > 0.0 && ig.max_relative_error.unwrap() > 1e-3,
        "gas appeared: {ig:?}"
    );
}

/// The 1-D drainage problem of `verify::two_phase_1d` (helium pushed into a water-filled
/// column at 1.5 MPa, water leaving at the far end) as a case file: a rigid column (all
/// four sides on rollers, E = 1e15 Pa, one element high) of `elements` elements.
fn column_case(elements: usize, dt: &str) -> String {
    format!(
        r#"
geometry: {{ width: "50 mm", height: "0.5 mm" }}
mesh:
  x: [{{ length: "50 mm", size: "{h} mm" }}]
  y: [{{ length: "0.5 mm", size: "0.5 mm" }}]
materials:
  sand: {{ young: "1e15 Pa", poisson: 0.0, porosity: 0.3, permeability: "1e-15 m^2", entry_value: "0.2 MPa" }}
default_material: sand
flow: two_phase
initial: {{ pw: "1 MPa", pg: "1.05 MPa", sigma_v: "0 Pa", sigma_h: "0 Pa" }}
boundaries:
  left: {{ mechanical: symmetry, gas: {{ kind: pressure, pressure: "1.5 MPa" }} }}
  right:
    mechanical: symmetry
    flow: {{ kind: pressure, pressure: "1 MPa" }}
    gas: {{ kind: pressure, pressure: "1.05 MPa" }}
  top: {{ mechanical: symmetry }}
  bottom: {{ mechanical: symmetry }}
hydraulics: {{ porosity_update: false, permeability: constant, fracture: none }}
time: {{ end: "400 s", dt0: "{dt}", dt_max: "{dt}" }}
"#,
        h = 50.0 / elements as f64
    )
}

/// Errors of a finite-element run of the column against the reference profile.
struct ColumnErrors {
    s_w: f64,
    p_g: f64,
    p_w: f64,
    /// Position of S_w = 0.9 minus the reference's, m.
    front: f64,
    balance: f64,
}

fn column_errors(elements: usize, fv: &bentofrac::verify::two_phase_1d::Profile1d) -> ColumnErrors {
    use bentofrac::verify::two_phase_1d::{Field, EXAMPLE_END_TIME};
    let mut sim = simulation(&column_case(elements, "1 s"));
    let steps = run(&mut sim, EXAMPLE_END_TIME);
    let pg = sim.hm.gas_pressure(&sim.state.x).unwrap();
    let (_, pw) = sim.hm.split_state(&sim.state.x);
    let s = sim.hm.saturation(&sim.state.x, &sim.state.d).unwrap();
    let nodes = sim.hm.setup.mesh.nodes();
    let mut e = ColumnErrors {
        s_w: 0.0,
        p_g: 0.0,
        p_w: 0.0,
        front: 0.0,
        balance: 0.0,
    };
    for (i, p) in nodes.iter().enumerate() {
        e.s_w = e.s_w.max((s[i] - fv.at(Field::Sw, p[0])).abs());
        e.p_g = e.p_g.max((pg[i] - fv.at(Field::Pg, p[0])).abs());
        e.p_w = e.p_w.max((pw[i] - fv.at(Field::Pw, p[0])).abs());
    }
    let bottom: Vec<(f64, f64)> = nodes
        .iter()
        .zip(&s)
        .filter(|(p, _)| p[1] == 0.0)
        .map(|(p, &s)| (p[0], s))
        .collect();
    let front = bottom
        .windows(2)
        .find(|w| w[1].1 >= 0.9)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (0.9 - w[0].1) / (w[1].1 - w[0].1))
        .expect("a front");
    e.front = front - fv.front(0.9).unwrap();
    e.balance = steps
        .iter()
        .map(|b| b.water.unwrap().relative_error().max(b.gas.unwrap().relative_error()))
        .fold(0.0, f64::max);
    e
}

/// The finite-element model against the independent finite-volume reference (800 cells,
/// 0.1 s steps, its own error about 2e-4 in S_w and 150 Pa) at 400 s, on 100 and 200
/// elements with 1 s steps (halving the step changes nothing visible: 100 elements with
/// 0.5 s steps gave the same errors to two digits). Measured: max |ΔS_w| 2.72e-2 and
/// 1.44e-2, max |Δp_g| 20.2 and 10.8 kPa (of a 0.45 MPa drop), the front 0.66 and 0.34 mm
/// ahead: first-order convergence, as expected of the lumped storage at a sharp front.
/// The test asserts the convergence (the errors at least 1.6 times smaller on the finer
/// mesh), errors on the finer mesh within twice the ones measured, and every step's
/// balance of both fluids to 1e-6.
#[test]
fn one_d_drainage_converges_to_the_finite_volume_reference() {
    use bentofrac::verify::two_phase_1d::{solve, Column1d, EXAMPLE_END_TIME, REFERENCE_CELLS, REFERENCE_DT};
    let col = Column1d::example();
    let reference = solve(&col, REFERENCE_CELLS, &[EXAMPLE_END_TIME], REFERENCE_DT).expect("reference");
    let fv = reference.last().unwrap();
    let [coarse, fine] = [100, 200].map(|n| {
        let e = column_errors(n, fv);
        println!(
            "{n} elements: max |ΔS_w| {:.2e}, max |Δp_g| {:.0} Pa, max |Δp_w| {:.0} Pa, front {:+.3} mm, \
             worst balance {:.1e}",
            e.s_w,
            e.p_g,
            e.p_w,
            e.front * 1e3,
            e.balance
        );
        assert!(e.balance <= 1e-6, "{n} elements: balance {}", e.balance);
        e
    });
    assert!(coarse.s_w >= 1.6 * fine.s_w, "S_w does not converge");
    assert!(coarse.p_g >= 1.6 * fine.p_g, "p_g does not converge");
    assert!(
        coarse.front.abs() >= 1.6 * fine.front.abs(),
        "the front does not converge"
    );
    assert!(fine.s_w <= 0.03 && fine.p_g <= 22e3 && fine.front.abs() <= 0.7e-3);
}

/// A Newton correction that would move a node's saturation by more than
/// `MAX_SATURATION_CHANGE` is shortened to that change (both pressures of the node by the
/// same factor), others are kept whole.
#[test]
fn newton_corrections_are_chopped_to_the_saturation_limit() {
    use bentofrac::fem::nonlinear::NonlinearProblem;
    use bentofrac::model::hm::MAX_SATURATION_CHANGE;
    let mut sim = simulation(&column_case(100, "1 s"));
    run(&mut sim, 50.0);
    let hm = &sim.hm;
    let x = sim.state.x.clone();
    let step = hm.step(&x, &sim.state.d, 51.0, 1.0);
    let s0 = hm.saturation(&x, &sim.state.d).unwrap();
    // A node behind the front (S_w < 0.9) and one ahead of it.
    let behind = (0..s0.len())
        .find(|&n| s0[n] < 0.9 && s0[n] > 0.5)
        .expect("a desaturated node");
    let ahead = (0..s0.len()).rev().find(|&n| s0[n] > 0.95).unwrap();
    let mut dx = vec![0.0; x.len()];
    // Raise p_w by 0.3 MPa at both: the desaturated node would resaturate fully.
    for n in [behind, ahead] {
        dx[hm.dofs.dof(n, 2)] = 0.3e6;
        dx[hm.dofs.dof(n, 3)] = 0.1e6;
    }
    step.limit_correction(&x, &mut dx);
    let x1: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + b).collect();
    let s1 = hm.saturation(&x1, &sim.state.d).unwrap();
    let ds = (s1[behind] - s0[behind]).abs();
    assert!(
        (ds - MAX_SATURATION_CHANGE).abs() < 1e-6,
        "chopped to the limit: ΔS_w = {ds}"
    );
    let ratio = dx[hm.dofs.dof(behind, 3)] / dx[hm.dofs.dof(behind, 2)];
    assert!((ratio - 1.0 / 3.0).abs() < 1e-12 && dx[hm.dofs.dof(behind, 2)] < 0.3e6);
    assert!((s1[ahead] - s0[ahead]).abs() <= MAX_SATURATION_CHANGE);
    assert_eq!(
        dx[hm.dofs.dof(ahead, 2)],
        0.3e6,
        "a node within the limit keeps its correction"
    );
}

/// A two-phase case's outputs carry the gas pressure and the saturation: the `pg_pa` and
/// `sw` columns of `final_state.csv` and the `pg` and `sw` point fields of the VTU.
#[test]
fn two_phase_outputs_hold_gas_pressure_and_saturation() {
    let dir = std::env::temp_dir().join(format!("bentofrac-two-phase-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("column.yaml");
    std::fs::write(
        &case,
        column_case(100, "1 s").replace("end: \"400 s\"", "end: \"20 s\"")
            + "outputs: { profiles: { axis: { from: [\"0 mm\", \"0.25 mm\"], to: [\"50 mm\", \"0.25 mm\"], points: 11 } } }\n",
    )
    .unwrap();
    let out = dir.join("out");
    let stop = bentofrac::run::StopFlag::default();
    assert!(bentofrac::workflow::case::run_case(&case, &out, false, &stop).expect("runs"));
    let text = std::fs::read_to_string(out.join("final_state.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t_s,x_m,y_m,d,pw_pa,pg_pa,sw");
    let first: Vec<f64> = lines.next().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first[5], 1.5e6, "the gas pressure held at x = 0");
    assert!(
        first[6] > 0.0 && first[6] < 0.9,
        "desaturated at the gas inlet: {}",
        first[6]
    );
    // The cut line adds pg and S_w (interpolated; uniform over the column's height).
    let text = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().ends_with(",ev,pg_mpa,sw"));
    let at_inlet: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    let n = at_inlet.len();
    assert!((at_inlet[n - 2] - 1.5).abs() < 1e-12, "pg {}", at_inlet[n - 2]);
    assert!((at_inlet[n - 1] - first[6]).abs() < 1e-12, "S_w {}", at_inlet[n - 1]);
    let vtu = std::fs::read_dir(out.join("fields"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "vtu"))
        .expect("a field file");
    let xml = std::fs::read_to_string(vtu).unwrap();
    assert!(xml.contains("Name=\"pg\"") && xml.contains("Name=\"sw\"") && xml.contains("Name=\"gas_flux\""));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The gas flux of the fields is Darcy's: on the column with p_g falling linearly by
/// 0.4 MPa over its 50 mm and p_c held at 0.3 MPa (so k_rg is uniform), every element has
/// q_g = −(k_rg/μ_g) k ∂p_g/∂x along x and none across.
#[test]
fn gas_flux_is_darcy_on_a_linear_pressure_field() {
    use bentofrac::model::two_phase::{pore_point, OFF_PG, OFF_PW};
    let mut sim = simulation(&column_case(20, "1 s"));
    let hm = &sim.hm;
    let nodes = hm.setup.mesh.nodes().to_vec();
    let nf = 4;
    let (pg_left, drop, pc) = (1.5e6, 0.4e6, 0.3e6);
    for (n, p) in nodes.iter().enumerate() {
        let pg = pg_left - drop * p[0] / 0.05;
        sim.state.x[nf * n + OFF_PG] = pg;
        sim.state.x[nf * n + OFF_PW] = pg - pc;
    }
    let q = hm.element_gas_flux(&sim.state.x, &sim.state.d).expect("two-phase");
    let m = &hm.setup.materials[0];
    let tp = &hm.setup.two_phase;
    let krg = pore_point(tp, m.entry_value, m.viscosity, pc, 0.0).krg;
    let expected = krg / tp.gas.viscosity * 1e-15 * drop / 0.05;
    assert!(expected > 0.0);
    for (e, qe) in q.iter().enumerate() {
        assert!(
            (qe[0] - expected).abs() < 1e-9 * expected,
            "element {e}: {qe:?} against {expected:e}"
        );
        assert!(qe[1].abs() < 1e-9 * expected, "element {e}: {qe:?}");
    }
}

/// A residual-only assembly (the chord steps of modified Newton) gives the full
/// assembly's right-hand side, scales and norms to the bit and leaves the matrix alone:
/// for the two-phase element with outflow sides and boundary springs, after the gas has
/// entered, and for the single-phase element with drained sides.
#[test]
fn residual_only_assembly_is_the_full_assemblys_residual() {
    use bentofrac::fem::nonlinear::NonlinearProblem;
    use bentofrac::fem::SparseSystem;
    let springs = GAS_INJECTION.replace(
        "top: { mechanical: confining }",
        "top: { mechanical: { kind: confining, stiffness: \"120 GPa/m\" } }",
    );
    assert_ne!(springs, GAS_INJECTION);
    let water = drained_water_case();
    for (name, yaml, end) in [("two-phase", springs.as_str(), 300.0), ("water", water.as_str(), 40.0)] {
        let mut sim = simulation(yaml);
        run(&mut sim, end);
        let x: Vec<f64> = sim
            .state
            .x
            .iter()
            .enumerate()
            .map(|(i, v)| v * (1.0 + 1e-3 * (i as f64).sin()))
            .collect();
        let step = sim.hm.step(&sim.state.x, &sim.state.d, sim.state.t + 10.0, 10.0);
        let mut full = SparseSystem::new(&sim.hm.pattern);
        let full_norms = step.assemble(&x, &mut full);
        let mut residual = SparseSystem::new(&sim.hm.pattern);
        residual.values.fill(7.0);
        let norms = step.assemble_residual(&x, &mut residual);
        assert_eq!(norms, full_norms, "{name}");
        assert!(norms.iter().all(|n| n.residual > 0.0), "{name}: {norms:?}");
        assert_eq!(residual.rhs, full.rhs, "{name}");
        assert_eq!(residual.scale, full.scale, "{name}");
        assert!(
            residual.values.iter().all(|&v| v == 7.0),
            "{name}: the matrix was touched"
        );
    }
}
