//! `bentofrac bench`: where the time of a u–p Newton iteration goes, on square meshes of
//! growing size, single-threaded. Prints a table; nothing here is a test.

use crate::fem::SparseSystem;
use crate::linsolve::{DirectSolver, Method};
use crate::mesh::Mesh;
use crate::model::hm::HmProblem;
use crate::solver::newton::NonlinearProblem;
use crate::verify::terzaghi::Terzaghi;
use std::time::Instant;

/// Timings of one mesh size, seconds (assembly and factorisation are per call).
#[derive(Clone, Debug)]
pub struct BiotBench {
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
pub fn biot(n: usize, repeats: usize) -> BiotBench {
    let base = Terzaghi::default();
    let mut setup = base.setup();
    setup.mesh = Mesh::uniform(0.05, 0.05, n, n);
    setup.elem_material = vec![0; n * n];
    setup.elem_source = vec![0.0; n * n];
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
    BiotBench {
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

/// Runs the u–p benchmark at about 10k, 40k and 160k DOFs and prints the table.
pub fn run(repeats: usize) {
    faer::set_global_parallelism(faer::Par::Seq);
    println!("u–p (Q4P4 + PPP) Newton iteration, single-threaded, mean of {repeats} repeats");
    println!(
        "{:>9} {:>8} {:>10} {:>11} {:>12} {:>12} {:>12} {:>10}",
        "elements", "dofs", "nnz", "pattern_ms", "assembly_ms", "symbolic_ms", "numeric_ms", "solve_ms"
    );
    for n in [57, 115, 230] {
        let b = biot(n, repeats);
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
    }
}
