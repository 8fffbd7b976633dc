//! Single-phase Biot poroelasticity (u–p) on Q4P4 elements with the polynomial-pressure-
//! projection stabilisation of Eq. 68, backward Euler in time.
//!
//! Momentum (Eq. 64 with S_w = 1, gravity off): ∫ ∇ˢη : σ' − ∫ p ∇·η − ∫ η·t̄ = 0 with
//! σ' = C : (ε + ε0), so that σ' = σ0 at u = 0 (Eq. 47–48).
//! Mass (Eq. 65 in volume form, multiplied by Δt):
//! ∫ θ [∇·(u − uₙ) + (φ/K_w)(p − pₙ)] + Δt ∫ ∇θ·(k/μ_w)∇p − Δt ∫ θ s/ρ_w
//! + (1/2G) ∫ (θ − Πθ)((p − pₙ) − Π(p − pₙ)) = 0.
//!
//! Grains are incompressible and the Biot coefficient is 1.

use crate::fem::{DofMap, Field, MeshGeometry, SparsePattern, SparseSystem};
use crate::material::elasticity::{Elastic, Sym2};
use crate::mesh::{Mesh, Rect, Side};
use crate::model::boundary::{normal_component, spring_edge, Boundaries, FlowBc, MechanicalBc, Stiffness};
use crate::solver::newton::{GroupNorm, NonlinearProblem};

/// Pressure stabilisation of the equal-order Q4P4 element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stabilisation {
    None,
    /// Polynomial pressure projection, Eq. 68.
    Ppp,
}

/// Material of a poroelastic zone (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoroMaterial {
    pub elastic: Elastic,
    pub porosity: f64,
    /// Intrinsic permeability, m².
    pub permeability: f64,
    /// Water viscosity, Pa s.
    pub viscosity: f64,
    /// Water bulk modulus, Pa.
    pub fluid_bulk: f64,
    /// Water density, kg/m³ (turns mass sources into volume sources).
    pub fluid_density: f64,
}

impl PoroMaterial {
    /// Storage coefficient φ/K_w of this model (incompressible grains).
    pub fn storage(&self) -> f64 {
        self.porosity / self.fluid_bulk
    }
    pub fn mobility(&self) -> f64 {
        self.permeability / self.viscosity
    }
}

/// Complete description of a Biot problem on a mesh.
#[derive(Clone, Debug)]
pub struct BiotSetup {
    pub mesh: Mesh,
    pub materials: Vec<PoroMaterial>,
    /// Material index of each element.
    pub elem_material: Vec<usize>,
    /// Initial effective stress (tension positive).
    pub sigma0: Sym2,
    /// Water mass source per element, kg/(m³ s).
    pub elem_source: Vec<f64>,
    pub boundaries: Boundaries,
    /// Rectangles whose nodes hold a fixed pore pressure, Pa.
    pub fixed_pressure: Vec<(Rect, f64)>,
    /// Any further nodal Dirichlet values.
    pub nodal: Vec<NodalValue>,
    pub stabilisation: Stabilisation,
}

/// A prescribed value of one field at one node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodalValue {
    pub node: usize,
    pub field: Field,
    pub value: f64,
}

/// Assembled-once structures of a Biot problem: geometry, dofs, pattern, constraints.
pub struct BiotProblem {
    pub setup: BiotSetup,
    pub geometry: MeshGeometry,
    pub dofs: DofMap,
    pub pattern: SparsePattern,
    elem_dofs: Vec<[usize; 12]>,
    eps0: Vec<Sym2>,
    /// Dirichlet dofs and their values.
    constraints: Vec<(usize, f64)>,
    /// (node a, node b, length, normal, pressure, k_n) of each loaded edge.
    edges: Vec<LoadedEdge>,
}

#[derive(Clone, Copy, Debug)]
struct LoadedEdge {
    nodes: [usize; 2],
    length: f64,
    normal: [f64; 2],
    pressure: f64,
    kn: f64,
}

const NF: usize = 3;
const OFF_P: usize = 2;

