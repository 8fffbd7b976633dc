//! `bentofrac bench`: where the time goes, single-threaded — a u–p Newton iteration and a
//! phase-field solve on square meshes of growing size, staggered HM–phase-field steps on
//! the paper's mesh, and whole cases of study files (optionally refined or cut short).
//! Prints tables and returns the same figures as [`BenchRow`]s, which `bentofrac bench`
//! writes to a CSV; nothing here is a test.

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method};
use crate::material::elasticity::{Elastic, Sym2};
use crate::mesh::{AxisSegment, Corner, Mesh, MeshSpec, Rect};
use crate::model::boundary::{Boundaries, FixedPoint, FlowBc, MechanicalBc, SideBc};
use crate::model::hm::{Flow, HmProblem, HmSetup, Hydraulics, PoroMaterial};
use crate::model::phase_field::{Criterion, PhaseFieldProblem, PhaseFieldSetup, RankineStress, ReactionMass};
use crate::solver::newton::{LinearSolver, NewtonSettings, NonlinearProblem};
use crate::solver::simulation::{Scheme, Simulation, SolverSettings};
use crate::verify::terzaghi::Terzaghi;
use std::time::Instant;

/// One measured figure, for `bench.csv`: which table, which case, what, value, unit.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchRow {
    pub table: &'static str,
    pub case: String,
    pub quantity: String,
    pub value: f64,
    pub unit: &'static str,
}

impl BenchRow {
    fn new(table: &'static str, case: &str, quantity: &str, value: f64, unit: &'static str) -> Self {
        Self {
            table,
            case: case.to_string(),
            quantity: quantity.to_string(),
            value,
            unit,
        }
    }
}

/// The machine the figures were measured on: usable cores and the CPU model.
pub fn machine() -> Vec<BenchRow> {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines().find_map(|l| {
                l.strip_prefix("model name")
                    .map(|r| r.trim_start_matches([' ', '\t', ':']).to_string())
            })
        })
        .unwrap_or_else(|| "unknown".into());
    vec![BenchRow::new("machine", &cpu, "cores", cores as f64, "")]
}

/// Timings of one kernel on one mesh size, seconds (assembly and factorisation are per
/// call; `pattern_s` is the set-up of the problem with its sparsity pattern).
#[derive(Clone, Debug)]
pub struct KernelBench {
    pub elements: usize,
    pub dofs: usize,
    pub nnz: usize,
    pub pattern_s: f64,
    pub assembly_s: f64,
    pub symbolic_s: f64,
    pub numeric_s: f64,
    pub solve_s: f64,
}

/// Times pattern construction once, then `repeats` assemblies and factorisations
/// (the first factorisation also pays for the symbolic analysis).
pub fn biot(n: usize, repeats: usize) -> KernelBench {
    let base = Terzaghi::default();
    let mut setup = base.setup();
    setup.mesh = Mesh::uniform(0.05, 0.05, n, n);
    setup.elem_material = vec![0; n * n];
    setup.elem_source = vec![0.0; n * n];
    setup.elem_gas_source = vec![0.0; n * n];
    let t = Instant::now();
    let problem = HmProblem::new(setup);
    let d = vec![0.0; problem.setup.mesh.n_nodes()];
    let pattern_s = t.elapsed().as_secs_f64();
    let x = problem.initial_state(0.0);
    let step = problem.step(&x, &d, 1.0, 1.0);
    let mut sys = SparseSystem::new(&problem.pattern);
    let mut solver = DirectSolver::new(Method::Lu);
    let mut dx = vec![0.0; x.len()];
    let mut assembly_s = 0.0;
    for _ in 0..repeats {
        let t = Instant::now();
        step.assemble(&x, &mut sys);
        assembly_s += t.elapsed().as_secs_f64();
        solver.solve(&problem.pattern, &sys, &mut dx).expect("benchmark solve");
    }
    let st = solver.stats;
    let r = repeats as f64;
    KernelBench {
        elements: n * n,
        dofs: problem.dofs.n_dofs(),
        nnz: problem.pattern.nnz(),
        pattern_s,
        assembly_s: assembly_s / r,
        symbolic_s: st.symbolic_s,
        numeric_s: st.numeric_s / r,
        solve_s: st.solve_s / r,
    }
}

