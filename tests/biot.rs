//! Verification of the u–p (Biot) element: patch test, initial-stress equilibrium and
//! the pressure stabilisation of Eq. 68. Run: `cargo test --release --test biot`.

use bentofrac::fem::Field;
use bentofrac::material::elasticity::{Elastic, Sym2};
use bentofrac::mesh::{AxisSegment, Corner, Mesh, MeshSpec, Rect, Side};
use bentofrac::model::boundary::{Boundaries, FixedPoint, FlowBc, MechanicalBc, SideBc};
use bentofrac::model::hm::{Flow, HmProblem, HmSetup, NodalValue, PoroMaterial, Stabilisation};
use bentofrac::solver::newton::NewtonSettings;
use bentofrac::solver::transient::run_fixed_damage;
use bentofrac::verify::terzaghi::Terzaghi;

fn zeros(p: &HmProblem) -> Vec<f64> {
    vec![0.0; p.setup.mesh.n_nodes()]
}

fn clay() -> PoroMaterial {
    PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
}

fn setup(mesh: Mesh, sigma0: Sym2, boundaries: Boundaries) -> HmSetup {
    HmSetup::uniform(mesh, Flow::Water, clay(), sigma0, boundaries)
}

/// A uniform strain imposed on the boundary of a distorted mesh is reproduced exactly
/// inside, with a uniform stress C : ε + σ0.
#[test]
fn patch_test_reproduces_uniform_strain() {
    let mut mesh = Mesh::uniform(1.0, 1.0, 4, 4);
    let boundary: Vec<usize> = Side::ALL.iter().flat_map(|&s| mesh.side_nodes(s)).collect();
    mesh.displace_nodes(|n, p| {
        if boundary.contains(&n) {
            p
        } else {
            let s = (n as f64 * 1.7).sin();
            [p[0] + 0.08 * s, p[1] - 0.06 * (n as f64 * 0.9).cos()]
        }
    });
    let eps = Sym2::new(1.2e-3, -0.7e-3, 0.4e-3);
    let exact = |p: [f64; 2]| [eps.xx * p[0] + eps.xy * p[1], eps.xy * p[0] + eps.yy * p[1]];
    let free = SideBc::new(MechanicalBc::Free, FlowBc::NoFlow);
    let bcs = Boundaries {
        left: free,
        right: free,
        bottom: free,
        top: free,
        points: vec![],
    };
    let sigma0 = Sym2::new(-5e6, -3e6, 0.5e6);
    let mut s = setup(mesh.clone(), sigma0, bcs);
    s.fixed_pressure = vec![(Rect::new(0.0, 1.0, 0.0, 1.0), 0.0)];
    for &n in &boundary {
        let u = exact(mesh.nodes()[n]);
        s.nodal.push(NodalValue {
            node: n,
            field: Field::Ux,
            value: u[0],
            rate: 0.0,
        });
        s.nodal.push(NodalValue {
            node: n,
            field: Field::Uy,
            value: u[1],
            rate: 0.0,
        });
    }
    let problem = HmProblem::new(s);
    let mut x = problem.initial_state(0.0);
    run_fixed_damage(
        &problem,
        &mut x,
        &zeros(&problem),
        &[1.0],
        &NewtonSettings::default(),
        |_, _| {},
    )
    .unwrap();
    let (u, _) = problem.split_state(&x);
    for (n, p) in mesh.nodes().iter().enumerate() {
        let e = exact(*p);
        assert!(
            (u[n][0] - e[0]).abs() < 1e-15 && (u[n][1] - e[1]).abs() < 1e-15,
            "node {n}: {:?} vs {e:?}",
            u[n]
        );
    }
    let c = clay().elastic.stress(&eps).s;
    for s in problem.element_stress(&x, &zeros(&problem)) {
        for (a, b) in [
            (s.xx, c.xx + sigma0.xx),
            (s.yy, c.yy + sigma0.yy),
            (s.xy, c.xy + sigma0.xy),
        ] {
            assert!((a - b).abs() < 1e-9 * 5e6, "{a} vs {b}");
        }
    }
}