impl BiotProblem {
    /// Panics if a fixed-pressure zone is not aligned with the mesh (zones are declared to
    /// the mesh builder, which makes them aligned).
    pub fn new(setup: BiotSetup) -> Self {
        let mesh = &setup.mesh;
        assert_eq!(setup.elem_material.len(), mesh.n_elems());
        assert_eq!(setup.elem_source.len(), mesh.n_elems());
        let geometry = MeshGeometry::new(mesh);
        let dofs = DofMap::new(mesh.n_nodes(), &[Field::Ux, Field::Uy, Field::Pw]);
        let elem_dofs: Vec<[usize; 12]> = mesh
            .elems()
            .iter()
            .map(|e| {
                let mut d = [0; 12];
                dofs.element_dofs(e, &mut d);
                d
            })
            .collect();
        let pattern = SparsePattern::new(dofs.n_dofs(), elem_dofs.iter().map(|d| d.as_slice()));
        let eps0 = setup
            .materials
            .iter()
            .map(|m| m.elastic.fictitious_strain(&setup.sigma0))
            .collect();

        let mut constraints = Vec::new();
        let mut edges = Vec::new();
        for side in Side::ALL {
            let bc = setup.boundaries.side(side);
            let nodes = mesh.side_nodes(side);
            let c = normal_component(side);
            let (pressure, kn) = match bc.mechanical {
                MechanicalBc::Free => (0.0, 0.0),
                MechanicalBc::Symmetry => {
                    constraints.extend(nodes.iter().map(|&n| (dofs.dof(n, c), 0.0)));
                    (0.0, 0.0)
                }
                MechanicalBc::Pressure(p) => (p, 0.0),
                MechanicalBc::Spring {
                    pressure,
                    stiffness: Stiffness::Finite(k),
                } => (pressure, k),
                MechanicalBc::Spring {
                    pressure,
                    stiffness: Stiffness::Infinite,
                } => {
                    constraints.extend(nodes.iter().map(|&n| (dofs.dof(n, c), 0.0)));
                    (pressure, 0.0)
                }
            };
            if pressure != 0.0 || kn != 0.0 {
                edges.extend(mesh.side_edges(side).iter().map(|e| LoadedEdge {
                    nodes: e.nodes,
                    length: e.length,
                    normal: e.normal,
                    pressure,
                    kn,
                }));
            }
            if let FlowBc::Pressure(p) = bc.flow {
                constraints.extend(nodes.iter().map(|&n| (dofs.dof(n, OFF_P), p)));
            }
        }
        for fp in &setup.boundaries.points {
            constraints.push((dofs.dof(mesh.corner(fp.corner), fp.component), fp.value));
        }
        for (rect, p) in &setup.fixed_pressure {
            let nodes = mesh
                .nodes_in(rect)
                .unwrap_or_else(|e| panic!("fixed-pressure zone: {e}"));
            constraints.extend(nodes.iter().map(|&n| (dofs.dof(n, OFF_P), *p)));
        }
        for nv in &setup.nodal {
            let off = dofs
                .offset(nv.field)
                .unwrap_or_else(|| panic!("field {} is not solved for", nv.field.name()));
            constraints.push((dofs.dof(nv.node, off), nv.value));
        }
        constraints.sort_by_key(|c| c.0);
        constraints.dedup_by_key(|c| c.0);
        Self {
            setup,
            geometry,
            dofs,
            pattern,
            elem_dofs,
            eps0,
            constraints,
            edges,
        }
    }