/// The paper's phase field (RFC, σ_cr = 0.5 MPa, ζ = 1) with l = 2h on `mesh`.
fn paper_phase_field(mesh: &Mesh, h: f64) -> PhaseFieldProblem {
    PhaseFieldProblem::new(
        mesh,
        PhaseFieldSetup {
            length: 2.0 * h,
            criterion: Criterion::Rankine {
                sigma_cr: 0.5e6,
                zeta: 1.0,
                stress: RankineStress::Undegraded,
            },
            initial_damage: vec![],
            mass: ReactionMass::Lumped,
            viscosity: 0.0,
        },
    )
    .expect("no initial damage to place")
}

/// Times `repeats` phase-field solves (assembly, Cholesky, substitution) on a square mesh
/// of `n` × `n` elements with a uniform history that damages it partly; the first
/// factorisation also pays for the symbolic analysis.
pub fn phase_field_kernel(n: usize, repeats: usize) -> KernelBench {
    let mesh = Mesh::uniform(0.05, 0.05, n, n);
    let geometry = crate::fem::geometry::MeshGeometry::new(&mesh);
    let h = 0.05 / n as f64;
    let t = Instant::now();
    let pf = paper_phase_field(&mesh, h);
    let pattern_s = t.elapsed().as_secs_f64();
    let history = vec![[0.5; 4]; mesh.n_elems()];
    let mut sys = SparseSystem::new(&pf.pattern);
    let mut solver = DirectSolver::new(Method::Cholesky);
    let mut d = vec![0.0; mesh.n_nodes()];
    let t = Instant::now();
    for _ in 0..repeats {
        let input = crate::model::phase_field::PhaseFieldInput {
            history: &history,
            previous: None,
        };
        pf.solve(&geometry, &mesh, input, &mut solver, &mut sys, &mut d)
            .expect("benchmark phase-field solve");
    }
    let total = t.elapsed().as_secs_f64();
    let st = solver.stats;
    let r = repeats as f64;
    KernelBench {
        elements: n * n,
        dofs: pf.pattern.n(),
        nnz: pf.pattern.nnz(),
        pattern_s,
        assembly_s: (total - st.symbolic_s - st.numeric_s - st.solve_s) / r,
        symbolic_s: st.symbolic_s,
        numeric_s: st.numeric_s / r,
        solve_s: st.solve_s / r,
    }
}

/// Runs the u–p benchmark at about 10k, 40k and 160k DOFs and prints the table, then the
/// factorisations of the paper mesh's HM Jacobian ([`hm_factorisations`]).
pub fn run(repeats: usize) -> Vec<BenchRow> {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut rows = Vec::new();
    for (table, title, sizes, kernel) in [
        (
            "u-p",
            "u–p (Q4P4 + PPP) Newton iteration",
            [57, 115, 230],
            biot as fn(usize, usize) -> KernelBench,
        ),
        (
            "phase-field",
            "Phase field (Q1, Cholesky) solve",
            [100, 200, 400],
            phase_field_kernel,
        ),
    ] {
        println!("\n{title} at about 10k, 40k and 160k DOFs, single-threaded, mean of {repeats} repeats");
        println!(
            "{:>9} {:>8} {:>10} {:>11} {:>12} {:>12} {:>12} {:>10}",
            "elements", "dofs", "nnz", "pattern_ms", "assembly_ms", "symbolic_ms", "numeric_ms", "solve_ms"
        );
        for n in sizes {
            let b = kernel(n, repeats);
            println!(
                "{:>9} {:>8} {:>10} {:>11.1} {:>12.1} {:>12.1} {:>12.1} {:>10.1}",
                b.elements,
                b.dofs,
                b.nnz,
                1e3 * b.pattern_s,
                1e3 * b.assembly_s,
                1e3 * b.symbolic_s,
                1e3 * b.numeric_s,
                1e3 * b.solve_s
            );
            let case = format!("{} dofs", b.dofs);
            rows.extend([
                BenchRow::new(table, &case, "elements", b.elements as f64, ""),
                BenchRow::new(table, &case, "nnz", b.nnz as f64, ""),
                BenchRow::new(table, &case, "pattern", b.pattern_s, "s"),
                BenchRow::new(table, &case, "assembly", b.assembly_s, "s"),
                BenchRow::new(table, &case, "symbolic factorisation", b.symbolic_s, "s"),
                BenchRow::new(table, &case, "numeric factorisation", b.numeric_s, "s"),
                BenchRow::new(table, &case, "solve", b.solve_s, "s"),
            ]);
        }
    }
    rows.extend(hm_factorisations(0.0, repeats));
    rows
}

