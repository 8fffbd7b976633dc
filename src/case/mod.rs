//! Runs one case: builds its simulation from a validated [`CaseSpec`], steps it to the
//! end time, and writes its time series, fields, profiles and log. This is where the
//! study layer meets the solver: `run(spec, dir, stops, checkpoints, progress, should_stop)
//! → CaseOutcome`.
//!
//! Every write is checked: a result that could not be written makes the case fail with
//! a message naming the file, so the summary never shows a case as complete when part of
//! it is missing.

pub mod build;
pub mod checkpoint;
pub mod cut;
pub mod inventory;
pub mod log;
pub mod metrics;
pub mod record;
pub mod series;
pub mod snapshot;

pub use build::{build, Built, Probes};
pub use checkpoint::Checkpoint;
pub use metrics::{orientation, FractureShape, CRACKED};
pub use record::{MassTally, Record};
pub use series::{read_timeseries, time_label, MonitorValue, Sample, SERIES_COLUMNS};

use crate::output::fields::FieldWriter;
use crate::solver::simulation::{Simulation, Timings};
use crate::spec::CaseSpec;
use cut::CutMetrics;
use inventory::{Counted, Inventory};
use log::CaseLog;
use metrics::{fracture_shape, sample, touches_outer_side};
use series::write_timeseries;
use snapshot::{profile_columns, sample_profiles, write_nodal_state};
use std::path::Path;
use std::time::Instant;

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
    /// Could not be set up, stopped before its end time, or could not write a result (its
    /// last good state is written where possible).
    Failed(String),
    /// Stopped between steps when asked to (Ctrl-C); its last good state is written.
    Interrupted,
}

/// Wall-clock seconds between rewrites of a running case's `timeseries.csv`.
const SERIES_WRITE_INTERVAL_S: f64 = 10.0;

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
    /// Largest relative error of the water balance over the steps (None without flow or
    /// before the first step).
    pub mass_error_max_water: Option<f64>,
    /// The same for the gas (None unless two-phase).
    pub mass_error_max_gas: Option<f64>,
    /// Each fluid's inventory against its cumulated balance at every accepted step
    /// (two-phase runs; None otherwise): the largest relative error and the last gap.
    pub inventory_water: Option<InventoryOutcome>,
    pub inventory_gas: Option<InventoryOutcome>,
    /// Smallest nodal gas pressure of any accepted step, Pa (None unless two-phase): an
    /// absolute pressure, so a negative value marks a non-physical state.
    pub pg_min: Option<f64>,
    /// Largest nodal gas pressure of any accepted step, Pa (None unless two-phase).
    pub pg_max: Option<f64>,
    /// Water and gas were solved for (the summary then has the gas columns).
    pub two_phase: bool,
    /// What the summary reads off each cut line at the last state (`outputs.profiles`).
    pub cuts: Vec<(String, CutMetrics)>,
    /// Where the solver's time went (zero for a case read back from its files).
    pub timings: Timings,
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
            mass_error_max_water: None,
            mass_error_max_gas: None,
            inventory_water: None,
            inventory_gas: None,
            pg_min: None,
            pg_max: None,
            two_phase: false,
            cuts: Vec::new(),
            timings: Timings::default(),
        }
    }
}

/// What a fluid's [`Inventory`] found over a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InventoryOutcome {
    /// The largest |mass(t) − mass(0) − (injected − outflow)| over its scale, at any
    /// accepted step.
    pub max_relative_error: f64,
    /// mass − mass(0) − (injected − outflow) at the last state, kg/m: negative where fluid
    /// vanished, positive where it was created.
    pub gap: f64,
}

impl InventoryOutcome {
    fn of(i: &Inventory) -> Option<Self> {
        i.max_relative_error.map(|max_relative_error| Self {
            max_relative_error,
            gap: i.gap,
        })
    }
}

/// The first failure of a run; later ones are not allowed to hide it.
fn fail(status: &mut Status, message: String) {
    if *status == Status::Ok {
        *status = Status::Failed(message);
    }
}

