//! Phase-field fracture under initial stress, against closed forms: the homogeneous AT2
//! bar (GFC peak stress), the Rankine threshold, the Poisson effect of Sect. 3.3,
//! irreversibility, and Sneddon's pressurised crack.
//! Run: `cargo test --release --test phase_field`.

use bentofrac::fem::SparseSystem;
use bentofrac::linsolve::{DirectSolver, Method};
use bentofrac::material::elasticity::{Elastic, Sym2};
use bentofrac::material::split::EnergySplit;
use bentofrac::mesh::{AxisSegment, Mesh, MeshSpec, Rect};
use bentofrac::model::boundary::{Boundaries, FlowBc, MechanicalBc, SideBc};
use bentofrac::model::hm::{Flow, HmProblem, HmSetup, PoroMaterial};
use bentofrac::model::phase_field::{
    Criterion, PhaseFieldInput, PhaseFieldProblem, PhaseFieldSetup, RankineStress, ReactionMass,
};
use bentofrac::solver::newton::NewtonSettings;
use bentofrac::solver::simulation::{Scheme, Simulation, SolverSettings, TimeStepping, MIN_STEP_CAP_FACTOR};
use bentofrac::solver::transient::run_fixed_damage;

fn solid(e: f64, nu: f64) -> PoroMaterial {
    PoroMaterial::with_water(Elastic::from_young_poisson(e, nu), 0.044, 3.4e-21)
}

fn mechanics(mesh: Mesh, mat: PoroMaterial, sigma0: Sym2, boundaries: Boundaries) -> HmSetup {
    HmSetup::uniform(mesh, Flow::None, mat, sigma0, boundaries)
}

fn settings(dt: f64) -> SolverSettings {
    SolverSettings {
        newton: NewtonSettings::default(),
        scheme: Scheme::Staggered,
        max_iterations: 200,
        d_tol: 1e-8,
        stall_factor: 0.0,
        anderson_depth: 0,
        extrapolation: false,
        monotone_history: false,
        time: TimeStepping {
            dt0: dt,
            dt_min: dt / 64.0,
            dt_max: dt,
            growth: 1.0,
            cut: 0.5,
            easy_iterations: 5,
            max_dd: 1.0,
            max_pressure_turn: f64::INFINITY,
            min_turn_step: 0.0,
        },
    }
}

fn side(m: MechanicalBc) -> SideBc {
    SideBc::new(m, FlowBc::NoFlow)
}

/// A bar under uniaxial strain: u_x = rate · t on the right, rollers elsewhere.
fn bar(mat: PoroMaterial, criterion: Criterion, l: f64, rate: f64) -> Simulation {
    let mesh = Mesh::uniform(1.0, 0.25, 4, 1);
    let bcs = Boundaries {
        left: side(MechanicalBc::Symmetry),
        right: side(MechanicalBc::Displacement { value: 0.0, rate }),
        bottom: side(MechanicalBc::Symmetry),
        top: side(MechanicalBc::Symmetry),
        points: vec![],
    };
    let hm = HmProblem::new(mechanics(mesh.clone(), mat, Sym2::default(), bcs));
    let pf = PhaseFieldProblem::new(
        &mesh,
        PhaseFieldSetup {
            length: l,
            criterion,
            initial_damage: vec![],
            mass: ReactionMass::Lumped,
            viscosity: 0.0,
        },
    )
    .unwrap();
    Simulation::new(hm, pf, settings(0.002), 0.0)
}