/// The paper's Sect. 6.1 set-up (MODEL.md, "The paper's set-up"): half domain 25 × 50 mm,
/// 0.25 mm elements in a band around mid-height graded to 2 mm, water injected into
/// the 3 × 0.25 mm zone on the symmetry axis, RFC, boundary pressures σ0 + p0,
/// Kozeny–Carman matrix permeability without fracture flow.
pub fn paper_water_simulation(sigma_v: f64, sigma_h: f64, hydraulics: Hydraulics, linear: LinearSolver) -> Simulation {
    let (h, p0) = (0.25e-3, 1e6);
    let zone = Rect::new(0.0, 3e-3, 0.025 - 0.5 * h, 0.025 + 0.5 * h);
    let mesh = Mesh::build(&MeshSpec {
        x: vec![AxisSegment::uniform(0.025, h)],
        y: vec![
            AxisSegment::graded(0.019875, 2e-3, h),
            AxisSegment::uniform(0.01025, h),
            AxisSegment::graded(0.019875, h, 2e-3),
        ],
        zones: vec![zone],
    })
    .expect("paper mesh");
    let mut source = vec![0.0; mesh.n_elems()];
    for e in mesh.elems_in(&zone).expect("injection zone") {
        source[e] = 0.3;
    }
    let outer = |p: f64| SideBc::new(MechanicalBc::Pressure(p + p0), FlowBc::Pressure(p0));
    let outer_bcs = Boundaries {
        left: SideBc::new(MechanicalBc::Symmetry, FlowBc::NoFlow),
        right: outer(sigma_h),
        bottom: outer(sigma_v),
        top: outer(sigma_v),
        points: vec![FixedPoint {
            corner: Corner::BottomLeft,
            component: 1,
            value: 0.0,
        }],
    };
    let clay = PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21);
    let mut setup = HmSetup::uniform(
        mesh.clone(),
        Flow::Water,
        clay,
        Sym2::new(-sigma_h, -sigma_v, 0.0),
        outer_bcs,
    );
    setup.elem_source = source;
    setup.hydraulics = hydraulics;
    let pf = paper_phase_field(&mesh, h);
    let settings = SolverSettings {
        newton: NewtonSettings {
            linear,
            ..NewtonSettings::default()
        },
        ..SolverSettings::default()
    };
    Simulation::new(HmProblem::new(setup), pf, settings, p0)
}

