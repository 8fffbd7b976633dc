//! Runs one case: builds its simulation, steps it to the end time, and writes its
//! time series, fields and log. This is the only place where the study layer meets the
//! solver: `run(config, dir, progress) → CaseOutcome`.

use crate::output::fields::FieldWriter;
use crate::output::write_csv;
use crate::solver::staggered::{Simulation, StepLog};
use crate::study::build::{build, CaseSetup};
use crate::study::schema::CaseConfig;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// Phase-field value above which a point counts as fractured (the Z(d) threshold d_cr).
pub const CRACKED: f64 = 0.9;

/// Progress of a running case, for progress bars.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    pub t: f64,
    pub end: f64,
    pub dt: f64,
    pub staggered_iterations: usize,
    pub rejected: usize,
}

/// How a case ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    Ok,
    /// Could not be set up, or stopped before its end time (its last good state is written).
    Failed(String),
}

/// Wall-clock seconds between rewrites of a running case's `timeseries.csv`.
const SERIES_WRITE_INTERVAL_S: f64 = 10.0;

/// A time as it appears in column and file names: `2000s`, `12p5s`.
pub fn time_label(t: f64) -> String {
    format!("{}s", format!("{t}").replace('.', "p"))
}

/// One sample of the time series.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// Mean water pressure over the injection zones, Pa.
    pub p_inj: f64,
    pub max_d: f64,
    pub fracture_length: f64,
    /// Monitor values in the order of `CaseSetup::monitors`.
    pub monitors: Vec<MonitorValue>,
}

/// Nodal values at a monitor point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorValue {
    /// Water pressure, Pa.
    pub pw: f64,
    /// Vertical displacement, m.
    pub uy: f64,
    pub d: f64,
}

/// Geometry of the cracked region (d ≥ 0.9 outside injection and initial-damage zones).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FractureShape {
    /// Largest distance from the injection centre on the symmetry axis, m.
    pub length: f64,
    /// Angle of the region's principal axis from x, degrees in [0, 180).
    pub angle_deg: f64,
    /// Cracked area divided by length, m.
    pub band_width: f64,
    pub area: f64,
}

/// What a case produced.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseOutcome {
    pub status: Status,
    pub samples: Vec<Sample>,
    pub monitor_names: Vec<String>,
    pub fracture: Option<FractureShape>,
    /// First time d ≥ 0.9 touched the right, top or bottom side, s.
    pub boundary_reached: Option<f64>,
    pub pw0: f64,
    pub least_stress: f64,
    pub steps: usize,
    pub rejected_steps: usize,
    pub wall_s: f64,
}

impl CaseOutcome {
    /// A case that stopped before producing anything.
    pub fn failed_setup(message: String, wall_s: f64) -> Self {
        Self {
            status: Status::Failed(message),
            samples: vec![],
            monitor_names: vec![],
            fracture: None,
            boundary_reached: None,
            pw0: f64::NAN,
            least_stress: f64::NAN,
            steps: 0,
            rejected_steps: 0,
            wall_s,
        }
    }
}