/// The AT2 bar of `gfc_bar_peak_stress_matches_closed_form` with the monolithic scheme:
/// d follows the closed form to the same 1e-6 up to the peak, every step before it is
/// solved by coupled Newton (no fallback), and the peak stress is the staggered run's
/// to 1e-6.
#[test]
fn monolithic_gfc_bar_matches_the_closed_form_and_the_staggered_scheme() {
    let (gc, l) = (1.0, 0.1);
    let mat = solid(1.0, 0.3);
    let m = mat.elastic.constrained();
    let strain_at_peak = (1.0 / (3.0 * m * l / gc)).sqrt();
    let mut peaks = Vec::new();
    for scheme in [Scheme::Staggered, Scheme::Monolithic] {
        let mut sim = bar(mat, Criterion::Griffith { gc }, l, 1.0);
        sim.settings.scheme = scheme;
        let mut sim = Simulation::new(sim.hm, sim.pf, sim.settings, 0.0);
        let mut peak = 0.0_f64;
        while sim.state.t < strain_at_peak {
            let step = sim.advance(strain_at_peak).unwrap();
            let eps = sim.state.t;
            let a = m * eps * eps * l / gc;
            let d_exact = a / (1.0 + a);
            let dev = sim.state.d.iter().map(|d| (d - d_exact).abs()).fold(0.0, f64::max);
            assert!(dev < 1e-6, "{scheme:?}: d at ε = {eps} off by {dev}");
            assert_eq!(step.monolithic, scheme == Scheme::Monolithic, "t = {eps}: {step:?}");
            peak = peak.max(mean_sxx(&sim));
        }
        let tm = sim.timings();
        if scheme == Scheme::Monolithic {
            assert_eq!(tm.fallback_steps, 0);
            assert!(tm.monolithic_iterations >= tm.accepted_steps, "{tm:?}");
            assert_eq!(tm.staggered_iterations, 0, "{tm:?}");
        }
        peaks.push(peak);
    }
    assert!((peaks[1] - peaks[0]).abs() <= 1e-6 * peaks[0], "peaks {peaks:?}");
}

fn mean_sxx(sim: &Simulation) -> f64 {
    let s = sim.hm.element_stress(&sim.state.x, &sim.state.d);
    s.iter().map(|s| s.xx).sum::<f64>() / s.len() as f64
}

/// Homogeneous AT2 bar with the GFC: d = a/(1 + a), a = M ε² l/Gc, σ = M ε/(1 + a)², so
/// σ_max = (9/16) √(M Gc/(3l)) with M = λ + 2μ for uniaxial strain (MODEL.md,
/// "Verification notes"). The bar is loaded through the peak under displacement control.
#[test]
fn gfc_bar_peak_stress_matches_closed_form() {
    let (gc, l) = (1.0, 0.1);
    let mat = solid(1.0, 0.3);
    let m = mat.elastic.constrained();
    let mut sim = bar(mat, Criterion::Griffith { gc }, l, 1.0);
    let strain_at_peak = (1.0 / (3.0 * m * l / gc)).sqrt();
    let mut peak = 0.0_f64;
    // Past the peak the homogeneous state of a softening bar is unstable (damage starts
    // to localise), so d is compared with the closed form up to the peak only.
    while sim.state.t < 1.2 * strain_at_peak {
        sim.advance(1.2 * strain_at_peak).unwrap();
        let eps = sim.state.t;
        let a = m * eps * eps * l / gc;
        let d_exact = a / (1.0 + a);
        let dev = sim.state.d.iter().map(|d| (d - d_exact).abs()).fold(0.0, f64::max);
        if eps > strain_at_peak {
            peak = peak.max(mean_sxx(&sim));
            continue;
        }
        // Newton stops at a relative residual of 1e-8, which leaves strain differences of
        // that relative size along the softened bar.
        assert!(
            dev < 1e-6,
            "d at ε = {eps} off by {dev}: {:?} vs {d_exact}",
            sim.state.d
        );
        peak = peak.max(mean_sxx(&sim));
    }
    let exact = 9.0 / 16.0 * (m * gc / (3.0 * l)).sqrt();
    let err = (peak - exact).abs() / exact;
    println!(
        "AT2 bar: peak {peak:.6} vs (9/16)√(M Gc/3l) = {exact:.6}, error {:.3e}",
        err
    );
    assert!(err < 0.01, "peak stress error {err}");
}