/// Times `steps` accepted staggered steps of the paper's set-up (σ0 = 5 MPa, MODEL.md
/// hydraulics with the cubic law) with the given HM linear solver and prints where the
/// time goes.
pub fn staggered(steps: usize, linear: LinearSolver) -> Vec<BenchRow> {
    faer::set_global_parallelism(faer::Par::Seq);
    let t0 = Instant::now();
    let mut sim = paper_water_simulation(5e6, 5e6, Hydraulics::DEFAULT, linear);
    let setup_s = t0.elapsed().as_secs_f64();
    println!(
        "\nStaggered HM–phase-field steps ({linear:?}), paper mesh: {} elements, {} HM dofs ({} nnz), {} phase-field dofs",
        sim.hm.setup.mesh.n_elems(),
        sim.hm.dofs.n_dofs(),
        sim.hm.pattern.nnz(),
        sim.pf.pattern.n()
    );
    let t0 = Instant::now();
    println!(
        "{:>4} {:>10} {:>9} {:>9} {:>7} {:>9} {:>9}",
        "step", "t_s", "dt_s", "stagg", "newton", "max_dd", "rejected"
    );
    for k in 0..steps {
        match sim.advance(f64::INFINITY) {
            Ok(s) => {
                for r in &s.rejections {
                    println!("     rejected dt = {:.3} s: {}", r.dt, r.reason);
                }
                println!(
                    "{:>4} {:>10.3} {:>9.3} {:>9} {:>7} {:>9.2e} {:>9}",
                    k + 1,
                    s.t,
                    s.dt,
                    s.staggered_iterations,
                    s.newton_iterations,
                    s.max_dd,
                    s.rejections.len()
                )
            }
            Err(f) => {
                println!("stopped: {f}");
                break;
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let tm = sim.timings();
    let (hs, ps) = (tm.hm_solver, tm.pf_solver);
    let hm_factor = hs.symbolic_s + hs.numeric_s;
    let hm_assembly = tm.hm_newton_s - hm_factor - hs.solve_s;
    let pf_factor = ps.symbolic_s + ps.numeric_s;
    let pf_assembly = tm.pf_total_s - pf_factor - ps.solve_s;
    let other = wall - tm.hm_newton_s - tm.pf_total_s - tm.driving_force_s;
    let it = tm.staggered_iterations.max(1) as f64;
    let acc = tm.accepted_steps.max(1) as f64;
    println!(
        "{} accepted steps to t = {:.1} s ({} rejected), {} staggered iterations, {} HM factorisations; set-up {:.0} ms",
        tm.accepted_steps, sim.state.t, tm.rejected_steps, tm.staggered_iterations, hs.n_numeric, 1e3 * setup_s
    );
    if hs.krylov_iterations > 0 {
        println!(
            "HM solves: {} with a kept factorisation, {} GMRES iterations in all; {} LDLᵀ and {} LU factorisations",
            hs.n_reused, hs.krylov_iterations, hs.n_numeric, hs.n_fallback
        );
    }
    println!(
        "{:>28} {:>10} {:>14} {:>12}",
        "part", "total_s", "per_iter_ms", "per_step_ms"
    );
    let case = format!("paper mesh, {} steps, {linear:?}", tm.accepted_steps);
    let mut rows = vec![
        BenchRow::new("staggered", &case, "accepted steps", tm.accepted_steps as f64, ""),
        BenchRow::new("staggered", &case, "rejected steps", tm.rejected_steps as f64, ""),
        BenchRow::new("staggered", &case, "end time", sim.state.t, "s"),
        BenchRow::new(
            "staggered",
            &case,
            "staggered iterations",
            tm.staggered_iterations as f64,
            "",
        ),
        BenchRow::new("staggered", &case, "HM factorisations", hs.n_numeric as f64, ""),
        BenchRow::new("staggered", &case, "LU fallbacks", hs.n_fallback as f64, ""),
        BenchRow::new("staggered", &case, "GMRES iterations", hs.krylov_iterations as f64, ""),
    ];
    for (name, s) in [
        ("HM assembly (Newton)", hm_assembly),
        ("HM factorisations", hm_factor),
        ("HM solves (substitution, GMRES)", hs.solve_s),
        ("driving force", tm.driving_force_s),
        ("phase-field assembly", pf_assembly),
        ("phase-field Cholesky", pf_factor),
        ("phase-field solve", ps.solve_s),
        ("other", other),
        ("total", wall),
    ] {
        println!("{name:>28} {s:>10.3} {:>14.2} {:>12.2}", 1e3 * s / it, 1e3 * s / acc);
        rows.push(BenchRow::new("staggered", &case, name, s, "s"));
    }
    rows
}

/// A whole case of a study file to time: `STUDY.yaml[#CASE][@PROFILE]`, CASE a text the
/// case's id contains (the first case when absent).
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSelector {
    pub study: std::path::PathBuf,
    pub case: Option<String>,
    pub profile: Option<String>,
}

impl std::str::FromStr for CaseSelector {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (rest, profile) = match s.rsplit_once('@') {
            Some((r, p)) if !p.is_empty() => (r, Some(p.to_string())),
            _ => (s, None),
        };
        let (study, case) = match rest.split_once('#') {
            Some((st, c)) if !c.is_empty() => (st, Some(c.to_string())),
            _ => (rest, None),
        };
        if study.is_empty() {
            return Err(format!("`{s}`: expected STUDY.yaml[#CASE][@PROFILE]"));
        }
        Ok(Self {
            study: study.into(),
            case,
            profile,
        })
    }
}

/// Restarts the count of [`peak_memory_mib`] (Linux: writing 5 to `clear_refs` resets
/// the peak resident set), so that a whole case reports its own peak.
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Peak resident memory of this process so far, MiB (Linux; `None` elsewhere).
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// How `bench` changes a whole case before timing it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseVariant {
    /// Every mesh segment's element sizes divided by this (1: the study's mesh; a
    /// uniform segment gets this many times its elements, a graded one about as many);
    /// the zones' edges stay mesh lines, and the phase-field length stays.
    pub refine: usize,
    /// End the case here if it ends later, s.
    pub until: Option<f64>,
}

impl CaseVariant {
    pub const AS_IS: Self = Self { refine: 1, until: None };

    /// The case's name in the bench table: its label and what was changed.
    fn label(&self, case: &str) -> String {
        let mut name = case.to_string();
        if self.refine > 1 {
            name.push_str(&format!(" h/{}", self.refine));
        }
        if let Some(t) = self.until {
            name.push_str(&format!(" to {t} s"));
        }
        name
    }

    fn apply(&self, spec: &mut crate::spec::CaseSpec) {
        let k = self.refine as f64;
        for seg in spec.mesh.x.iter_mut().chain(spec.mesh.y.iter_mut()) {
            seg.size /= k;
            seg.grade_to = seg.grade_to.map(|g| g / k);
        }
        if let Some(t) = self.until {
            spec.end = spec.end.min(t);
        }
    }
}

const ELEMENTS: &str = "elements";
const MEAN_FACTORISATION: &str = "mean HM numeric factorisation";
const STEP_WALL: &str = "wall time per step";

/// Times a whole case in each variant ([`whole_case`]) and, for each refined variant, the
/// exponents p of cost ∝ (elements)^p against the first variant: of the wall time per
/// step and of the mean HM factorisation (#19: a step should grow no faster than the
/// factorisation).
pub fn whole_case_variants(sel: &CaseSelector, variants: &[CaseVariant]) -> Result<Vec<BenchRow>, String> {
    let mut rows = Vec::new();
    let mut first: Option<(String, f64, f64, f64)> = None;
    for &v in variants {
        let r = whole_case(sel, v)?;
        let get = |q: &str| r.iter().find(|b| b.quantity == q).map_or(f64::NAN, |b| b.value);
        let (n, f, w) = (get(ELEMENTS), get(MEAN_FACTORISATION), get(STEP_WALL));
        let name = r.first().map(|b| b.case.clone()).unwrap_or_default();
        rows.extend(r);
        match &first {
            None => first = Some((name, n, f, w)),
            Some((base, n0, f0, w0)) => {
                let exponent = |a: f64, a0: f64| (a / a0).ln() / (n / n0).ln();
                for (q, p) in [
                    (
                        format!("exponent of the wall time per step against {base}"),
                        exponent(w, *w0),
                    ),
                    (
                        format!("exponent of the mean HM factorisation against {base}"),
                        exponent(f, *f0),
                    ),
                ] {
                    println!("{q}: {p:.2}");
                    rows.push(BenchRow::new("case", &name, &q, p, ""));
                }
            }
        }
    }
    Ok(rows)
}

/// Runs one whole case single-threaded (its files go to a scratch folder that is removed)
/// and reports wall time, steps, iterations per step, factorisations, the split of the
/// time and the cost of a step in units of one HM factorisation plus one solve.
fn whole_case(sel: &CaseSelector, variant: CaseVariant) -> Result<Vec<BenchRow>, String> {
    faer::set_global_parallelism(faer::Par::Seq);
    let study =
        crate::run::load(&sel.study, sel.profile.as_deref()).map_err(|e| crate::chain::Chain(&e).to_string())?;
    let case = study
        .cases
        .iter()
        .find(|c| sel.case.as_deref().is_none_or(|t| c.expanded.id.contains(t)))
        .ok_or_else(|| {
            format!(
                "{}: no case id contains `{}`",
                sel.study.display(),
                sel.case.as_deref().unwrap_or("")
            )
        })?;
    let dir = std::env::temp_dir().join(format!("bentofrac-bench-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let name = variant.label(&format!(
        "{} {}{}{}",
        study.name,
        case.expanded.id,
        sel.profile.as_deref().map(|p| format!(" @{p}")).unwrap_or_default(),
        match case.spec.solver.scheme {
            Scheme::Staggered => "",
            Scheme::Monolithic => " monolithic",
        }
    ));
    let mut spec = case.spec.clone();
    variant.apply(&mut spec);
    let elements = Mesh::build(&spec.mesh)
        .map_err(|e| format!("{name}: the mesh at h/{}: {e:?}", variant.refine))?
        .n_elems();
    println!("\nWhole case {name}:");
    reset_peak_memory();
    let mut last = std::time::Instant::now();
    let o = crate::case::run(
        &spec,
        &dir,
        &study.metric_times,
        None,
        |p| {
            if last.elapsed().as_secs_f64() > 30.0 {
                last = std::time::Instant::now();
                println!("  t = {:.4e} of {:.4e} s", p.t, p.end);
            }
        },
        &|| false,
    );
    let _ = std::fs::remove_dir_all(&dir);
    if let crate::case::Status::Failed(m) = &o.status {
        return Err(format!("{name}: {m}"));
    }
    let tm = o.timings;
    let hs = tm.hm_solver;
    let steps = o.steps.max(1) as f64;
    let hm_factor = hs.symbolic_s + hs.numeric_s;
    let factorisations = (hs.n_numeric + hs.n_fallback).max(1) as f64;
    let solves = (hs.n_numeric + hs.n_fallback + hs.n_reused).max(1) as f64;
    let unit = hs.numeric_s / factorisations + hs.solve_s / solves;
    let mut rows = vec![];
    let mut add = |q: &str, v: f64, u: &'static str| {
        println!("{q:>40} {v:>12.4} {u}");
        rows.push(BenchRow::new("case", &name, q, v, u));
    };
    add("wall time", o.wall_s, "s");
    add("accepted steps", o.steps as f64, "");
    add("rejected steps", o.rejected_steps as f64, "");
    add(
        "staggered iterations per step",
        tm.staggered_iterations as f64 / steps,
        "",
    );
    add("Newton iterations per step", tm.newton_iterations as f64 / steps, "");
    add(ELEMENTS, elements as f64, "");
    // With `lu` every numeric factorisation is an LU; with `ldlt_gmres` an LDLT, and the
    // LU fallbacks are counted apart.
    add("HM numeric factorisations", hs.n_numeric as f64, "");
    add("LU fallbacks (ldlt_gmres)", hs.n_fallback as f64, "");
    add("GMRES iterations", hs.krylov_iterations as f64, "");
    let assembly = tm.hm_newton_s - hm_factor - hs.solve_s;
    add("HM assembly (Newton)", assembly, "s");
    add("HM factorisations", hm_factor, "s");
    add("HM solves (substitution, GMRES)", hs.solve_s, "s");
    add("phase field and driving force", tm.pf_total_s + tm.driving_force_s, "s");
    add(
        "HM assembly per Newton correction",
        assembly / tm.newton_iterations.max(1) as f64,
        "s",
    );
    add(MEAN_FACTORISATION, hs.numeric_s / factorisations, "s");
    if spec.solver.scheme == Scheme::Monolithic {
        let ms = tm.monolithic_solver;
        add("coupled Newton (monolithic)", tm.monolithic_s, "s");
        add("coupled numeric factorisations", ms.n_numeric as f64, "");
        add("coupled factorisations", ms.numeric_s, "s");
        add("attempts solved staggered (fallbacks)", tm.fallback_steps as f64, "");
    }
    add(STEP_WALL, o.wall_s / steps, "s");
    add(
        "per step / (one factorisation + one solve)",
        o.wall_s / steps / unit,
        "",
    );
    if let Some(m) = peak_memory_mib() {
        add("peak resident memory of the case", m, "MiB");
    }
    Ok(rows)
}

