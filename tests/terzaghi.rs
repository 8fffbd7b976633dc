//! Terzaghi consolidation against the closed-form series (see `verify::terzaghi` for the
//! set-up and formula). Run: `cargo test --release --test terzaghi`.

use bentofrac::solver::newton::{Chord, NewtonSettings};
use bentofrac::verify::terzaghi::Terzaghi;

/// Time factors T = c t / H² and depths z/H below the drained face that are compared.
const TIMES: [f64; 4] = [0.01, 0.05, 0.2, 0.5];
const DEPTHS: [f64; 4] = [0.1, 0.2, 0.5, 1.0];

/// Mesh level k: 10·2ᵏ elements over the height; the step cap halves and the step growth
/// factor tightens with it, so time and space are refined together.
fn level(k: u32) -> Terzaghi {
    let n = 10 * 2usize.pow(k);
    Terzaghi {
        n_elems: n,
        dt0: 1e-5,
        growth: 1.0 + 0.3 / 2f64.powi(k as i32),
        dt_max: 0.02 / 2f64.powi(k as i32),
        ..Default::default()
    }
}

#[test]
fn pressure_within_one_percent_of_load() {
    let c = level(2);
    let (profiles, steps) = c.run(&TIMES);
    assert_eq!(profiles.len(), TIMES.len());
    let err = c.max_error(&profiles, &DEPTHS);
    println!("40 elements, {} steps: max |p - p_exact| / P = {err:.3e}", steps.len());
    assert!(err < 0.01, "error {err}");
    // The model is linear: one Newton correction per step.
    assert!(steps.iter().all(|s| s.newton.iterations == 1));
}

#[test]
fn error_shrinks_under_refinement() {
    let errs: Vec<f64> = (0..3)
        .map(|k| {
            let c = level(k);
            c.max_error(&c.run(&TIMES).0, &DEPTHS)
        })
        .collect();
    println!("max error by level: {errs:?}");
    for w in errs.windows(2) {
        // Backward Euler is first order: refining both h and Δt should about halve it.
        assert!(w[1] < 0.7 * w[0], "{errs:?}");
    }
}

#[test]
fn undrained_response_and_late_drainage() {
    let c = level(1);
    let (profiles, _) = c.run(&[1e-5, 2.0]);
    let p0 = c.undrained_pressure();
    // Right after loading the bottom carries the undrained pressure ...
    let early = &profiles[0];
    let bottom = early.pressure[0];
    assert!((bottom - p0).abs() < 1e-3 * c.load, "{bottom} vs {p0}");
    // ... and at T = 2 almost all of it has drained (exact: 0.9 % of p0 at the bottom).
    let late = &profiles[1];
    assert!((late.pressure[0] - c.exact(c.height, 2.0)).abs() < 0.01 * c.load);
}

#[test]
fn modified_newton_reaches_the_same_solution_with_fewer_factorisations() {
    let full = Terzaghi {
        newton: NewtonSettings {
            chord: Chord::Off,
            ..NewtonSettings::default()
        },
        ..level(1)
    };
    let chord = Terzaghi {
        newton: NewtonSettings {
            chord: Chord::AcrossSolves,
            ..NewtonSettings::default()
        },
        ..level(1)
    };
    let (pf, sf) = full.run(&TIMES);
    let (pc, sc) = chord.run(&TIMES);
    let factorisations =
        |s: &[bentofrac::solver::transient::StepRecord]| -> usize { s.iter().map(|r| r.newton.factorisations).sum() };
    let (nf, nc) = (factorisations(&sf), factorisations(&sc));
    let chord_steps: usize = sc.iter().map(|r| r.newton.iterations).sum();
    println!("factorisations: full Newton {nf}, modified Newton {nc} ({chord_steps} corrections)");
    assert_eq!(nf, sf.len());
    assert!(nc * 4 < nf, "{nc} vs {nf}");
    // Both meet the same residual tolerance, so the pressures agree far below the
    // discretisation error (which is about 1e-2 of the load here).
    let diff = pf
        .iter()
        .zip(&pc)
        .flat_map(|(a, b)| a.pressure.iter().zip(&b.pressure))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-6 * full.load, "max difference {diff} Pa");
}