/// With the RFC the phase field stays exactly zero until Σ_a (⟨σ̃_a⟩₊/σ_cr)² reaches 1
/// (σ̃ = C:ε̃ has principal values Mε, λε, λε in uniaxial strain), and grows beyond.
#[test]
fn rfc_bar_has_a_threshold() {
    let mat = solid(1.0, 0.3);
    let (m, lam) = (mat.elastic.constrained(), mat.elastic.lambda);
    let sigma_cr = 0.5;
    let criterion = Criterion::Rankine {
        sigma_cr,
        zeta: 1.0,
        stress: RankineStress::Undegraded,
    };
    let mut sim = bar(mat, criterion, 0.1, 1.0);
    let threshold = sigma_cr / (m * m + 2.0 * lam * lam).sqrt();
    let (mut below, mut above) = (0, 0);
    while sim.state.t < 2.0 * threshold {
        sim.advance(2.0 * threshold).unwrap();
        let dmax = sim.state.d.iter().copied().fold(0.0, f64::max);
        if sim.state.t < threshold * (1.0 - 1e-9) {
            assert_eq!(dmax, 0.0, "d must stay 0 below the threshold, t = {}", sim.state.t);
            below += 1;
        } else if sim.state.t > 1.05 * threshold {
            assert!(dmax > 0.0, "d must grow above the threshold");
            above += 1;
        }
    }
    assert!(below > 10 && above > 10);
}

/// Unloading never lowers d: the history variable keeps the largest driving force.
#[test]
fn unloading_never_lowers_damage() {
    let mut sim = bar(solid(1.0, 0.3), Criterion::Griffith { gc: 1.0 }, 0.1, 1.0);
    while sim.state.t < 1.5 {
        sim.advance(1.5).unwrap();
    }
    let d_peak = sim.state.d.clone();
    assert!(d_peak[0] > 0.1);
    // Reverse the displacement: u_x = 1.5 − (t − 1.5) on the right.
    let mut setup = sim.hm.setup.clone();
    setup.boundaries.right = side(MechanicalBc::Displacement { value: 3.0, rate: -1.0 });
    sim.hm = HmProblem::new(setup);
    let mut last = d_peak.clone();
    while sim.state.t < 2.9 {
        sim.advance(2.9).unwrap();
        assert!(
            sim.state.d.iter().zip(&last).all(|(d, l)| d >= l),
            "d decreased at t = {}",
            sim.state.t
        );
        last.clone_from(&sim.state.d);
    }
    assert!(mean_sxx(&sim).abs() < 0.1 * d_peak[0].max(1.0));
}

/// Sect. 3.3: under σ_h = 5, σ_v = 3 MPa (fully compressive) ε̃_yy = ε0_yy > 0, so the
/// GFC sees ψ⁺ = μ ε̃_yy² ≈ 91 J/m³ and damages the whole block (d ≈ H/(1+H) ≈ 0.084 at
/// first, more once the softened block settles under the same boundary pressures); the
/// RFC, looking at the compressive stresses, leaves d = 0. Under (σ_v, σ_h) = (5, 7) MPa,
/// σ_h/σ_v < (1 − ν)/ν, ε̃ is compressive and neither criterion damages.
#[test]
fn poisson_effect_gfc_damages_compressed_clay_rfc_does_not() {
    let (gfc, rfc) = poisson_block(3e6, 5e6);
    let dmin = gfc.iter().copied().fold(1.0, f64::min);
    println!(
        "GFC under (σv, σh) = (3, 5) MPa: d in [{dmin:.4}, {:.4}]",
        gfc.iter().copied().fold(0.0, f64::max)
    );
    assert!(dmin > 0.05, "spurious damage expected everywhere, min d = {dmin}");
    assert!(rfc.iter().all(|&d| d == 0.0));
    let (gfc, rfc) = poisson_block(5e6, 7e6);
    assert!(gfc.iter().chain(&rfc).all(|&d| d == 0.0));
}