#[cfg(test)]
mod case_selector_tests {
    use super::{CaseSelector, CaseVariant};
    use crate::mesh::Mesh;

    #[test]
    fn a_refined_variant_has_about_four_times_the_elements_and_ends_early() {
        let study = crate::run::load(std::path::Path::new("studies/water_isotropic_rfc.yaml"), Some("ci"))
            .expect("bundled study");
        let spec = &study.cases[0].spec;
        let elements = |s: &crate::spec::CaseSpec| Mesh::build(&s.mesh).expect("mesh").n_elems();
        let mut refined = spec.clone();
        let v = CaseVariant {
            refine: 2,
            until: Some(300.0),
        };
        v.apply(&mut refined);
        // Uniform segments get exactly twice the elements, graded ones about twice.
        let ratio = elements(&refined) as f64 / elements(spec) as f64;
        assert!((3.8..=4.0).contains(&ratio), "{ratio}");
        let columns = |s: &crate::spec::CaseSpec| s.mesh.x.iter().map(|g| (g.length / g.size).round()).sum::<f64>();
        assert_eq!(columns(&refined), 2.0 * columns(spec));
        assert_eq!((spec.end, refined.end), (1000.0, 300.0));
        assert_eq!(v.label("c"), "c h/2 to 300 s");
        let mut same = spec.clone();
        CaseVariant::AS_IS.apply(&mut same);
        assert_eq!(&same, spec);
        assert_eq!(CaseVariant::AS_IS.label("c"), "c");
    }