/// Runs a case into `dir` (which must exist), reporting progress after every step. The
/// steps land on every `outputs.fields_at` time and on every time in `stops` (the times
/// the study's metrics are read at), so that a value "at t" is the state at t.
pub fn run(config: &CaseConfig, dir: &Path, stops: &[f64], mut progress: impl FnMut(Progress)) -> CaseOutcome {
    let start = Instant::now();
    let (mut sim, setup) = match build(config) {
        Ok(b) => b,
        Err(e) => return CaseOutcome::failed_setup(format!("invalid case: {e}"), start.elapsed().as_secs_f64()),
    };
    let mut log = match std::fs::File::create(dir.join("log.txt")) {
        Ok(f) => std::io::BufWriter::new(f),
        Err(e) => return CaseOutcome::failed_setup(format!("cannot write log.txt: {e}"), 0.0),
    };
    let _ = writeln!(log, "{}", describe(&sim, &setup));
    let mut fields = match FieldWriter::new(dir) {
        Ok(f) => f,
        Err(e) => return CaseOutcome::failed_setup(format!("cannot create fields/: {e}"), 0.0),
    };
    let mut samples = vec![sample(&sim, &setup)];
    let monitor_names: Vec<String> = setup.monitors.iter().map(|m| m.0.clone()).collect();
    let mut last_series_write = Instant::now();
    let mut profile_rows = Vec::new();
    let mut boundary_reached = None;
    let mut next_field = 0;
    let mut status = Status::Ok;
    let (mut steps, mut rejected) = (0, 0);
    let _ = fields.write(&sim.hm, &sim.state.x, &sim.state.d, 0.0);
    let mut landings: Vec<f64> = setup
        .fields_at
        .iter()
        .chain(stops)
        .copied()
        .filter(|&t| t < setup.end)
        .collect();
    landings.sort_by(f64::total_cmp);
    while sim.state.t < setup.end * (1.0 - 1e-12) {
        let stop = landings
            .iter()
            .copied()
            .find(|&tl| tl > sim.state.t * (1.0 + 1e-12))
            .unwrap_or(setup.end);
        match sim.advance(stop) {
            Ok(step) => {
                steps += 1;
                rejected += step.rejections.len();
                log_step(&mut log, &step);
                // Flushed per step so that a long case can be followed with `tail -f`.
                let _ = log.flush();
                let s = sample(&sim, &setup);
                if boundary_reached.is_none() && touches_outer_side(&sim, &setup) {
                    boundary_reached = Some(sim.state.t);
                }
                samples.push(s);
                // A long case keeps a current time series on disk (rewritten atomically), so
                // that stopping it early loses nothing already computed.
                if last_series_write.elapsed().as_secs_f64() > SERIES_WRITE_INTERVAL_S {
                    let _ = write_timeseries(&monitor_names, &samples, &dir.join("timeseries.csv"));
                    last_series_write = Instant::now();
                }
                if setup
                    .fields_at
                    .get(next_field)
                    .is_some_and(|&tf| sim.state.t >= tf * (1.0 - 1e-12))
                {
                    let label = time_label(setup.fields_at[next_field]);
                    next_field += 1;
                    sample_profiles(&sim, &setup, &mut profile_rows);
                    if let Err(e) = fields.write(&sim.hm, &sim.state.x, &sim.state.d, sim.state.t) {
                        status = Status::Failed(format!("cannot write fields: {e}"));
                        break;
                    }
                    let snapshot = dir.join("snapshots").join(format!("state_{label}.csv"));
                    if let Err(e) =
                        std::fs::create_dir_all(dir.join("snapshots")).and_then(|()| write_nodal_state(&sim, &snapshot))
                    {
                        status = Status::Failed(format!("cannot write {}: {e}", snapshot.display()));
                        break;
                    }
                }
                progress(Progress {
                    t: sim.state.t,
                    end: setup.end,
                    dt: step.dt,
                    staggered_iterations: step.staggered_iterations,
                    rejected,
                });
            }
            Err(f) => {
                rejected += f.rejections.len();
                for r in &f.rejections {
                    let _ = writeln!(log, "rejected t = {:.6e} s, dt = {:.3e} s: {}", r.t, r.dt, r.reason);
                }
                let _ = writeln!(log, "FAILED: {f}");
                status = Status::Failed(f.to_string());
                break;
            }
        }
    }
    // The last good state, whether the case finished or not.
    let _ = fields.write(&sim.hm, &sim.state.x, &sim.state.d, sim.state.t);
    if !setup.profiles.is_empty() {
        sample_profiles(&sim, &setup, &mut profile_rows);
        let header = [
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
        ];
        if let Err(e) = write_csv(&dir.join("profiles.csv"), &header, &profile_rows) {
            status = Status::Failed(format!("cannot write profiles.csv: {e}"));
        }
    }
    if let Err(e) = write_nodal_state(&sim, &dir.join("final_state.csv")) {
        status = Status::Failed(format!("cannot write final_state.csv: {e}"));
    }
    let fracture = fracture_shape(&sim, &setup);
    let wall_s = start.elapsed().as_secs_f64();
    let _ = writeln!(
        log,
        "end: t = {:.6e} s, {steps} steps, {rejected} rejected, {wall_s:.2} s wall",
        sim.state.t
    );
    let tm = sim.timings();
    let (hs, ps) = (tm.hm_solver, tm.pf_solver);
    let _ = writeln!(
        log,
        "time: HM Newton {:.2} s (factorisations {:.2} s: {} numeric; solves {:.2} s, {} GMRES iterations, \
         {} LU fallbacks), phase field {:.2} s (factorisations {:.2} s), driving force {:.2} s; \
         {} staggered iterations in all ({} Newton solves accepted at the round-off floor)",
        tm.hm_newton_s,
        hs.symbolic_s + hs.numeric_s,
        hs.n_numeric,
        hs.solve_s,
        hs.krylov_iterations,
        hs.n_fallback,
        tm.pf_total_s,
        ps.symbolic_s + ps.numeric_s,
        tm.driving_force_s,
        tm.staggered_iterations,
        tm.newton_at_floor
    );
    let _ = log.flush();
    let outcome = CaseOutcome {
        status,
        monitor_names,
        samples,
        fracture,
        boundary_reached,
        pw0: setup.pw0,
        least_stress: setup.least_stress,
        steps,
        rejected_steps: rejected,
        wall_s,
    };
    if let Err(e) = write_timeseries(&outcome.monitor_names, &outcome.samples, &dir.join("timeseries.csv")) {
        return CaseOutcome {
            status: Status::Failed(format!("cannot write timeseries.csv: {e}")),
            ..outcome
        };
    }
    outcome
}