/// Final d of one step of a block under (σ_v, σ_h) held by matching boundary pressures,
/// for the GFC and the RFC.
fn poisson_block(sv: f64, sh: f64) -> (Vec<f64>, Vec<f64>) {
    let mesh = Mesh::uniform(0.01, 0.01, 4, 4);
    let bcs = Boundaries {
        left: side(MechanicalBc::Symmetry),
        right: side(MechanicalBc::Pressure(sh)),
        bottom: side(MechanicalBc::Symmetry),
        top: side(MechanicalBc::Pressure(sv)),
        points: vec![],
    };
    let run = |criterion| {
        let hm = HmProblem::new(mechanics(
            mesh.clone(),
            solid(307e6, 0.4),
            Sym2::new(-sh, -sv, 0.0),
            bcs.clone(),
        ));
        let pf = PhaseFieldProblem::new(
            &mesh,
            PhaseFieldSetup {
                length: 0.5e-3,
                criterion,
                initial_damage: vec![],
                mass: ReactionMass::Lumped,
                viscosity: 0.0,
            },
        )
        .unwrap();
        let mut sim = Simulation::new(hm, pf, settings(1.0), 0.0);
        sim.advance(1.0).unwrap();
        sim.state.d
    };
    (
        run(Criterion::Griffith { gc: 1.0 }),
        run(Criterion::Rankine {
            sigma_cr: 0.5e6,
            zeta: 1.0,
            stress: RankineStress::Undegraded,
        }),
    )
}

/// A step that keeps failing is cut back to the minimum and then reported as a failure
/// with every rejection and its reason; the state stays at the last accepted step.
/// A too-large change of d is retried with smaller steps.
#[test]
fn adaptive_stepping_cuts_retries_and_fails_cleanly() {
    let mut sim = bar(solid(1.0, 0.3), Criterion::Griffith { gc: 1.0 }, 0.1, 1.0);
    sim.settings.time.dt0 = 1.0;
    sim.settings.time.dt_max = 1.0;
    sim.settings.time.dt_min = 1.0 / 64.0;
    sim.settings.time.max_dd = 0.05;
    sim.set_next_dt(1.0);
    let log = sim.advance(10.0).unwrap();
    assert!(!log.rejections.is_empty() && log.rejections.iter().all(|r| r.reason.contains("max|Δd|")));
    assert!(log.max_dd <= 0.05 && log.dt < 1.0);
    // Capped at one staggered iteration, the step is cut back to the minimum, where the
    // cap is MIN_STEP_CAP_FACTOR times larger and the step (two iterations) passes.
    sim.settings.max_iterations = 1;
    let log = sim.advance(10.0).unwrap();
    assert!(
        log.rejections.len() >= 2 && log.rejections.iter().all(|r| r.reason.contains("cap of 1 ")),
        "{:#?}",
        log.rejections
    );
    assert!((log.dt - sim.settings.time.dt_min).abs() < 1e-15);
    assert!(log.staggered_iterations > 1 && log.staggered_iterations <= MIN_STEP_CAP_FACTOR);
    // A Newton solve that cannot converge: cut back to the minimum, then a failure.
    let before = sim.state.clone();
    sim.settings.newton.rtol = 1e-30;
    sim.set_next_dt(1.0);
    let failure = sim.advance(10.0).unwrap_err();
    println!("{failure}");
    assert!(failure.reason.contains("Newton did not converge"), "{}", failure.reason);
    assert!(failure.rejections.len() >= 2);
    assert!((failure.dt - sim.settings.time.dt_min).abs() < 1e-15);
    assert_eq!(sim.state, before);
}