/// The paper's half-domain loaded by σ0 + p0 on top, bottom and right stays where it is:
/// the fictitious strain makes σ' = σ0 at u = 0, which the boundary pressures balance.
#[test]
fn initial_stress_state_is_in_equilibrium() {
    let p0 = 1e6;
    for (sv, sh) in [(5e6, 5e6), (3e6, 5e6), (7e6, 5e6)] {
        let zone = Rect::new(0.0, 3e-3, 0.025 - 0.125e-3, 0.025 + 0.125e-3);
        let mesh = Mesh::build(&MeshSpec {
            x: vec![AxisSegment::uniform(0.025, 1e-3)],
            y: vec![
                AxisSegment::graded(0.025, 4e-3, 0.5e-3),
                AxisSegment::graded(0.025, 0.5e-3, 4e-3),
            ],
            zones: vec![zone],
        })
        .unwrap();
        let bcs = Boundaries {
            left: SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow),
            right: SideBc::new(MechanicalBc::Pressure(sh + p0), FlowBc::Pressure(p0)),
            bottom: SideBc::new(MechanicalBc::Pressure(sv + p0), FlowBc::Pressure(p0)),
            top: SideBc::new(MechanicalBc::Pressure(sv + p0), FlowBc::Pressure(p0)),
            points: vec![FixedPoint {
                corner: Corner::BottomLeft,
                component: 1,
                value: 0.0,
            }],
        };
        let problem = HmProblem::new(setup(mesh, Sym2::new(-sh, -sv, 0.0), bcs));
        let mut x = problem.initial_state(p0);
        for s in problem.element_stress(&x, &zeros(&problem)) {
            assert!((s.xx + sh).abs() < 1e-6 && (s.yy + sv).abs() < 1e-6 && s.xy.abs() < 1e-6);
        }
        run_fixed_damage(
            &problem,
            &mut x,
            &zeros(&problem),
            &[1.0, 100.0, 5000.0],
            &NewtonSettings::default(),
            |_, _| {},
        )
        .unwrap();
        let (u, p) = problem.split_state(&x);
        // Displacement scale of a σ0-sized load on this block: σ L / E ≈ 1 mm.
        let umax = u.iter().map(|v| v[0].abs().max(v[1].abs())).fold(0.0, f64::max);
        assert!(umax < 1e-12, "(σv, σh) = ({sv}, {sh}): max |u| = {umax}");
        let dp = p.iter().map(|v| (v - p0).abs()).fold(0.0, f64::max);
        assert!(dp < 1e-3, "max |p - p0| = {dp} Pa");
        // The total stress σ' − p I carries the boundary pressures.
        let d = zeros(&problem);
        let pore = problem.element_pore_pressure(&x, &d);
        for s in problem.element_total_stress(&x, &d, pore.as_deref()) {
            let err = (s.xx + sh + p0).abs().max((s.yy + sv + p0).abs()).max(s.xy.abs());
            assert!(err < 1e-3, "(σv, σh) = ({sv}, {sh}): total stress {s:?}");
        }
    }
}

/// Reversals of the pressure profile with depth plus the largest rise above the undrained
/// value, over the nodes at depth ≥ `from` · H, as a fraction of the load: zero for a
/// monotone profile, measured after a single loading step of `dt0` (in units of H²/c).
fn oscillation(dt0: f64, stab: Stabilisation, from: f64) -> f64 {
    let c = Terzaghi {
        n_elems: 20,
        dt0,
        stabilisation: stab,
        ..Default::default()
    };
    let (profiles, _) = c.run(&[dt0]);
    let pr = &profiles[0];
    let keep: Vec<f64> = pr
        .depth
        .iter()
        .zip(&pr.pressure)
        .filter(|(z, _)| **z >= from * c.height - 1e-12)
        .map(|(_, p)| *p)
        .collect();
    let tv: f64 = keep.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let net = (keep[keep.len() - 1] - keep[0]).abs();
    let p0 = c.undrained_pressure();
    let overshoot = keep.iter().map(|&p| (p - p0).max(0.0)).fold(0.0, f64::max);
    ((tv - net) + overshoot) / c.load
}

/// Equal-order Q4P4 oscillates below the drained face right after loading (it violates
/// the inf-sup condition); the PPP term of Eq. 68 removes it.
///
/// At c Δt / h² = 0.2 the unstabilised profile overshoots next to the drained face and
/// the stabilised one is monotone. At c Δt / h² = 0.004 the unstabilised checkerboard
/// reaches the bottom of the column, while with PPP the lower half stays flat; what is
/// left with PPP there is a one-node overshoot at the drained face, the small-step limit
/// that consistent-mass elements share whatever their stability (Vermeer & Verruijt).
#[test]
fn ppp_removes_early_time_oscillation() {
    let plain = oscillation(5e-4, Stabilisation::None, 0.0);
    let ppp = oscillation(5e-4, Stabilisation::Ppp, 0.0);
    println!("c dt/h^2 = 0.2, whole column: unstabilised {plain:.3e}, PPP {ppp:.3e}");
    assert!(plain > 0.05, "unstabilised Q4P4 should oscillate: {plain}");
    assert!(ppp < 1e-3, "PPP should be monotone: {ppp}");

    let plain = oscillation(1e-5, Stabilisation::None, 0.5);
    let ppp = oscillation(1e-5, Stabilisation::Ppp, 0.5);
    println!("c dt/h^2 = 0.004, lower half: unstabilised {plain:.3e}, PPP {ppp:.3e}");
    assert!(
        plain > 0.05,
        "unstabilised checkerboard should reach the lower half: {plain}"
    );
    assert!(ppp < 1e-3, "PPP lower half should be flat: {ppp}");
}

