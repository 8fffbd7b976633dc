//! Snapshots of a case's state for post-processing: the cut lines of `profiles.csv` and
//! the nodal x, y, d, pw tables of `final_state.csv` and `snapshots/`.

use crate::case::cut::Cut;
use crate::output::write_csv;
use crate::solver::simulation::Simulation;
use std::path::Path;

/// The columns of `profiles.csv`; two-phase runs add [`PROFILE_GAS_COLUMNS`].
pub const PROFILE_COLUMNS: [&str; 13] = [
    "profile",
    "t_s",
    "s_mm",
    "x_mm",
    "y_mm",
    "pw_mpa",
    "d",
    "ux_mm",
    "uy_mm",
    "sxx_eff_mpa",
    "syy_eff_mpa",
    "sxy_eff_mpa",
    "ev",
];
pub const PROFILE_GAS_COLUMNS: [&str; 2] = ["pg_mpa", "sw"];

/// The columns of `profiles.csv` of a run.
pub fn profile_columns(two_phase: bool) -> Vec<&'static str> {
    let mut c = PROFILE_COLUMNS.to_vec();
    if two_phase {
        c.extend(PROFILE_GAS_COLUMNS);
    }
    c
}

/// Appends one row per cut-line point: distance along the line, position, the
/// bilinearly interpolated pw, d and displacement, the effective stress σ' (tension
/// positive) and volumetric strain of the element holding the point (its means), and in
/// two-phase runs the interpolated pg and S_w. Returns each line's values for its metrics.
pub fn sample_profiles(
    sim: &Simulation,
    profiles: &[(String, Vec<[f64; 2]>)],
    rows: &mut Vec<Vec<String>>,
) -> Vec<Cut> {
    let mesh = &sim.hm.setup.mesh;
    let (u, p) = sim.hm.split_state(&sim.state.x);
    let stress = sim.hm.element_stress(&sim.state.x, &sim.state.d);
    let ev = sim.hm.element_volumetric_strain(&sim.state.x);
    let (pg, sw) = (
        sim.hm.gas_pressure(&sim.state.x),
        sim.hm.saturation(&sim.state.x, &sim.state.d),
    );
    let (xs, ys) = mesh.lines();
    let nx = xs.len() - 1;
    let cell = |lines: &[f64], v: f64| lines.partition_point(|&l| l <= v).clamp(1, lines.len() - 1) - 1;
    let mut cuts = Vec::new();
    for (name, pts) in profiles {
        let mut cut = Cut::default();
        for pt in pts {
            let (i, j) = (cell(xs, pt[0]), cell(ys, pt[1]));
            let e = j * nx + i;
            let (nodes, sigma) = (mesh.elems()[e], stress[e]);
            let (a, b) = (
                (pt[0] - xs[i]) / (xs[i + 1] - xs[i]),
                (pt[1] - ys[j]) / (ys[j + 1] - ys[j]),
            );
            let w = [(1.0 - a) * (1.0 - b), a * (1.0 - b), a * b, (1.0 - a) * b];
            let at = |f: &dyn Fn(usize) -> f64| -> f64 { (0..4).map(|k| w[k] * f(nodes[k])).sum() };
            let s = (pt[0] - pts[0][0]).hypot(pt[1] - pts[0][1]);
            let (pw_at, d_at) = (at(&|n| p[n]), at(&|n| sim.state.d[n]));
            let pg_at = pg.as_ref().map(|pg| at(&|n| pg[n]));
            let sw_at = sw.as_ref().map(|sw| at(&|n| sw[n]));
            let mut row = vec![
                name.clone(),
                format!("{}", sim.state.t),
                format!("{}", s * 1e3),
                format!("{}", pt[0] * 1e3),
                format!("{}", pt[1] * 1e3),
                format!("{}", pw_at / 1e6),
                format!("{d_at}"),
                format!("{}", at(&|n| u[n][0]) * 1e3),
                format!("{}", at(&|n| u[n][1]) * 1e3),
                format!("{}", sigma.xx / 1e6),
                format!("{}", sigma.yy / 1e6),
                format!("{}", sigma.xy / 1e6),
                format!("{}", ev[e]),
            ];
            if let (Some(pg), Some(sw)) = (pg_at, sw_at) {
                row.extend([format!("{}", pg / 1e6), format!("{sw}")]);
            }
            rows.push(row);
            cut.s.push(s);
            cut.d.push(d_at);
            cut.pw.push(pw_at);
            cut.ev.push(ev[e]);
            if let Some(v) = sw_at {
                cut.sw.push(v);
            }
        }
        cuts.push(cut);
    }
    cuts
}

/// Nodal x, y, d and pw of the current state (`final_state.csv`, `snapshots/state_<t>.csv`);
/// two-phase runs add pg and S_w.
pub fn write_nodal_state(sim: &Simulation, path: &Path) -> std::io::Result<()> {
    let (_, p) = sim.hm.split_state(&sim.state.x);
    let (pg, sw) = (
        sim.hm.gas_pressure(&sim.state.x),
        sim.hm.saturation(&sim.state.x, &sim.state.d),
    );
    let rows: Vec<Vec<String>> = sim
        .hm
        .setup
        .mesh
        .nodes()
        .iter()
        .enumerate()
        .map(|(n, xy)| {
            let mut row = vec![
                format!("{}", sim.state.t),
                format!("{}", xy[0]),
                format!("{}", xy[1]),
                format!("{}", sim.state.d[n]),
                format!("{}", p[n]),
            ];
            if let (Some(pg), Some(sw)) = (&pg, &sw) {
                row.extend([format!("{}", pg[n]), format!("{}", sw[n])]);
            }
            row
        })
        .collect();
    let mut columns = vec!["t_s", "x_m", "y_m", "d", "pw_pa"];
    if pg.is_some() {
        columns.extend(["pg_pa", "sw"]);
    }
    write_csv(path, &columns, &rows)
}