/// Sneddon's pressurised crack: a d = 1 band one element high and a0 long (half of it in
/// this half domain, symmetric about x = 0), its phase-field profile regularised by the
/// phase-field equation with H = 0 and then held, loaded by a pressure p on the crack
/// faces, in an impermeable (here: fluid-free) matrix 20 a0 wide and high. Plane strain,
/// E' = E/(1 − ν²): total volume V = 2π p a² / E', opening w(x) = 4 p a/E' √(1 − x²/a²),
/// with the AT2 effective half-length a_eff = a0 [1 + π l / (4 a0 (h/(2l) + 1))].
/// The closed form's crack faces carry no stress along the crack, which the broken band
/// reproduces when all of the energy is degraded (`EnergySplit::Isotropic`).
fn sneddon_case(split: EnergySplit) -> (f64, f64, f64) {
    let (a0, h) = (0.1, 0.005);
    let l = 2.0 * h;
    let (e, nu, p) = (10e9, 0.2, 1e6);
    let yc = 1.0;
    let band = 10.5 * h;
    let crack = Rect::new(0.0, a0, yc - 0.5 * h, yc + 0.5 * h);
    let mesh = Mesh::build(&MeshSpec {
        x: vec![AxisSegment::uniform(0.2, h), AxisSegment::graded(0.8, h, 0.1)],
        y: vec![
            AxisSegment::graded(yc - band, 0.1, h),
            AxisSegment::uniform(2.0 * band, h),
            AxisSegment::graded(yc - band, h, 0.1),
        ],
        zones: vec![crack],
    })
    .unwrap();
    let pf = PhaseFieldProblem::new(
        &mesh,
        PhaseFieldSetup {
            length: l,
            criterion: Criterion::Griffith { gc: 1.0 },
            initial_damage: vec![crack],
            mass: ReactionMass::Lumped,
            viscosity: 0.0,
        },
    )
    .unwrap();
    let bcs = Boundaries {
        left: side(MechanicalBc::Symmetry),
        right: side(MechanicalBc::Free),
        bottom: side(MechanicalBc::Symmetry),
        top: side(MechanicalBc::Free),
        points: vec![],
    };
    let mut setup = mechanics(mesh.clone(), solid(e, nu), Sym2::default(), bcs);
    setup.crack_pressure = p;
    setup.split = split;
    let hm = HmProblem::new(setup);

    // Regularised profile: Eq. 67 with H = 0 and d = 1 on the crack.
    let mut d = pf.initial_field(mesh.n_nodes());
    let zero_h = vec![[0.0; 4]; mesh.n_elems()];
    let mut sys = SparseSystem::new(&pf.pattern);
    pf.solve(
        &hm.geometry,
        &mesh,
        PhaseFieldInput {
            history: &zero_h,
            previous: None,
        },
        &mut DirectSolver::new(Method::Cholesky),
        &mut sys,
        &mut d,
    )
    .unwrap();
    assert!(d.iter().all(|v| (0.0..=1.0).contains(v)));

    let mut x = hm.initial_state(0.0);
    run_fixed_damage(&hm, &mut x, &d, &[1.0], &NewtonSettings::default(), |_, _| {}).unwrap();

    // Opening per element column, w = −∫ u·∇d dy (both crack faces: whole height), and
    // the volume of the whole crack (twice this half).
    let (u, _) = hm.split_state(&x);
    let nx = mesh.lines().0.len() - 1;
    let mut column = vec![0.0; nx];
    for (el, nodes) in mesh.elems().iter().enumerate() {
        let g = &hm.geometry.elems[el];
        for q in 0..4 {
            let (mut ugd, mut ux, mut uy) = (0.0, 0.0, 0.0);
            let (mut dx, mut dy) = (0.0, 0.0);
            for a in 0..4 {
                ux += g.n[q][a] * u[nodes[a]][0];
                uy += g.n[q][a] * u[nodes[a]][1];
                dx += g.grad[q][a][0] * d[nodes[a]];
                dy += g.grad[q][a][1] * d[nodes[a]];
            }
            ugd -= ux * dx + uy * dy;
            column[el % nx] += g.wdet[q] * ugd;
        }
    }
    let volume = 2.0 * column.iter().sum::<f64>();
    let ep = e / (1.0 - nu * nu);
    let a_eff = a0 * (1.0 + std::f64::consts::PI * l / (4.0 * a0 * (h / (2.0 * l) + 1.0)));
    let v_exact = |a: f64| 2.0 * std::f64::consts::PI * p * a * a / ep;
    let err = (volume - v_exact(a_eff)).abs() / v_exact(a_eff);
    let err_a0 = (volume - v_exact(a0)).abs() / v_exact(a0);

    let xs = mesh.lines().0;
    let mut worst = 0.0_f64;
    for i in 0..nx {
        let (x0, x1) = (xs[i], xs[i + 1]);
        let xm = 0.5 * (x0 + x1);
        if xm > 0.8 * a_eff {
            break;
        }
        let w = column[i] / (x1 - x0);
        let exact = 4.0 * p * a_eff / ep * (1.0 - (xm / a_eff).powi(2)).sqrt();
        worst = worst.max((w - exact).abs() / (4.0 * p * a_eff / ep));
    }
    (err, err_a0, worst)
}