/// How a run keeps its checkpoint (`checkpoint.bin` in its folder, see [`checkpoint`])
/// and where it starts.
pub struct Checkpointing {
    /// Of the case file run ([`checkpoint::fingerprint`]): a checkpoint of another is refused.
    pub fingerprint: u64,
    pub start: Start,
}

/// What happens to a refused checkpoint, for the log and the console.
fn kept_note() -> String {
    format!("kept as {}; starting from t = 0", checkpoint::REFUSED_FILE)
}

/// Where a run starts.
pub enum Start {
    /// From t = 0; `refused` says why the folder's checkpoint was not used, for the log.
    /// A refused checkpoint is kept as [`checkpoint::REFUSED_FILE`], any other removed.
    Fresh { refused: Option<String> },
    /// From a checkpoint of this very case.
    Resume(Box<Checkpoint>),
}

impl Checkpointing {
    /// Continues from `dir`'s checkpoint with `resume` when it is one of the case file
    /// with `fingerprint`; otherwise starts from t = 0.
    pub fn new(dir: &Path, fingerprint: u64, resume: bool) -> Self {
        let start = if !resume {
            Start::Fresh { refused: None }
        } else {
            match checkpoint::read(dir, fingerprint) {
                Ok(Some(c)) => Start::Resume(Box::new(c)),
                Ok(None) => Start::Fresh { refused: None },
                Err(e) => Start::Fresh {
                    refused: Some(e.to_string()),
                },
            }
        };
        Self { fingerprint, start }
    }

    /// Where the run starts, for the console: from which time, or why the checkpoint in
    /// the folder was not used (None for a plain fresh start).
    pub fn describe(&self) -> Option<String> {
        match &self.start {
            Start::Resume(c) => Some(format!(
                "resuming from its checkpoint at t = {:.6e} s ({} steps done)",
                c.carried.state.t, c.record.steps
            )),
            Start::Fresh { refused: Some(why) } => Some(format!("checkpoint not used: {why}; {}", kept_note())),
            Start::Fresh { refused: None } => None,
        }
    }
}