    #[test]
    fn a_case_selector_names_study_case_and_profile() {
        let s: CaseSelector = "studies/a.yaml#sigma_v=5@ci".parse().unwrap();
        assert_eq!(s.study, std::path::Path::new("studies/a.yaml"));
        assert_eq!(
            (s.case.as_deref(), s.profile.as_deref()),
            (Some("sigma_v=5"), Some("ci"))
        );
        let s: CaseSelector = "b.yaml".parse().unwrap();
        assert_eq!((s.case, s.profile), (None, None));
        let s: CaseSelector = "b.yaml@paper".parse().unwrap();
        assert_eq!((s.case, s.profile.as_deref()), (None, Some("paper")));
        assert!("#x@ci".parse::<CaseSelector>().is_err());
    }
}

/// The HM Jacobian of the paper's set-up (σ0 = 5 MPa) after the staggered steps that
/// reach `t` (0: the first Newton matrix), with the simulation.
pub fn paper_jacobian(t: f64) -> (Simulation, SparseSystem) {
    let mut sim = paper_water_simulation(5e6, 5e6, Hydraulics::DEFAULT, LinearSolver::LdltGmres);
    while sim.state.t < t {
        if let Err(f) = sim.advance(t) {
            println!("stopped at t = {:.1} s: {f}", sim.state.t);
            break;
        }
    }
    let mut sys = SparseSystem::new(&sim.hm.pattern);
    let dt = sim.next_dt();
    let (x, d) = (sim.state.x.clone(), sim.state.d.clone());
    sim.hm.step(&x, &d, sim.state.t + dt, dt).assemble(&x, &mut sys);
    (sim, sys)
}