#[test]
fn sneddon_pressurised_crack() {
    let (err, err_a0, opening) = sneddon_case(EnergySplit::Isotropic);
    println!(
        "Sneddon, isotropic degradation: volume error {err:.3e} against a_eff ({err_a0:.3e} against a0), \
         worst opening error on the inner 80 % {opening:.3e}"
    );
    assert!(err < 0.05, "volume error {err}");
    assert!(opening < 0.10, "opening error {opening}");
    // With the spectral split the broken band keeps its stiffness against the
    // crack-parallel compression (σ_xx = −p on Sneddon's faces), so it opens less than
    // the traction-free crack of the closed form; reported, not asserted.
    let (err, err_a0, opening) = sneddon_case(EnergySplit::Spectral);
    println!(
        "Sneddon, spectral split: volume error {err:.3e} against a_eff ({err_a0:.3e} against a0), \
         opening {opening:.3e}"
    );
}

/// The viscous phase-field equation η ḋ = (1 − d)H − (d − l²∇²d), one backward-Euler step
/// of Δt on a uniform field (no gradients): d = (H + c dₙ)/(1 + H + c), c = η/Δt, exactly;
/// η = 0 gives the rate-independent d = H/(1 + H).
#[test]
fn viscous_phase_field_step_matches_backward_euler() {
    let mesh = Mesh::uniform(1.0, 0.5, 4, 2);
    let geometry = bentofrac::fem::MeshGeometry::new(&mesh);
    let (h, d_n, dt) = (0.7, 0.2, 0.5);
    for eta in [0.0, 0.1, 2.0] {
        let pf = PhaseFieldProblem::new(
            &mesh,
            PhaseFieldSetup {
                length: 0.1,
                criterion: Criterion::Griffith { gc: 1.0 },
                initial_damage: vec![],
                mass: ReactionMass::Lumped,
                viscosity: eta,
            },
        )
        .unwrap();
        let history = vec![[h; 4]; mesh.n_elems()];
        let previous = vec![d_n; mesh.n_nodes()];
        let mut d = vec![0.0; mesh.n_nodes()];
        let mut sys = SparseSystem::new(&pf.pattern);
        pf.solve(
            &geometry,
            &mesh,
            PhaseFieldInput {
                history: &history,
                previous: Some((dt, &previous)),
            },
            &mut DirectSolver::new(Method::Cholesky),
            &mut sys,
            &mut d,
        )
        .unwrap();
        let c = eta / dt;
        let exact = (h + c * d_n) / (1.0 + h + c);
        let dev = d.iter().map(|v| (v - exact).abs()).fold(0.0, f64::max);
        assert!(dev < 1e-12, "η = {eta}: {d:?} vs {exact}");
    }
}