/// Runs a case into `dir` (which must exist), reporting progress after every step. The
/// steps land on every `outputs.fields_at` time and on every time in `stops` (the times
/// the study's metrics are read at), so that a value "at t" is the state at t.
/// `should_stop` is asked before every step: true ends the case as [`Status::Interrupted`].
///
/// With `checkpoints` (and `outputs.checkpoint_every` not `none`) the run writes a
/// checkpoint every `checkpoint_every` of wall time, when it is stopped and when it
/// finishes, and removes it when it fails (a failure would repeat); it starts where
/// `checkpoints.start` says.
pub fn run(
    spec: &CaseSpec,
    dir: &Path,
    stops: &[f64],
    checkpoints: Option<Checkpointing>,
    mut progress: impl FnMut(Progress),
    should_stop: &dyn Fn() -> bool,
) -> CaseOutcome {
    let start = Instant::now();
    let Built { mut sim, probes } = match build(spec) {
        Ok(b) => b,
        Err(e) => return CaseOutcome::failed_setup(format!("invalid case: {e}"), start.elapsed().as_secs_f64()),
    };
    let every = spec.outputs.checkpoint_every;
    let (fingerprint, mut resumed) = match checkpoints {
        Some(c) if every.is_some() => (Some(c.fingerprint), c.start),
        _ => (None, Start::Fresh { refused: None }),
    };
    sim.set_clean_step_boundaries(fingerprint.is_some());
    if let Start::Resume(c) = &resumed {
        if let Err(e) = sim.restore(c.carried.clone()) {
            let refused = format!("{}: does not fit the case: {e}", dir.join(checkpoint::FILE).display());
            resumed = Start::Fresh { refused: Some(refused) };
            sim = match build(spec) {
                Ok(b) => b.sim,
                Err(e) => return CaseOutcome::failed_setup(format!("invalid case: {e}"), 0.0),
            };
            sim.set_clean_step_boundaries(true);
        }
    }
    let log_path = dir.join("log.txt");
    let opened = match &resumed {
        Start::Resume(c) => CaseLog::resume(&log_path, c.log_len),
        Start::Fresh { .. } => CaseLog::create(&log_path),
    };
    let mut log = match opened {
        Ok(l) => l,
        Err(e) => return CaseOutcome::failed_setup(format!("cannot write log.txt: {e}"), 0.0),
    };
    let monitor_names: Vec<String> = probes.monitors.iter().map(|m| m.0.clone()).collect();
    let series_path = dir.join("timeseries.csv");
    let mut status = Status::Ok;
    let water = Counted::Water {
        density: spec.fluid.density,
    };
    let (mut rec, mut fields, wall_before) = match resumed {
        Start::Resume(c) => {
            log.line(format_args!(
                "resumed from the checkpoint at t = {:.6e} s after {} steps (written by {})",
                sim.state.t, c.record.steps, c.written_by
            ));
            let fields = match FieldWriter::resume(dir, &c.field_times) {
                Ok(f) => f,
                Err(e) => return CaseOutcome::failed_setup(format!("cannot create fields/: {e}"), 0.0),
            };
            (c.record, fields, c.wall_s)
        }
        Start::Fresh { refused } => {
            // A refused checkpoint is kept (it may hold hours of a run that a fixed or
            // older program can continue); any other is of a run this one replaces.
            let cleared = match refused {
                Some(_) => checkpoint::set_aside(dir),
                None => checkpoint::remove(dir),
            };
            if let Err(e) = cleared {
                return CaseOutcome::failed_setup(format!("cannot move or remove {}: {e}", checkpoint::FILE), 0.0);
            }
            log.describe(&sim, spec);
            if let Some(why) = refused {
                log.line(format_args!("checkpoint not used: {why}; {}", kept_note()));
            }
            let mut fields = match FieldWriter::new(dir) {
                Ok(f) => f,
                Err(e) => return CaseOutcome::failed_setup(format!("cannot create fields/: {e}"), 0.0),
            };
            if let Err(e) = fields.write(&sim.hm, &sim.state.x, &sim.state.d, 0.0) {
                fail(&mut status, format!("cannot write fields: {e}"));
            }
            // Two-phase runs: each fluid's inventory, from the state alone.
            let inventories = sim
                .hm
                .fluid_content(&sim.state.x, &sim.state.d)
                .map(|c| (Inventory::new(&c, water), Inventory::new(&c, Counted::Gas)));
            let rec = Record {
                samples: vec![sample(&sim, &probes)],
                inventories,
                ..Record::default()
            };
            (rec, fields, 0.0)
        }
    };
    let mut last_series_write = Instant::now();
    let mut last_checkpoint = Instant::now();
    // The step count of the last checkpoint written (none is written twice).
    let mut checkpointed = None;
    // Checkpoints written by this run and the wall time they took, s (logged at the end, so
    // that their cost can be read against the case's).
    let mut checkpoint_cost = (0usize, 0.0f64);
    let mut save = |sim: &Simulation, rec: &Record, fields: &FieldWriter, log: &mut CaseLog, status: &mut Status| {
        let Some(fingerprint) = fingerprint else { return };
        if checkpointed == Some(rec.steps) {
            return;
        }
        let began = Instant::now();
        let parts = checkpoint::Parts {
            carried: &sim.carried(),
            record: rec,
            field_times: &fields.times(),
            log_len: log.written(),
            wall_s: wall_before + start.elapsed().as_secs_f64(),
        };
        match checkpoint::write(dir, fingerprint, &parts) {
            Ok(()) => {
                checkpointed = Some(rec.steps);
                let took = began.elapsed().as_secs_f64();
                checkpoint_cost = (checkpoint_cost.0 + 1, checkpoint_cost.1 + took);
                log.line(format_args!(
                    "checkpoint at t = {:.6e} s after {} steps written in {:.3} s",
                    sim.state.t, rec.steps, took
                ));
            }
            Err(e) => fail(status, format!("cannot write {}: {e}", checkpoint::FILE)),
        }
    };
    let mut x_start = sim.state.x.clone();
    let mut d_start = sim.state.d.clone();
    let mut landings: Vec<f64> = spec
        .outputs
        .fields_at
        .iter()
        .chain(stops)
        .copied()
        .filter(|&t| t < spec.end)
        .collect();
    landings.sort_by(f64::total_cmp);
    while status == Status::Ok && sim.state.t < spec.end * (1.0 - 1e-12) {
        if should_stop() {
            save(&sim, &rec, &fields, &mut log, &mut status);
            if status == Status::Ok {
                status = Status::Interrupted;
            }
            continue;
        }
        let stop = landings
            .iter()
            .copied()
            .find(|&tl| tl > sim.state.t * (1.0 + 1e-12))
            .unwrap_or(spec.end);
        x_start.clone_from(&sim.state.x);
        d_start.clone_from(&sim.state.d);
        match sim.advance(stop) {
            Ok(step) => {
                rec.steps += 1;
                rec.rejected += step.rejections.len();
                log.step(&step);
                let hm_step = sim
                    .hm
                    .step(&x_start, &sim.state.d, sim.state.t, step.dt)
                    .with_start_damage(&d_start);
                let b = hm_step.balances(&sim.state.x);
                if let Some(b) = b.water {
                    rec.water.add(&b);
                    log.balance("water", &b, &rec.water);
                }
                if let Some(b) = b.gas {
                    rec.gas.add(&b);
                    log.balance("gas", &b, &rec.gas);
                }
                if let (Some((iw, ig)), Some(c)) = (
                    rec.inventories.as_mut(),
                    sim.hm.fluid_content(&sim.state.x, &sim.state.d),
                ) {
                    iw.check(&c, water, &rec.water.total);
                    ig.check(&c, Counted::Gas, &rec.gas.total);
                    log.inventory(iw, ig);
                }
                if let Some((low, high)) = sim.hm.gas_pressure_range(&sim.state.x) {
                    rec.pg_min = Some(rec.pg_min.map_or(low, |m| m.min(low)));
                    rec.pg_max = Some(rec.pg_max.map_or(high, |m| m.max(high)));
                }
                if let Some(e) = log.take_error() {
                    fail(&mut status, format!("cannot write log.txt: {e}"));
                }
                if rec.boundary_reached.is_none() && touches_outer_side(&sim, &probes) {
                    rec.boundary_reached = Some(sim.state.t);
                }
                rec.samples.push(sample(&sim, &probes));
                // A long case keeps a current time series on disk (rewritten atomically), so
                // that stopping it early loses nothing already computed.
                if last_series_write.elapsed().as_secs_f64() > SERIES_WRITE_INTERVAL_S {
                    if let Err(e) = write_timeseries(&monitor_names, &rec.samples, &series_path) {
                        fail(&mut status, format!("cannot write timeseries.csv: {e}"));
                    }
                    last_series_write = Instant::now();
                }
                let fields_at = &spec.outputs.fields_at;
                if fields_at
                    .get(rec.next_field)
                    .is_some_and(|&tf| sim.state.t >= tf * (1.0 - 1e-12))
                {
                    let label = time_label(fields_at[rec.next_field]);
                    rec.next_field += 1;
                    sample_profiles(&sim, &spec.outputs.profiles, &mut rec.profile_rows);
                    if let Err(e) = fields.write(&sim.hm, &sim.state.x, &sim.state.d, sim.state.t) {
                        fail(&mut status, format!("cannot write fields: {e}"));
                    }
                    let snapshot = dir.join("snapshots").join(format!("state_{label}.csv"));
                    if let Err(e) =
                        std::fs::create_dir_all(dir.join("snapshots")).and_then(|()| write_nodal_state(&sim, &snapshot))
                    {
                        fail(&mut status, format!("cannot write {}: {e}", snapshot.display()));
                    }
                }
                if every.is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s) && status == Status::Ok {
                    save(&sim, &rec, &fields, &mut log, &mut status);
                    last_checkpoint = Instant::now();
                }
                progress(Progress {
                    t: sim.state.t,
                    end: spec.end,
                    dt: step.dt,
                    staggered_iterations: step.staggered_iterations,
                    rejected: rec.rejected,
                });
            }
            Err(f) => {
                rec.rejected += f.rejections.len();
                for r in &f.rejections {
                    log.line(format_args!(
                        "rejected t = {:.6e} s, dt = {:.3e} s: {}",
                        r.t, r.dt, r.reason
                    ));
                }
                log.line(format_args!("FAILED: step {}: {f}", rec.steps + 1));
                fail(&mut status, format!("step {}: {f}", rec.steps + 1));
            }
        }
    }
    // A finished case keeps its final checkpoint (a later resume finds nothing to do);
    // a failed one none, since continuing would fail again.
    match status {
        Status::Ok => save(&sim, &rec, &fields, &mut log, &mut status),
        Status::Failed(_) if fingerprint.is_some() => {
            if let Err(e) = checkpoint::remove(dir) {
                log.line(format_args!("cannot remove {}: {e}", checkpoint::FILE));
            }
        }
        _ => {}
    }
    // The last good state, whether the case finished or not.
    if let Err(e) = fields.write(&sim.hm, &sim.state.x, &sim.state.d, sim.state.t) {
        fail(&mut status, format!("cannot write fields: {e}"));
    }
    let mut cuts = Vec::new();
    if !spec.outputs.profiles.is_empty() {
        let end = sample_profiles(&sim, &spec.outputs.profiles, &mut rec.profile_rows);
        cuts = spec
            .outputs
            .profiles
            .iter()
            .zip(&end)
            .map(|((name, _), c)| (name.clone(), c.metrics()))
            .collect();
        if let Err(e) = crate::output::write_csv(
            &dir.join("profiles.csv"),
            &profile_columns(sim.hm.is_two_phase()),
            &rec.profile_rows,
        ) {
            fail(&mut status, format!("cannot write profiles.csv: {e}"));
        }
    }
    if let Err(e) = write_nodal_state(&sim, &dir.join("final_state.csv")) {
        fail(&mut status, format!("cannot write final_state.csv: {e}"));
    }
    let fracture = fracture_shape(&sim, &probes);
    let wall_s = wall_before + start.elapsed().as_secs_f64();
    if checkpoint_cost.0 > 0 {
        let run_s = start.elapsed().as_secs_f64();
        log.line(format_args!(
            "checkpoints: {} written in {:.3} s, {:.3} % of this run's {:.1} s",
            checkpoint_cost.0,
            checkpoint_cost.1,
            100.0 * checkpoint_cost.1 / run_s,
            run_s
        ));
    }
    log.timings(&sim, rec.steps, rec.rejected, wall_s);
    if let Some(e) = log.take_error() {
        fail(&mut status, format!("cannot write log.txt: {e}"));
    }
    if let Err(e) = write_timeseries(&monitor_names, &rec.samples, &series_path) {
        fail(&mut status, format!("cannot write timeseries.csv: {e}"));
    }
    CaseOutcome {
        status,
        monitor_names,
        fracture,
        boundary_reached: rec.boundary_reached,
        pw0: spec.pw0(),
        least_stress: spec.initial.least_stress(),
        steps: rec.steps,
        rejected_steps: rec.rejected,
        wall_s,
        mass_error_max_water: rec.water.max_relative_error,
        mass_error_max_gas: rec.gas.max_relative_error,
        inventory_water: rec.inventories.as_ref().and_then(|(w, _)| InventoryOutcome::of(w)),
        inventory_gas: rec.inventories.as_ref().and_then(|(_, g)| InventoryOutcome::of(g)),
        pg_min: rec.pg_min,
        pg_max: rec.pg_max,
        two_phase: sim.hm.is_two_phase(),
        cuts,
        timings: sim.timings(),
        samples: rec.samples,
    }
}