/// The resolved parameters of a case, with units, for the top of its log.
fn describe(sim: &Simulation, setup: &CaseSetup) -> String {
    let hm = &sim.hm.setup;
    let mut s = format!(
        "mesh: {} elements, {} nodes; HM dofs {}; flow {:?}; stabilisation {:?}\n",
        hm.mesh.n_elems(),
        hm.mesh.n_nodes(),
        sim.hm.dofs.n_dofs(),
        hm.flow,
        hm.stabilisation
    );
    for (i, m) in hm.materials.iter().enumerate() {
        s += &format!(
            "material {i}: E = {:.4e} Pa, nu = {:.4}, porosity = {}, k = {:.4e} m^2, mu_w = {:.3e} Pa s, K_w = {:.4e} Pa\n",
            m.elastic.young(),
            m.elastic.poisson(),
            m.porosity,
            m.permeability,
            m.viscosity,
            m.fluid_bulk
        );
    }
    s += &format!(
        "initial: pw0 = {:.4e} Pa, sigma0 (tension +) = ({:.4e}, {:.4e}, {:.4e}) Pa\nfracture: {:?}, l = {:.4e} m, split {:?}, k = {:e}\n",
        setup.pw0, hm.sigma0.xx, hm.sigma0.yy, hm.sigma0.xy, sim.pf.setup.criterion, sim.pf.setup.length, hm.split, hm.degradation_k
    );
    s += &format!(
        "boundaries: {:?}\nsettings: {:?}\nend time {:.4e} s",
        hm.boundaries, sim.settings, setup.end
    );
    s
}

fn log_step(log: &mut impl Write, step: &StepLog) {
    for r in &step.rejections {
        let _ = writeln!(log, "rejected t = {:.6e} s, dt = {:.3e} s: {}", r.t, r.dt, r.reason);
    }
    let _ = writeln!(
        log,
        "step t = {:.6e} s, dt = {:.3e} s, {} staggered, {} Newton, max|dd| = {:.3e}{}",
        step.t,
        step.dt,
        step.staggered_iterations,
        step.newton_iterations,
        step.max_dd,
        step.note.as_deref().map(|n| format!(" ({n})")).unwrap_or_default()
    );
}

/// Appends one row per cut-line point: distance along the line, position, the
/// bilinearly interpolated pw, d and displacement, and the effective stress σ' of the
/// element holding the point (its mean, tension positive).
fn sample_profiles(sim: &Simulation, setup: &CaseSetup, rows: &mut Vec<Vec<String>>) {
    let mesh = &sim.hm.setup.mesh;
    let (u, p) = sim.hm.split_state(&sim.state.x);
    let stress = sim.hm.element_stress(&sim.state.x, &sim.state.d);
    let (xs, ys) = mesh.lines();
    let nx = xs.len() - 1;
    let cell = |lines: &[f64], v: f64| lines.partition_point(|&l| l <= v).clamp(1, lines.len() - 1) - 1;
    for (name, pts) in &setup.profiles {
        for pt in pts {
            let (i, j) = (cell(xs, pt[0]), cell(ys, pt[1]));
            let (nodes, sigma) = (mesh.elems()[j * nx + i], stress[j * nx + i]);
            let (a, b) = (
                (pt[0] - xs[i]) / (xs[i + 1] - xs[i]),
                (pt[1] - ys[j]) / (ys[j + 1] - ys[j]),
            );
            let w = [(1.0 - a) * (1.0 - b), a * (1.0 - b), a * b, (1.0 - a) * b];
            let at = |f: &dyn Fn(usize) -> f64| -> f64 { (0..4).map(|k| w[k] * f(nodes[k])).sum() };
            let s = (pt[0] - pts[0][0]).hypot(pt[1] - pts[0][1]);
            rows.push(vec![
                name.clone(),
                format!("{}", sim.state.t),
                format!("{}", s * 1e3),
                format!("{}", pt[0] * 1e3),
                format!("{}", pt[1] * 1e3),
                format!("{}", at(&|n| p[n]) / 1e6),
                format!("{}", at(&|n| sim.state.d[n])),
                format!("{}", at(&|n| u[n][0]) * 1e3),
                format!("{}", at(&|n| u[n][1]) * 1e3),
                format!("{}", sigma.xx / 1e6),
                format!("{}", sigma.yy / 1e6),
                format!("{}", sigma.xy / 1e6),
            ]);
        }
    }
}