/// Factorisations of the paper mesh's HM Jacobian at time `t`: the LDLᵀ of its symmetric
/// part (`Method::QuasiDefinite`) against faer's LU and the multifrontal LU of
/// `Method::Lu` (fastest of `repeats`). Fill depends on the pattern and the pivots only,
/// so the first Jacobian (t = 0) answers the ordering question; a cracked one (t ≈ 400 s)
/// costs minutes of simulation first.
pub fn hm_factorisations(t: f64, repeats: usize) -> Vec<BenchRow> {
    faer::set_global_parallelism(faer::Par::Seq);
    let (sim, sys) = paper_jacobian(t);
    let case = format!("paper mesh HM Jacobian, t = {:.0} s", sim.state.t);
    let (mut rows, timings) = report_factorisations(
        &case,
        &sim,
        &sim.hm.pattern,
        &sys,
        &sim.hm.symmetrising_signs(),
        repeats,
    );
    if let [ldlt, _, lu] = &timings[..] {
        let ratio = lu.numeric_s / ldlt.numeric_s;
        println!("LU / LDLT numeric factorisation: {ratio:.2}");
        rows.push(BenchRow::new("factorisation", &case, "LU / LDLT numeric", ratio, ""));
    }
    rows
}

/// The same factorisations of the monolithic scheme's coupled (u, p, d) Jacobian at the
/// same state (#34: the coupled LU cost 16 times the HM one on this mesh in a run): its
/// fill and delayed pivots beside the HM Jacobian's tell the ordering from the pivoting.
pub fn coupled_factorisations(t: f64, repeats: usize) -> Vec<BenchRow> {
    use crate::model::coupled_step::CoupledProblem;
    faer::set_global_parallelism(faer::Par::Seq);
    let (sim, hm_sys) = paper_jacobian(t);
    let case = format!("paper mesh HM Jacobian, t = {:.0} s", sim.state.t);
    let (mut rows, _) = report_factorisations(
        &case,
        &sim,
        &sim.hm.pattern,
        &hm_sys,
        &sim.hm.symmetrising_signs(),
        repeats,
    );
    let cp = CoupledProblem::new(&sim.hm);
    let dt = sim.next_dt();
    let s = &sim.state;
    let step = cp.step(&sim.hm, &sim.pf, &s.x, &s.d, &s.history, s.t + dt, dt);
    let y: Vec<f64> = s.x.iter().chain(&s.d).copied().collect();
    let mut sys = SparseSystem::new(&cp.pattern);
    step.assemble(&y, &mut sys);
    let mut signs = sim.hm.symmetrising_signs();
    signs.resize(cp.pattern.n(), 1.0);
    let case = format!("paper mesh coupled Jacobian, t = {:.0} s", s.t);
    rows.extend(report_factorisations(&case, &sim, &cp.pattern, &sys, &signs, repeats).0);
    rows
}