/// The quasi-definite solver (GMRES with a kept factorisation) returns the LU's Newton
/// correction on a cracked, deforming HM Jacobian, and keeps its factorisation for the
/// next, different Jacobian. With Kozeny–Carman alone the symmetrised LDLᵀ serves; the
/// cubic law's strain derivative in the crack makes the Jacobian so nonsymmetric that it
/// does not, and an LU is computed and kept instead.
#[test]
fn quasi_definite_solve_matches_lu_on_a_cracked_jacobian() {
    use bentofrac::model::hm::{FracturePermeability, Hydraulics};
    let matrix_only = Hydraulics {
        fracture: FracturePermeability::None,
        ..Hydraulics::DEFAULT
    };
    // (LDLᵀ factorisations, solves with a kept factorisation, LU factorisations).
    assert_eq!(kept_solver_counts(matrix_only), (1, 1, 0));
    assert_eq!(kept_solver_counts(Hydraulics::DEFAULT), (1, 1, 1));
}

fn kept_solver_counts(hydraulics: bentofrac::model::hm::Hydraulics) -> (usize, usize, usize) {
    use bentofrac::fem::SparseSystem;
    use bentofrac::linsolve::{DirectSolver, Method};
    use bentofrac::solver::newton::NonlinearProblem;
    let (w, n) = (0.02, 16);
    let mesh = Mesh::uniform(w, w, n, n);
    let load = |p: f64| SideBc::new(MechanicalBc::Pressure(p), FlowBc::Pressure(1e6));
    let bcs = Boundaries {
        left: SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow),
        right: load(6e6),
        bottom: SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow),
        top: load(4e6),
        points: vec![],
    };
    let mut s = setup(mesh.clone(), Sym2::new(-5e6, -3e6, 0.0), bcs);
    s.hydraulics = hydraulics;
    let problem = HmProblem::new(s);
    // A crack along the bottom (the symmetry plane) into the middle of the domain.
    let d: Vec<f64> = mesh
        .nodes()
        .iter()
        .map(|p| {
            if p[1] < 1.5 * w / n as f64 && p[0] < 0.5 * w {
                0.95
            } else {
                0.0
            }
        })
        .collect();
    let x_n = problem.initial_state(1e6);
    let trial = |amp: f64| -> Vec<f64> {
        // Opening near the crack, a pressure bump at the mouth.
        let mut x = x_n.clone();
        for (i, p) in mesh.nodes().iter().enumerate() {
            let bump = (-((p[0] / (0.3 * w)).powi(2) + (p[1] / (0.2 * w)).powi(2))).exp();
            x[3 * i + 1] += amp * 2e-6 * bump;
            x[3 * i] += amp * 0.5e-6 * bump * (p[0] / w);
            x[3 * i + 2] += amp * 3e6 * bump;
        }
        x
    };
    let step = problem.step(&x_n, &d, 10.0, 10.0);
    let mut sys = SparseSystem::new(&problem.pattern);
    let mut lu = DirectSolver::new(Method::Lu);
    let mut qd = DirectSolver::quasi_definite(problem.symmetrising_signs());
    let (mut a, mut b) = (vec![0.0; x_n.len()], vec![0.0; x_n.len()]);
    for amp in [1.0, 1.3] {
        step.assemble(&trial(amp), &mut sys);
        lu.solve(&problem.pattern, &sys, &mut a).unwrap();
        qd.solve(&problem.pattern, &sys, &mut b).unwrap();
        for f in 0..3 {
            let scale = a.iter().skip(f).step_by(3).fold(0.0f64, |m, v| m.max(v.abs()));
            let err = a
                .iter()
                .zip(&b)
                .skip(f)
                .step_by(3)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                scale > 0.0 && err <= 1e-7 * scale,
                "field {f}, amplitude {amp}: {err:e} of {scale:e}"
            );
        }
    }
    let st = qd.stats;
    // A symmetric S J would need one or two iterations per solve.
    assert!(st.krylov_iterations > 4, "{st:?}");
    (st.n_numeric, st.n_reused, st.n_fallback)
}

/// With an intact-material Biot coefficient of 0 the pore fluid neither carries load nor
/// feels the skeleton's volume change: a loaded column settles at once by the drained
/// (oedometric) amount σ H/(λ + 2μ), and the pressure stays at its initial value, where
/// α = 1 gives Terzaghi's undrained response (p = load, no settlement at first).
#[test]
fn zero_biot_coefficient_decouples_the_intact_material() {
    let mut t = Terzaghi::default();
    t.material.biot_intact = 0.0;
    let problem = HmProblem::new(t.setup());
    let mut x = problem.initial_state(0.0);
    run_fixed_damage(
        &problem,
        &mut x,
        &zeros(&problem),
        &[1e-6 * t.time_scale()],
        &NewtonSettings::default(),
        |_, _| {},
    )
    .unwrap();
    let (u, p) = problem.split_state(&x);
    let e = t.material.elastic;
    let drained = -t.load * t.height / (e.lambda + 2.0 * e.mu);
    let top = problem.setup.mesh.side_nodes(Side::Top);
    for &n in &top {
        assert!(
            (u[n][1] / drained - 1.0).abs() < 1e-6,
            "top node {n}: u_y = {} vs {drained}",
            u[n][1]
        );
    }
    let pmax = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(pmax < 1e-6 * t.load, "max |p| = {pmax} Pa");
}