fn elem_mean(nodes: &[usize; 4], v: &[f64]) -> f64 {
    0.25 * nodes.iter().map(|&n| v[n]).sum::<f64>()
}

fn sample(sim: &Simulation, setup: &CaseSetup) -> Sample {
    let mesh = &sim.hm.setup.mesh;
    let (u, p) = sim.hm.split_state(&sim.state.x);
    let (mut pa, mut area) = (0.0, 0.0);
    for &e in &setup.injection_elems {
        let a = sim.hm.geometry.elems[e].area();
        pa += a * elem_mean(&mesh.elems()[e], &p);
        area += a;
    }
    Sample {
        t: sim.state.t,
        p_inj: if area > 0.0 { pa / area } else { f64::NAN },
        max_d: sim.state.d.iter().copied().fold(0.0, f64::max),
        fracture_length: fracture_shape(sim, setup).map_or(0.0, |f| f.length),
        monitors: setup
            .monitors
            .iter()
            .map(|&(_, n)| MonitorValue {
                pw: p[n],
                uy: u[n][1],
                d: sim.state.d[n],
            })
            .collect(),
    }
}

/// Centroids and areas of the cracked elements outside the source zones.
fn cracked(sim: &Simulation, setup: &CaseSetup) -> Vec<([f64; 2], f64)> {
    let mesh = &sim.hm.setup.mesh;
    (0..mesh.n_elems())
        .filter(|e| setup.source_elems.binary_search(e).is_err())
        .filter(|&e| elem_mean(&mesh.elems()[e], &sim.state.d) >= CRACKED)
        .map(|e| (mesh.elem_centroid(e), sim.hm.geometry.elems[e].area()))
        .collect()
}

fn fracture_shape(sim: &Simulation, setup: &CaseSetup) -> Option<FractureShape> {
    let cells = cracked(sim, setup);
    if cells.is_empty() {
        return None;
    }
    let mesh = &sim.hm.setup.mesh;
    // Origin: the injection zones' centre height on the symmetry axis (x = 0).
    let oy = if setup.injection_elems.is_empty() {
        0.5 * mesh.height()
    } else {
        setup
            .injection_elems
            .iter()
            .map(|&e| mesh.elem_centroid(e)[1])
            .sum::<f64>()
            / setup.injection_elems.len() as f64
    };
    let area: f64 = cells.iter().map(|c| c.1).sum();
    let length = cells.iter().map(|(c, _)| c[0].hypot(c[1] - oy)).fold(0.0, f64::max);
    // Principal axis of the second moment of the cracked region about the origin: a
    // fracture running from the axis along x reads 0°, one growing up and down 90°.
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for ([x, y], a) in &cells {
        let dy = y - oy;
        sxx += a * x * x;
        syy += a * dy * dy;
        sxy += a * x * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some(FractureShape {
        length,
        angle_deg: angle.to_degrees().rem_euclid(180.0),
        band_width: if length > 0.0 { area / length } else { 0.0 },
        area,
    })
}

/// Whether a cracked element touches the right, top or bottom side.
fn touches_outer_side(sim: &Simulation, setup: &CaseSetup) -> bool {
    let mesh = &sim.hm.setup.mesh;
    let (w, h) = (mesh.width(), mesh.height());
    let tol = 1e-9 * w.max(h);
    (0..mesh.n_elems())
        .filter(|e| setup.source_elems.binary_search(e).is_err())
        .any(|e| {
            let nodes = mesh.elems()[e];
            elem_mean(&nodes, &sim.state.d) >= CRACKED
                && nodes.iter().any(|&n| {
                    let [x, y] = mesh.nodes()[n];
                    x >= w - tol || y <= tol || y >= h - tol
                })
        })
}

/// Orientation of a fracture from its principal-axis angle.
pub fn orientation(f: Option<&FractureShape>) -> &'static str {
    match f {
        None => "none",
        Some(f) => {
            let a = f.angle_deg;
            if !(30.0..=150.0).contains(&a) {
                "horizontal"
            } else if (60.0..=120.0).contains(&a) {
                "vertical"
            } else {
                "inclined"
            }
        }
    }
}