    /// Initial state: u = 0, p = p0, with the Dirichlet values imposed.
    pub fn initial_state(&self, p0: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.dofs.n_dofs()];
        for n in 0..self.dofs.n_nodes() {
            x[self.dofs.dof(n, OFF_P)] = p0;
        }
        self.impose(&mut x);
        x
    }

    fn impose(&self, x: &mut [f64]) {
        for &(d, v) in &self.constraints {
            x[d] = v;
        }
    }

    /// Nodal displacement and pressure views of a state vector.
    pub fn split_state(&self, x: &[f64]) -> (Vec<[f64; 2]>, Vec<f64>) {
        let n = self.dofs.n_nodes();
        let u = (0..n).map(|i| [x[NF * i], x[NF * i + 1]]).collect();
        let p = (0..n).map(|i| x[NF * i + OFF_P]).collect();
        (u, p)
    }

    /// Element-mean effective stress σ'.
    pub fn element_stress(&self, x: &[f64]) -> Vec<Sym2> {
        self.elem_dofs
            .iter()
            .enumerate()
            .map(|(e, d)| {
                let m = &self.setup.materials[self.setup.elem_material[e]];
                let g = &self.geometry.elems[e];
                let mut acc = Sym2::default();
                let area = g.area();
                for q in 0..4 {
                    let eps = strain(&g.grad[q], x, d);
                    let e0 = self.eps0[self.setup.elem_material[e]];
                    let s = m
                        .elastic
                        .stress(&Sym2::new(eps.xx + e0.xx, eps.yy + e0.yy, eps.xy + e0.xy))
                        .s;
                    let w = g.wdet[q] / area;
                    acc.xx += w * s.xx;
                    acc.yy += w * s.yy;
                    acc.xy += w * s.xy;
                }
                acc
            })
            .collect()
    }

    /// One backward-Euler step from `x_n` over `dt`, as a nonlinear problem.
    pub fn step<'a>(&'a self, x_n: &'a [f64], dt: f64) -> BiotStep<'a> {
        BiotStep { problem: self, x_n, dt }
    }
}

fn strain(grad: &[[f64; 2]; 4], x: &[f64], d: &[usize; 12]) -> Sym2 {
    let mut e = Sym2::default();
    for a in 0..4 {
        let (ux, uy) = (x[d[NF * a]], x[d[NF * a + 1]]);
        e.xx += grad[a][0] * ux;
        e.yy += grad[a][1] * uy;
        e.xy += 0.5 * (grad[a][1] * ux + grad[a][0] * uy);
    }
    e
}

/// A time step of a [`BiotProblem`]: the residual and tangent at any trial state.
pub struct BiotStep<'a> {
    problem: &'a BiotProblem,
    x_n: &'a [f64],
    dt: f64,
}

impl NonlinearProblem for BiotStep<'_> {
    fn pattern(&self) -> &SparsePattern {
        &self.problem.pattern
    }

    fn group_names(&self) -> &'static [&'static str] {
        &["u", "pw"]
    }

    fn prepare(&self, x: &mut [f64]) {
        self.problem.impose(x);
    }

    fn assemble(&self, x: &[f64], sys: &mut SparseSystem) -> Vec<GroupNorm> {
        let pb = self.problem;
        let s = &pb.setup;
        let dt = self.dt;
        sys.clear();
        let mut k = [0.0; 144];
        let mut r = [0.0; 12];
        let mut rref = [0.0; 12];
        for (e, d) in pb.elem_dofs.iter().enumerate() {
            let m = &s.materials[s.elem_material[e]];
            let input = ElementInput {
                mat: m,
                eps0: pb.eps0[s.elem_material[e]],
                source: s.elem_source[e] / m.fluid_density,
                dt,
                stabilisation: s.stabilisation,
            };
            let mut xe = [0.0; 12];
            let mut xn = [0.0; 12];
            for i in 0..12 {
                xe[i] = x[d[i]];
                xn[i] = self.x_n[d[i]];
            }
            biot_element(&pb.geometry.elems[e], &input, &xe, &xn, &mut k, &mut r, &mut rref);
            sys.add_element(&pb.pattern, e, d, &k, &r, &rref);
        }
        let (mut re, mut ke) = ([0.0; 4], [0.0; 16]);
        for edge in &pb.edges {
            let [a, b] = edge.nodes;
            let dofs = [NF * a, NF * a + 1, NF * b, NF * b + 1];
            let u = [x[dofs[0]], x[dofs[1]], x[dofs[2]], x[dofs[3]]];
            spring_edge(edge.length, edge.normal, edge.pressure, edge.kn, &u, &mut re, &mut ke);
            sys.add_dense(&pb.pattern, &dofs, &ke, &re);
        }
        // Residual norms per field group before the constrained rows are replaced.
        let mut norms = vec![GroupNorm::default(); 2];
        let mut constrained = pb.constraints.iter().peekable();
        for (i, (rv, sv)) in sys.rhs.iter().zip(&sys.scale).enumerate() {
            if constrained.peek().is_some_and(|c| c.0 == i) {
                constrained.next();
                continue;
            }
            let g = usize::from(i % NF == OFF_P);
            norms[g].residual += rv * rv;
            norms[g].scale += sv * sv;
        }
        for n in &mut norms {
            n.residual = n.residual.sqrt();
            n.scale = n.scale.sqrt();
        }
        // Newton: K Δx = −R, with zero corrections where values are imposed.
        for v in sys.rhs.iter_mut() {
            *v = -*v;
        }
        for &(dof, _) in &pb.constraints {
            sys.constrain_row(&pb.pattern, dof, 0.0);
        }
        norms
    }
}

