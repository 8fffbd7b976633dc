//! The Terzaghi verification report of the `verify terzaghi` command: the
//! [`Terzaghi`] column run on a given mesh, its fields and `profiles.csv` written, the
//! error against the closed-form pressure printed as a table, and the pass rule (every
//! sampled pressure within 1 % of the load).

use super::terzaghi::Terzaghi;
use crate::output::{fields::FieldWriter, write_csv};
use crate::say;
use std::io;
use std::path::Path;

/// Time factors T of the sampled profiles.
const TIMES: [f64; 5] = [0.001, 0.01, 0.05, 0.2, 0.5];
/// Depths, as fractions of the height, of the printed and judged pressures.
const DEPTHS: [f64; 4] = [0.1, 0.25, 0.5, 1.0];
/// Largest accepted error, as a fraction of the load.
const LIMIT: f64 = 0.01;

/// Runs Terzaghi with `elements` over the height, writes `profiles.csv` and `fields/` into
/// `out`, prints the error table; true when every sampled pressure is within 1 % of the load.
pub fn run(out: &Path, elements: usize) -> io::Result<bool> {
    let k = (elements as f64 / 10.0).log2().max(0.0);
    let case = Terzaghi {
        n_elems: elements,
        dt0: 1e-5,
        growth: 1.0 + 0.3 / 2f64.powf(k),
        dt_max: 0.02 / 2f64.powf(k),
        ..Default::default()
    };
    std::fs::create_dir_all(out)?;
    let mut fields = FieldWriter::new(out)?;
    let mut io_error = None;
    let (profiles, steps) = case.run_observed(&TIMES, |problem, rec, x| {
        let d = vec![0.0; problem.setup.mesh.n_nodes()];
        if let Err(e) = fields.write(problem, x, &d, rec.t) {
            io_error.get_or_insert(e);
        }
    });
    if let Some(e) = io_error {
        return Err(e);
    }
    say!(
        "Terzaghi consolidation: H = {} m, {} elements, {} steps, c = {:.4e} m²/s, p0 = {:.6} × load",
        case.height,
        elements,
        steps.len(),
        case.consolidation_coefficient(),
        case.undrained_pressure() / case.load
    );
    say!(
        "{:>8} {:>8} {:>12} {:>12} {:>10}",
        "T",
        "z/H",
        "p/load",
        "exact",
        "error"
    );
    let mut rows = Vec::new();
    let mut worst = 0.0_f64;
    for pr in &profiles {
        for (z, p) in pr.depth.iter().zip(&pr.pressure) {
            let exact = case.exact(*z, pr.time_factor);
            let err = (p - exact).abs() / case.load;
            rows.push(vec![
                format!("{}", pr.time_factor),
                format!("{}", z),
                format!("{}", p),
                format!("{}", exact),
                format!("{:e}", err),
            ]);
            let zf = z / case.height;
            if DEPTHS.iter().any(|f| (f - zf).abs() < 1e-9) {
                say!(
                    "{:>8.3} {:>8.2} {:>12.6} {:>12.6} {:>10.2e}",
                    pr.time_factor,
                    zf,
                    p / case.load,
                    exact / case.load,
                    err
                );
                worst = worst.max(err);
            }
        }
    }
    write_csv(
        &out.join("profiles.csv"),
        &["time_factor", "depth_m", "p_pa", "p_exact_pa", "error_over_load"],
        &rows,
    )?;
    let pass = worst < LIMIT;
    say!(
        "max error {worst:.3e} of the load: {} (limit 1 %); results in {}",
        if pass { "pass" } else { "FAIL" },
        out.display()
    );
    Ok(pass)
}