/// Nodal coordinates, d and pw of the last state (for figures and quick post-processing).
/// Nodal x, y, d and pw of the current state (`final_state.csv`, `snapshots/state_<t>.csv`).
fn write_nodal_state(sim: &Simulation, path: &Path) -> std::io::Result<()> {
    let (_, p) = sim.hm.split_state(&sim.state.x);
    let rows: Vec<Vec<String>> = sim
        .hm
        .setup
        .mesh
        .nodes()
        .iter()
        .enumerate()
        .map(|(n, xy)| {
            vec![
                format!("{}", sim.state.t),
                format!("{}", xy[0]),
                format!("{}", xy[1]),
                format!("{}", sim.state.d[n]),
                format!("{}", p[n]),
            ]
        })
        .collect();
    write_csv(path, &["t_s", "x_m", "y_m", "d", "pw_pa"], &rows)
}

/// The leading columns of `timeseries.csv`; each monitor adds `<name>_pw_mpa`,
/// `<name>_uy_mm` and `<name>_d`.
const SERIES_COLUMNS: [&str; 4] = ["t_s", "p_inj_mpa", "max_d", "fracture_length_mm"];

/// Reads a `timeseries.csv` as written by a run: the monitor names and the samples, in SI
/// units. An error names the file and what is wrong with it.
pub fn read_timeseries(path: &Path) -> Result<(Vec<String>, Vec<Sample>), String> {
    let at = |what: String| format!("{}: {what}", path.display());
    let mut reader = csv::Reader::from_path(path).map_err(|e| at(e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| at(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.len() < SERIES_COLUMNS.len()
        || header[..SERIES_COLUMNS.len()] != SERIES_COLUMNS
        || !(header.len() - SERIES_COLUMNS.len()).is_multiple_of(3)
    {
        return Err(at(format!("unexpected header {}", header.join(","))));
    }
    let mut names = Vec::new();
    for triple in header[SERIES_COLUMNS.len()..].chunks(3) {
        let name = triple[0]
            .strip_suffix("_pw_mpa")
            .filter(|n| triple[1] == format!("{n}_uy_mm") && triple[2] == format!("{n}_d"))
            .ok_or_else(|| at(format!("unexpected monitor columns {}", triple.join(","))))?;
        names.push(name.to_string());
    }
    let mut samples = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let record = record.map_err(|e| at(e.to_string()))?;
        let v = record
            .iter()
            .map(|x| x.parse::<f64>())
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| at(format!("row {}: {e}", i + 2)))?;
        if v.len() != header.len() {
            return Err(at(format!(
                "row {}: {} values for {} columns",
                i + 2,
                v.len(),
                header.len()
            )));
        }
        samples.push(Sample {
            t: v[0],
            p_inj: v[1] * 1e6,
            max_d: v[2],
            fracture_length: v[3] * 1e-3,
            monitors: v[SERIES_COLUMNS.len()..]
                .chunks(3)
                .map(|m| MonitorValue {
                    pw: m[0] * 1e6,
                    uy: m[1] * 1e-3,
                    d: m[2],
                })
                .collect(),
        });
    }
    Ok((names, samples))
}

fn write_timeseries(monitor_names: &[String], samples: &[Sample], path: &Path) -> std::io::Result<()> {
    let mut header: Vec<String> = SERIES_COLUMNS.iter().map(|c| c.to_string()).collect();
    for m in monitor_names {
        header.push(format!("{m}_pw_mpa"));
        header.push(format!("{m}_uy_mm"));
        header.push(format!("{m}_d"));
    }
    let rows: Vec<Vec<String>> = samples
        .iter()
        .map(|s| {
            let mut r = vec![
                format!("{}", s.t),
                format!("{}", s.p_inj / 1e6),
                format!("{}", s.max_d),
                format!("{}", s.fracture_length * 1e3),
            ];
            for m in &s.monitors {
                r.push(format!("{}", m.pw / 1e6));
                r.push(format!("{}", m.uy * 1e3));
                r.push(format!("{}", m.d));
            }
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(path, &h, &rows)
}