/// Per-element inputs of the Biot kernel.
pub struct ElementInput<'a> {
    pub mat: &'a PoroMaterial,
    pub eps0: Sym2,
    /// Volumetric source s/ρ_w, 1/s.
    pub source: f64,
    pub dt: f64,
    pub stabilisation: Stabilisation,
}

/// Residual `r` and tangent `k` (row-major 12 × 12) of one Q4P4 element; local dof
/// order per node (u_x, u_y, p). `rref` receives the sum of the magnitudes of the terms
/// of each residual row, including the stored fluid S·p, so that "converged" means small
/// compared with the stresses and fluid volumes present even when they balance exactly.
pub fn biot_element(
    g: &crate::fem::ElementGeometry,
    inp: &ElementInput,
    x: &[f64; 12],
    xn: &[f64; 12],
    k: &mut [f64; 144],
    r: &mut [f64; 12],
    rref: &mut [f64; 12],
) {
    k.fill(0.0);
    r.fill(0.0);
    rref.fill(0.0);
    let m = inp.mat;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    let storage = m.storage();
    let mob = m.mobility();
    let dt = inp.dt;
    let mut mass = [[0.0; 4]; 4];
    let mut mvec = [0.0; 4];
    for q in 0..4 {
        let w = g.wdet[q];
        let n = &g.n[q];
        let dn = &g.grad[q];
        let (mut exx, mut eyy, mut exy, mut div_inc) = (0.0, 0.0, 0.0, 0.0);
        let (mut p, mut dp, mut gpx, mut gpy) = (0.0, 0.0, 0.0, 0.0);
        for a in 0..4 {
            let (ux, uy, pa) = (x[NF * a], x[NF * a + 1], x[NF * a + OFF_P]);
            exx += dn[a][0] * ux;
            eyy += dn[a][1] * uy;
            exy += 0.5 * (dn[a][1] * ux + dn[a][0] * uy);
            div_inc += dn[a][0] * (ux - xn[NF * a]) + dn[a][1] * (uy - xn[NF * a + 1]);
            p += n[a] * pa;
            dp += n[a] * (pa - xn[NF * a + OFF_P]);
            gpx += dn[a][0] * pa;
            gpy += dn[a][1] * pa;
        }
        // σ' = C : ε̃ with ε̃ = ε + ε0 (Eq. 47).
        let (tx, ty, txy) = (exx + inp.eps0.xx, eyy + inp.eps0.yy, exy + inp.eps0.xy);
        let tr = tx + ty;
        let (sxx, syy, sxy) = (lam * tr + 2.0 * mu * tx, lam * tr + 2.0 * mu * ty, 2.0 * mu * txy);
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja, pa) = (NF * a, NF * a + 1, NF * a + OFF_P);
            let flux = dt * mob * (ax * gpx + ay * gpy);
            r[ia] += w * (ax * sxx + ay * sxy - p * ax);
            r[ja] += w * (ay * syy + ax * sxy - p * ay);
            r[pa] += w * (n[a] * (div_inc + storage * dp - dt * inp.source) + flux);
            rref[ia] += w * ((ax * sxx).abs() + (ay * sxy).abs() + (p * ax).abs());
            rref[ja] += w * ((ay * syy).abs() + (ax * sxy).abs() + (p * ay).abs());
            rref[pa] +=
                w * (n[a] * (div_inc.abs() + storage * (dp.abs() + p.abs()) + (dt * inp.source).abs()) + flux.abs());
            mvec[a] += w * n[a];
            for b in 0..4 {
                let (bx, by) = (dn[b][0], dn[b][1]);
                let (ib, jb, pb) = (NF * b, NF * b + 1, NF * b + OFF_P);
                // K_uu = ∫ Bᵀ D B.
                k[ia * 12 + ib] += w * (ax * (lam + 2.0 * mu) * bx + ay * mu * by);
                k[ia * 12 + jb] += w * (ax * lam * by + ay * mu * bx);
                k[ja * 12 + ib] += w * (ay * lam * bx + ax * mu * by);
                k[ja * 12 + jb] += w * (ay * (lam + 2.0 * mu) * by + ax * mu * bx);
                // Coupling −∫ p ∇·η and ∫ θ ∇·u.
                k[ia * 12 + pb] -= w * ax * n[b];
                k[ja * 12 + pb] -= w * ay * n[b];
                k[pa * 12 + ib] += w * n[a] * bx;
                k[pa * 12 + jb] += w * n[a] * by;
                k[pa * 12 + pb] += w * (storage * n[a] * n[b] + dt * mob * (ax * bx + ay * by));
                mass[a][b] += w * n[a] * n[b];
            }
        }
    }
    if inp.stabilisation == Stabilisation::Ppp {
        // Eq. 68: (1/2G) ∫ (θ − Πθ)(δp − Πδp) = (1/2G) (M − m mᵀ/V) δp.
        let vol: f64 = mvec.iter().sum();
        let tau = 1.0 / (2.0 * mu);
        for a in 0..4 {
            for b in 0..4 {
                let s = tau * (mass[a][b] - mvec[a] * mvec[b] / vol);
                let (pa, pb) = (NF * a + OFF_P, NF * b + OFF_P);
                k[pa * 12 + pb] += s;
                r[pa] += s * (x[pb] - xn[pb]);
                rref[pa] += (s * (x[pb] - xn[pb])).abs();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::ElementGeometry;

    /// The tangent is the exact derivative of the residual (finite differences).
    #[test]
    fn element_tangent_matches_finite_differences() {
        let g = ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]]);
        let mat = PoroMaterial {
            elastic: Elastic::from_young_poisson(307e6, 0.4),
            porosity: 0.044,
            permeability: 3.4e-21,
            viscosity: 1e-3,
            fluid_bulk: 2.2e9,
            fluid_density: 1000.0,
        };
        let inp = ElementInput {
            mat: &mat,
            eps0: Sym2::new(-1e-2, -2e-2, 3e-3),
            source: 3e-4,
            dt: 10.0,
            stabilisation: Stabilisation::Ppp,
        };
        let mut x = [0.0; 12];
        let mut xn = [0.0; 12];
        for i in 0..12 {
            let s = (i as f64 * 0.37).sin();
            if i % 3 == 2 {
                x[i] = 1e6 * (1.0 + s);
                xn[i] = 1e6;
            } else {
                x[i] = 1e-6 * s;
                xn[i] = 0.5e-6 * s;
            }
        }
        let (mut k, mut r, mut rref) = ([0.0; 144], [0.0; 12], [0.0; 12]);
        biot_element(&g, &inp, &x, &xn, &mut k, &mut r, &mut rref);
        for j in 0..12 {
            let h = if j % 3 == 2 { 1.0 } else { 1e-10 };
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (mut kp, mut rp, mut rm) = ([0.0; 144], [0.0; 12], [0.0; 12]);
            biot_element(&g, &inp, &xp, &xn, &mut kp, &mut rp, &mut rref);
            biot_element(&g, &inp, &xm, &xn, &mut kp, &mut rm, &mut rref);
            for i in 0..12 {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let scale = k[i * 12 + j]
                    .abs()
                    .max(1e-12 * (0..12).map(|c| k[i * 12 + c].abs()).fold(0.0, f64::max));
                assert!(
                    (fd - k[i * 12 + j]).abs() <= 1e-6 * scale + 1e-18,
                    "K[{i}][{j}] = {} vs fd {fd}",
                    k[i * 12 + j]
                );
            }
        }
    }
}