/// Water injected into the left column of a drained, confined square: the highest
/// pressure rises towards its steady state along a curve that bends most at the start.
/// With `max_pressure_turn`, every accepted step's highest pressure lies within the limit
/// of its linear extrapolation over the step before (checked here from the states), the
/// steps that bend too much are retried, and the steps grow once the curve flattens;
/// without the limit the same case breaks it. With `min_turn_step` no step is cut below
/// that floor, the steps at the floor are accepted with a note, and the longer ones keep
/// the limit.
#[test]
fn pressure_turn_limit_shrinks_the_steps_where_the_pressure_bends() {
    let run = |limit: f64, floor: f64| {
        let mesh = Mesh::uniform(1.0, 1.0, 4, 4);
        let drained = SideBc::new(MechanicalBc::Symmetry, FlowBc::Pressure(0.0));
        let bcs = Boundaries {
            left: side(MechanicalBc::Symmetry),
            right: drained,
            bottom: side(MechanicalBc::Symmetry),
            top: side(MechanicalBc::Symmetry),
            points: vec![],
        };
        let clay = PoroMaterial::with_water(Elastic::from_young_poisson(300e6, 0.3), 0.3, 1e-15);
        let mut setup = HmSetup::uniform(mesh.clone(), Flow::Water, clay, Sym2::default(), bcs);
        setup.elem_source = (0..mesh.n_elems())
            .map(|e| if e % 4 == 0 { 1e-2 } else { 0.0 })
            .collect();
        let hm = HmProblem::new(setup);
        let pf = PhaseFieldProblem::new(
            &mesh,
            PhaseFieldSetup {
                length: 0.5,
                criterion: Criterion::Rankine {
                    sigma_cr: 1e12,
                    zeta: 1.0,
                    stress: RankineStress::Undegraded,
                },
                initial_damage: vec![],
                mass: ReactionMass::Lumped,
                viscosity: 0.0,
            },
        )
        .unwrap();
        let mut s = settings(100.0);
        s.time.dt_min = 1e-3;
        s.time.dt_max = 1e4;
        s.time.growth = 1.5;
        s.time.max_pressure_turn = limit;
        s.time.min_turn_step = floor;
        let mut sim = Simulation::new(hm, pf, s, 0.0);
        // (t, dt, highest pressure) per accepted step, the rejections' reasons, the notes.
        let mut samples = vec![(0.0, 0.0, sim.hm.max_pressure(&sim.state.x).unwrap())];
        let (mut reasons, mut notes) = (Vec::new(), Vec::new());
        while sim.state.t < 2e4 {
            let log = sim.advance(2e4).unwrap();
            notes.extend(log.note);
            reasons.extend(log.rejections.into_iter().map(|r| r.reason));
            samples.push((log.t, log.dt, sim.hm.max_pressure(&sim.state.x).unwrap()));
        }
        // The worst deviation over the steps longer than the floor.
        let worst = samples
            .windows(3)
            .filter(|w| w[2].1 > floor * (1.0 + 1e-12))
            .map(|w| {
                let rate = (w[1].2 - w[0].2) / w[1].1;
                (w[2].2 - (w[1].2 + rate * w[2].1)).abs()
            })
            .fold(0.0, f64::max);
        (samples, reasons, notes, worst)
    };
    let limit = 1e4;
    let (free, _, free_notes, free_worst) = run(f64::INFINITY, 0.0);
    let (samples, reasons, notes, worst) = run(limit, 0.0);
    assert!(free_notes.is_empty() && notes.is_empty(), "{free_notes:?} {notes:?}");
    println!(
        "free: {} steps, worst {free_worst:.0} Pa; limited: {} steps, worst {worst:.0} Pa",
        free.len(),
        samples.len()
    );
    assert!(free_worst > 3.0 * limit, "the case must need the limit: {free_worst}");
    assert!(worst <= limit * (1.0 + 1e-9), "{worst} Pa");
    assert!(reasons.iter().any(|r| r.contains("deviates")), "{reasons:?}");
    let dts: Vec<f64> = samples.iter().skip(1).map(|s| s.1).collect();
    assert!(
        samples.len() > free.len(),
        "{} steps against {}",
        samples.len(),
        free.len()
    );
    let shortest = dts.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        dts.last().unwrap() > &(10.0 * shortest),
        "steps grow as the curve flattens: {dts:?}"
    );

    let floor = 4.0 * shortest;
    let (floored, _, notes, worst) = run(limit, floor);
    let fdts: Vec<f64> = floored.iter().skip(1).map(|s| s.1).collect();
    let last = fdts.len() - 1; // may end short at t_stop
    assert!(
        fdts[..last].iter().all(|&dt| dt >= floor * (1.0 - 1e-12)),
        "floor {floor}: {fdts:?}"
    );
    assert!(notes.iter().any(|n| n.contains("min_turn_step")), "{notes:?}");
    assert!(
        worst <= limit * (1.0 + 1e-9),
        "above the floor the limit holds: {worst} Pa"
    );
    assert!(
        floored.len() < samples.len(),
        "{} steps against {}",
        floored.len(),
        samples.len()
    );
}
