//! A case's `log.txt`: the resolved parameters with units, every step and every rejected
//! step with its reason, and where the time went. A failed write is kept and reported,
//! so that a case whose log could not be written does not pass as complete.

use crate::model::hm::FluidBalance;
use crate::solver::simulation::{Simulation, StepLog};
use crate::spec::CaseSpec;
use std::fmt;
use std::fs::File;
use std::io::{self, BufWriter, Seek, Write};
use std::path::Path;

/// `log.txt`, flushed after every line so that a long case can be followed with `tail -f`.
pub struct CaseLog {
    out: BufWriter<File>,
    error: Option<io::Error>,
    /// Bytes in the file (a checkpoint records it).
    len: u64,
}

impl CaseLog {
    pub fn create(path: &Path) -> io::Result<Self> {
        Ok(Self {
            out: BufWriter::new(File::create(path)?),
            error: None,
            len: 0,
        })
    }

    /// Continues the log of a run that a checkpoint holds: what was written after it
    /// (`len` bytes) is cut off, so the log reads as one run's (a log shorter than that
    /// is kept whole).
    pub fn resume(path: &Path, len: u64) -> io::Result<Self> {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)?;
        let len = len.min(file.metadata()?.len());
        file.set_len(len)?;
        let mut out = BufWriter::new(file);
        out.seek(io::SeekFrom::Start(len))?;
        Ok(Self { out, error: None, len })
    }

    /// Bytes in the file so far.
    pub fn written(&self) -> u64 {
        self.len
    }

    /// Writes one line; the first failure is kept for [`CaseLog::take_error`].
    pub fn line(&mut self, text: fmt::Arguments) {
        if self.error.is_none() {
            let line = format!("{text}\n");
            match self.out.write_all(line.as_bytes()).and_then(|()| self.out.flush()) {
                Ok(()) => self.len += line.len() as u64,
                Err(e) => self.error = Some(e),
            }
        }
    }

    /// The first write that failed, if any.
    pub fn take_error(&mut self) -> Option<io::Error> {
        self.error.take()
    }

    pub fn step(&mut self, step: &StepLog) {
        for r in &step.rejections {
            self.line(format_args!(
                "rejected t = {:.6e} s, dt = {:.3e} s: {}",
                r.t, r.dt, r.reason
            ));
        }
        for f in &step.fallbacks {
            self.line(format_args!(
                "fallback t = {:.6e} s, dt = {:.3e} s: {}; solved staggered",
                f.t, f.dt, f.reason
            ));
        }
        let how = if step.monolithic {
            "monolithic".to_string()
        } else {
            match step.extrapolations {
                0 => format!("{} staggered", step.staggered_iterations),
                k => format!("{} staggered ({k} extrapolated)", step.staggered_iterations),
            }
        };
        self.line(format_args!(
            "step t = {:.6e} s, dt = {:.3e} s, {how}, {} Newton, max|dd| = {:.3e}{}",
            step.t,
            step.dt,
            step.newton_iterations,
            step.max_dd,
            step.note.as_deref().map(|n| format!(" ({n})")).unwrap_or_default()
        ));
    }

    /// The balance of one fluid (`name`) over a step and over the run so far, kg/m.
    pub fn balance(&mut self, name: &str, step: &FluidBalance, run: &super::MassTally) {
        let t = &run.total;
        self.line(format_args!(
            "  {name}, kg/m: injected {:.6e}, stored {:.6e}, outflow {:.6e}, relative error {:.2e}; \
             since t = 0: injected {:.6e}, stored {:.6e}, outflow {:.6e}",
            step.injected,
            step.stored,
            step.outflow,
            step.relative_error(),
            t.injected,
            t.stored,
            t.outflow
        ));
    }

    /// Each fluid's inventory after a step: the gap between the mass held and the mass
    /// that the balances say entered and left, since t = 0.
    pub fn inventory(&mut self, water: &super::Inventory, gas: &super::Inventory) {
        self.line(format_args!(
            "  inventory, kg/m: water gap {:.3e}, gas gap {:.3e}; largest relative errors water {:.2e}, gas {:.2e}",
            water.gap,
            gas.gap,
            water.max_relative_error.unwrap_or(0.0),
            gas.max_relative_error.unwrap_or(0.0)
        ));
    }

    /// The resolved parameters of a case, with units, for the top of its log.
    pub fn describe(&mut self, sim: &Simulation, spec: &CaseSpec) {
        let hm = &sim.hm.setup;
        self.line(format_args!(
            "mesh: {} elements, {} nodes; HM dofs {}; flow {:?}; stabilisation {:?}",
            hm.mesh.n_elems(),
            hm.mesh.n_nodes(),
            sim.hm.dofs.n_dofs(),
            hm.flow,
            hm.stabilisation
        ));
        for (i, m) in hm.materials.iter().enumerate() {
            self.line(format_args!(
                "material {i}: E = {:.4e} Pa, nu = {:.4}, porosity = {}, k = {:.4e} m^2, mu_w = {:.3e} Pa s, K_w = {:.4e} Pa",
                m.elastic.young(),
                m.elastic.poisson(),
                m.porosity,
                m.permeability,
                m.viscosity,
                m.fluid_bulk
            ));
        }
        self.line(format_args!(
            "initial: pw0 = {:.4e} Pa, sigma0 (tension +) = ({:.4e}, {:.4e}, {:.4e}) Pa\nfracture: {:?}, l = {:.4e} m, split {:?}, k = {:e}",
            spec.pw0(),
            hm.sigma0.xx,
            hm.sigma0.yy,
            hm.sigma0.xy,
            sim.pf.setup.criterion,
            sim.pf.setup.length,
            hm.split,
            hm.degradation_k
        ));
        self.line(format_args!(
            "boundaries: {:?}\nsettings: {:?}\nend time {:.4e} s",
            hm.boundaries, sim.settings, spec.end
        ));
    }

    /// The closing lines: how the case ended and where the time went.
    pub fn timings(&mut self, sim: &Simulation, steps: usize, rejected: usize, wall_s: f64) {
        self.line(format_args!(
            "end: t = {:.6e} s, {steps} steps, {rejected} rejected, {wall_s:.2} s wall",
            sim.state.t
        ));
        let tm = sim.timings();
        let (hs, ps) = (tm.hm_solver, tm.pf_solver);
        self.line(format_args!(
            "time: HM Newton {:.2} s (factorisations {:.2} s: {} numeric; solves {:.2} s, {} GMRES iterations, \
             {} LU fallbacks), phase field {:.2} s (factorisations {:.2} s), driving force {:.2} s; \
             {} staggered iterations in all ({} Newton solves accepted at the round-off floor, \
             {} redone with plain Newton after chord steps failed)",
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
            tm.newton_at_floor,
            tm.plain_newton_retries
        ));
        if tm.monolithic_iterations + tm.fallback_steps > 0 {
            let ms = &tm.monolithic_solver;
            self.line(format_args!(
                "monolithic: {:.2} s, {} coupled Newton corrections, {} factorisations ({:.2} s), \
                 {} attempts solved staggered after coupled Newton failed",
                tm.monolithic_s,
                tm.monolithic_iterations,
                ms.n_numeric,
                ms.symbolic_s + ms.numeric_s,
                tm.fallback_steps
            ));
        }
    }
}