/// Times [`crate::linsolve::compare::factorisations`] of `sys` and prints them as a table.
fn report_factorisations(
    case: &str,
    sim: &Simulation,
    p: &crate::fem::SparsePattern,
    sys: &SparseSystem,
    signs: &[f64],
    repeats: usize,
) -> (Vec<BenchRow>, Vec<crate::linsolve::compare::FactorTiming>) {
    let max_d = sim.state.d.iter().fold(0.0f64, |m, d| m.max(*d));
    println!(
        "\n{case} (max d = {max_d:.2}): {} dofs, {} nnz, best of {repeats}",
        p.n(),
        p.nnz()
    );
    println!(
        "{:>28} {:>12} {:>11} {:>9} {:>11} {:>8} {:>10}",
        "factorisation", "symbolic_ms", "numeric_ms", "solve_ms", "factor_nnz", "delayed", "residual"
    );
    let mut rows = Vec::new();
    let timings = crate::linsolve::compare::factorisations(p, sys, signs, repeats);
    let opt = |v: Option<usize>| v.map_or("-".to_string(), |v| v.to_string());
    for f in &timings {
        println!(
            "{:>28} {:>12.1} {:>11.1} {:>9.2} {:>11} {:>8} {:>10.1e}",
            f.name,
            1e3 * f.symbolic_s,
            1e3 * f.numeric_s,
            1e3 * f.solve_s,
            opt(f.factor_nnz),
            opt(f.delayed),
            f.relative_residual
        );
        let row = |q: &str, v: f64, unit| BenchRow::new("factorisation", case, &format!("{} {q}", f.name), v, unit);
        rows.extend([
            row("symbolic", f.symbolic_s, "s"),
            row("numeric", f.numeric_s, "s"),
            row("solve", f.solve_s, "s"),
            row("relative residual", f.relative_residual, ""),
        ]);
        if let Some(v) = f.factor_nnz {
            rows.push(row("factor nnz", v as f64, ""));
        }
        if let Some(v) = f.delayed {
            rows.push(row("delayed pivots", v as f64, ""));
        }
    }
    (rows, timings)
}

#[cfg(test)]
mod tests {
    /// `BENCH_T=400 cargo test --release --lib hm_factorisations -- --ignored --nocapture`
    /// measures the Jacobian at t = 400 s (cracked; minutes of simulation first), without
    /// `BENCH_T` the first one.
    #[test]
    #[ignore = "a measurement, not a test"]
    fn hm_factorisations() {
        let t = std::env::var("BENCH_T")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0);
        super::hm_factorisations(t, 3);
    }

    /// `BENCH_T=300 cargo test --release --lib coupled_factorisations -- --ignored --nocapture`:
    /// the coupled Jacobian's factorisations beside the HM one's.
    #[test]
    #[ignore = "a measurement, not a test"]
    fn coupled_factorisations() {
        let t = std::env::var("BENCH_T")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0);
        super::coupled_factorisations(t, 3);
    }

    /// The u–p kernel row runs on a mesh other than Terzaghi's own (every per-element
    /// input is resized with the mesh) and counts three dofs per node.
    #[test]
    fn the_biot_kernel_bench_runs_on_its_own_mesh() {
        let row = super::biot(4, 1);
        assert_eq!((row.elements, row.dofs), (16, 3 * 25));
        assert!(row.numeric_s > 0.0 && row.solve_s > 0.0);
    }
}
