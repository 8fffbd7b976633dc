//! The off-diagonal blocks of the coupled tangent of one element, which a Newton iteration
//! on (u, p, d) together needs and the staggered scheme never forms (#34):
//! - how the single-phase HM residual (`kernel::hm_element`) changes with the nodal phase
//!   field: through g(d) on the tensile stress (Eq. 28), the Biot coefficient α(d), the
//!   blended permeability of Eq. 54 (through Z(d), and the cubic law's crack normal
//!   ∇d/|∇d|) and a crack pressure's work;
//! - the phase-field residual of Eq. 67 with the history H = max(Hₙ, F(ε̃, d)) taken at the
//!   trial state, and how it changes with the element's displacements and phase field:
//!   where the driving force exceeds the accepted history (the point is *active*) H
//!   follows F, elsewhere H = Hₙ is a constant. That is the semi-smooth derivative of
//!   the max. A tie counts as active (the loading branch): every point that grew in the
//!   accepted step starts the next one tied, Hₙ = F, and counted inactive there the first
//!   coupled correction of a growing crack had a first-order error of 0.2–0.4 of the row
//!   in the phase-field rows at its tip (`water_isotropic_rfc`, ci mesh).
//!
//! The two-phase element's d columns are in [`super::two_phase_coupling`], which shares
//! the permeability's derivative with this module.

use crate::fem::ElementGeometry;
use crate::material::hydraulics::{crack_normal, crack_normal_jacobian, cubic_law, transition, transition_derivative};
use crate::material::split::{degradation_derivative, degraded_part};
use crate::model::kernel::{
    matrix_permeability, modified_strain, point_porosity, real_strain, ElementInput, FracturePermeability, OFF_P,
};
use crate::model::phase_field::{PhaseFieldProblem, ReactionMass};
use nalgebra::Vector3;

/// ∂r_i/∂d_b of [`crate::model::kernel::hm_element`]'s residual for element dofs i (rows,
/// `4 nf` of them) and the element's four nodal phase-field values b, row-major into
/// `kd` (`4 nf × 4`).
#[allow(clippy::too_many_arguments)]
pub fn hm_damage_columns(
    g: &ElementGeometry,
    inp: &ElementInput,
    nf: usize,
    x: &[f64],
    xn: &[f64],
    d: &[f64; 4],
    kd: &mut [f64],
) {
    let ne = 4 * nf;
    let flow = nf == 3;
    kd[..ne * 4].fill(0.0);
    let m = inp.mat;
    let h = &inp.hydraulics;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    for q in 0..4 {
        let (w, n, dn) = (g.wdet[q], &g.n[q], &g.grad[q]);
        let eps = modified_strain(dn, nf, |i| x[i], &inp.eps0);
        let dq: f64 = (0..4).map(|a| n[a] * d[a]).sum();
        let grad_d = (0..4).fold([0.0, 0.0], |acc, a| {
            [acc[0] + dn[a][0] * d[a], acc[1] + dn[a][1] * d[a]]
        });
        let (pos, _) = degraded_part(inp.split, lam, mu, &eps);
        let dg = degradation_derivative(dq, inp.degradation_k);
        let (mut p, mut div_inc, mut gp) = (0.0, 0.0, [0.0, 0.0]);
        if flow {
            for a in 0..4 {
                let pa = x[nf * a + OFF_P];
                p += n[a] * pa;
                div_inc += dn[a][0] * (x[nf * a] - xn[nf * a]) + dn[a][1] * (x[nf * a + 1] - xn[nf * a + 1]);
                gp[0] += dn[a][0] * pa;
                gp[1] += dn[a][1] * pa;
            }
        }
        // dα/dd at the point (α = 1 unless the intact material's is below 1).
        let dalpha = if flow && m.biot_intact != 1.0 {
            (1.0 - m.biot_intact) * transition_derivative(dq, h.theta_t, h.d_cr)
        } else {
            0.0
        };
        // Momentum rows: ∫ Bᵀ g'(d) N_b σ⁺ − α'(d) N_b p ∇·η + p_c N_a ∇N_b.
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja) = (nf * a, nf * a + 1);
            let tx = ax * pos[0] + ay * pos[2];
            let ty = ay * pos[1] + ax * pos[2];
            for b in 0..4 {
                let nb = n[b];
                kd[ia * 4 + b] += w * (dg * nb * tx - dalpha * nb * p * ax + inp.crack_pressure * n[a] * dn[b][0]);
                kd[ja * 4 + b] += w * (dg * nb * ty - dalpha * nb * p * ay + inp.crack_pressure * n[a] * dn[b][1]);
            }
        }
        if !flow {
            continue;
        }
        let dk_dd = permeability_damage_derivative(inp, &eps, dq, grad_d, n, dn);
        let visc = m.viscosity;
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let pa = nf * a + OFF_P;
            for b in 0..4 {
                let k = &dk_dd[b];
                let (qx, qy) = (
                    (k[0] * gp[0] + k[2] * gp[1]) / visc,
                    (k[2] * gp[0] + k[1] * gp[1]) / visc,
                );
                kd[pa * 4 + b] += w * (n[a] * dalpha * n[b] * div_inc + inp.dt * (ax * qx + ay * qy));
            }
        }
    }
}

/// ∂K/∂d_b at a Gauss point of the blended permeability of Eq. 54 (Voigt xx, yy, xy per
/// node b): Z'(d) N_b (K_f − K_p) + Z ∂K_f/∂n ∂n/∂∇d ∇N_b, with K_p the matrix's
/// (Kozeny–Carman) isotropic permeability; zero where Z = 0. `eps` is the modified strain.
pub(super) fn permeability_damage_derivative(
    inp: &ElementInput,
    eps: &Vector3<f64>,
    dq: f64,
    grad_d: [f64; 2],
    n: &[f64; 4],
    dn: &[[f64; 2]; 4],
) -> [[f64; 3]; 4] {
    let h = &inp.hydraulics;
    let z = if h.fracture == FracturePermeability::None {
        0.0
    } else {
        transition(dq, h.theta_t, h.d_cr)
    };
    let mut dk_dd = [[0.0; 3]; 4];
    if z != 0.0 {
        let e = real_strain(inp, eps);
        let (phi, _) = point_porosity(inp, &e);
        let kp = matrix_permeability(inp, phi, 0.0).0;
        let iso = [kp, kp, 0.0];
        let dz = transition_derivative(dq, h.theta_t, h.d_cr);
        let (kf, dk_dn, jac) = match h.fracture {
            FracturePermeability::Multiplier(f) => ([f * kp, f * kp, 0.0], [[0.0; 2]; 3], None),
            FracturePermeability::CubicLaw { residual_aperture } => {
                let c = cubic_law(inp.h_e, crack_normal(grad_d, inp.h_e, &e), &e, residual_aperture);
                (c.k, c.dk_dn, crack_normal_jacobian(grad_d, inp.h_e))
            }
            FracturePermeability::None => unreachable!("z = 0 without fracture flow"),
        };
        for b in 0..4 {
            for i in 0..3 {
                dk_dd[b][i] = dz * n[b] * (kf[i] - iso[i]);
                if let Some(jac) = jac {
                    for mm in 0..2 {
                        let dn_b = jac[mm][0] * dn[b][0] + jac[mm][1] * dn[b][1];
                        dk_dd[b][i] += z * dk_dn[i][mm] * dn_b;
                    }
                }
            }
        }
    }
    dk_dd
}

/// The phase-field residual of one element with the history at the trial state and its
/// derivatives ([`phase_field_element`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseFieldElement {
    /// r = K(H) d − f(H) over the element's nodes.
    pub r: [f64; 4],
    /// ∂r/∂d, row-major 4 × 4.
    pub k_dd: [f64; 16],
    /// ∂r/∂x over the element's HM dofs, row-major 4 × `4 nf`.
    pub k_dx: [f64; 64],
    /// Per row, the magnitudes of the terms of r, Σ_b |K_ab d_b| + |f_a| (the scale a
    /// residual is judged against).
    pub scale: [f64; 4],
    /// Gauss points where the driving force exceeds the accepted history.
    pub active: [bool; 4],
}

/// Eq. 67's element residual at HM dofs `x` (`nf` per node) and nodal phase field `d`,
/// with H = max(`h_n`, F) per Gauss point and, with a viscosity, the lumped viscous term
/// for (η/Δt, the start field at the nodes).
#[allow(clippy::too_many_arguments)]
pub fn phase_field_element(
    pf: &PhaseFieldProblem,
    g: &ElementGeometry,
    inp: &ElementInput,
    nf: usize,
    x: &[f64],
    d: &[f64; 4],
    h_n: &[f64; 4],
    viscous: Option<(f64, [f64; 4])>,
) -> PhaseFieldElement {
    let ne = 4 * nf;
    let mut h = *h_n;
    let mut active = [false; 4];
    let mut forces = [None; 4];
    for q in 0..4 {
        let eps = modified_strain(&g.grad[q], nf, |i| x[i], &inp.eps0);
        let dq: f64 = (0..4).map(|a| g.n[q][a] * d[a]).sum();
        let f = pf.setup.criterion.gradient(
            inp.split,
            &inp.mat.elastic,
            inp.degradation_k,
            pf.setup.length,
            &eps,
            dq,
        );
        if f.value >= h_n[q] {
            h[q] = f.value;
            active[q] = true;
            forces[q] = Some(f);
        }
    }
    let (mut k_dd, mut f) = ([0.0; 16], [0.0; 4]);
    pf.element_system(g, &h, viscous, &mut k_dd, &mut f);
    let (mut r, mut scale) = ([0.0; 4], [0.0; 4]);
    for a in 0..4 {
        r[a] = (0..4).map(|b| k_dd[a * 4 + b] * d[b]).sum::<f64>() - f[a];
        scale[a] = (0..4).map(|b| (k_dd[a * 4 + b] * d[b]).abs()).sum::<f64>() + f[a].abs();
    }
    let mut k_dx = [0.0; 64];
    for (q, force) in forces.iter().enumerate() {
        let Some(force) = force else { continue };
        let (w, n, dn) = (g.wdet[q], &g.n[q], &g.grad[q]);
        let dq: f64 = (0..4).map(|a| n[a] * d[a]).sum();
        let de = &force.d_eps;
        for a in 0..4 {
            // ∂r_a/∂H_q: the reaction w N_a (1 + H) d less the source w N_a H.
            let d_here = match pf.setup.mass {
                ReactionMass::Lumped => d[a],
                ReactionMass::Consistent => dq,
            };
            let dr_dh = w * n[a] * (d_here - 1.0);
            for b in 0..4 {
                // dε̃/du_bx = (bx, 0, by), dε̃/du_by = (0, by, bx).
                let (bx, by) = (dn[b][0], dn[b][1]);
                k_dx[a * ne + nf * b] += dr_dh * (de[0] * bx + de[2] * by);
                k_dx[a * ne + nf * b + 1] += dr_dh * (de[1] * by + de[2] * bx);
                k_dd[a * 4 + b] += dr_dh * force.d_d * n[b];
            }
        }
    }
    PhaseFieldElement {
        r,
        k_dd,
        k_dx,
        scale,
        active,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::elasticity::{Elastic, Sym2};
    use crate::material::split::EnergySplit;
    use crate::mesh::Mesh;
    use crate::model::kernel::{hm_element, Hydraulics, PoroMaterial, Stabilisation};
    use crate::model::phase_field::{Criterion, PhaseFieldSetup, RankineStress};

    fn clay(biot_intact: f64) -> PoroMaterial {
        PoroMaterial {
            biot_intact,
            ..PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
        }
    }

    fn geometry() -> ElementGeometry {
        ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]])
    }

    fn input<'a>(mat: &'a PoroMaterial, split: EnergySplit, fracture: FracturePermeability) -> ElementInput<'a> {
        ElementInput {
            mat,
            eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
            source: 3e-4,
            gas_source: 0.0,
            dt: 10.0,
            stabilisation: Stabilisation::Ppp,
            degradation_k: 1e-6,
            split,
            crack_pressure: 1e6,
            hydraulics: Hydraulics {
                fracture,
                ..Hydraulics::DEFAULT
            },
            h_e: 1e-3,
        }
    }

    /// Element dofs: displacements of 1e-5 m that open the element, pressures about 1 MPa.
    fn state(nf: usize, scale: f64) -> (Vec<f64>, Vec<f64>) {
        let ne = 4 * nf;
        let (mut x, mut xn) = (vec![0.0; ne], vec![0.0; ne]);
        for i in 0..ne {
            let s = (i as f64 * 0.37).sin();
            if nf == 3 && i % 3 == 2 {
                x[i] = 1e6 * (1.0 + s);
                xn[i] = 1e6;
            } else {
                x[i] = scale * (1e-5 * s + 2e-5 * (i % nf) as f64 * (i / nf) as f64);
                xn[i] = 0.5 * x[i];
            }
        }
        (x, xn)
    }

    fn row_max(k: &[f64], row: usize, cols: usize) -> f64 {
        (0..cols).map(|c| k[row * cols + c].abs()).fold(0.0, f64::max)
    }

    /// ∂r/∂d of the HM residual against central differences in each nodal d, for the
    /// ways d enters: g(d) (both splits), α(d), Z(d) with the multiplier and the cubic law
    /// (with its normal ∇d/|∇d|) and the crack pressure, at an element half cracked
    /// (d from 0.1 to 0.97, so Z > 0 at some Gauss points only).
    #[test]
    fn the_damage_columns_of_the_hm_tangent_match_finite_differences() {
        let g = geometry();
        let fractures = [
            FracturePermeability::CubicLaw {
                residual_aperture: 1e-6,
            },
            FracturePermeability::Multiplier(10.0),
            FracturePermeability::None,
        ];
        for nf in [2, 3] {
            for biot in [1.0, 0.3] {
                for split in [EnergySplit::Spectral, EnergySplit::Isotropic] {
                    for fracture in fractures {
                        let mat = clay(biot);
                        let inp = input(&mat, split, fracture);
                        let ne = 4 * nf;
                        let (x, xn) = state(nf, 1.0);
                        let d = [0.1, 0.97, 0.99, 0.6];
                        let mut kd = vec![0.0; ne * 4];
                        hm_damage_columns(&g, &inp, nf, &x, &xn, &d, &mut kd);
                        // The kernel's residual (no tangent) at nodal phase field `dv`.
                        let residual = |dv: &[f64; 4]| {
                            let (mut k, mut r, mut rref, mut stored) =
                                (vec![0.0; ne * ne], vec![0.0; ne], vec![0.0; ne], 0.0);
                            hm_element(&g, &inp, nf, &x, &xn, dv, false, &mut k, &mut r, &mut rref, &mut stored);
                            r
                        };
                        for b in 0..4 {
                            let h = 1e-7;
                            let (mut dp, mut dm) = (d, d);
                            dp[b] += h;
                            dm[b] -= h;
                            let (rp, rm) = (residual(&dp), residual(&dm));
                            for i in 0..ne {
                                let fd = (rp[i] - rm[i]) / (2.0 * h);
                                let scale = row_max(&kd, i, 4).max(1e-30);
                                assert!(
                                    (fd - kd[i * 4 + b]).abs() <= 1e-6 * scale,
                                    "nf {nf}, α_m {biot}, {split:?}, {fracture:?}: ∂r[{i}]/∂d[{b}] = {} vs fd {fd}",
                                    kd[i * 4 + b]
                                );
                            }
                        }
                        // Where d enters, the columns are not all zero.
                        assert!(kd.iter().any(|v| *v != 0.0));
                    }
                }
            }
        }
    }

    fn pf_problem(criterion: Criterion, mass: ReactionMass, viscosity: f64) -> PhaseFieldProblem {
        let mesh = Mesh::uniform(1e-3, 1e-3, 1, 1);
        PhaseFieldProblem::new(
            &mesh,
            PhaseFieldSetup {
                length: 0.5e-3,
                criterion,
                initial_damage: vec![],
                mass,
                viscosity,
            },
        )
        .unwrap()
    }

    /// ∂r/∂x and ∂r/∂d of the phase-field residual with the trial history against central
    /// differences, for every criterion, at an intact state (no point active), a cracking
    /// one (active and inactive points side by side) and a cracked one (d near 1, every
    /// point active).
    #[test]
    fn the_phase_field_residual_with_its_history_has_the_exact_tangent() {
        let g = geometry();
        let criteria = [
            Criterion::Griffith { gc: 1.0 },
            Criterion::Rankine {
                sigma_cr: 0.5e6,
                zeta: 1.0,
                stress: RankineStress::Undegraded,
            },
            Criterion::Rankine {
                sigma_cr: 0.5e6,
                zeta: 1.0,
                stress: RankineStress::Degraded,
            },
        ];
        let mat = clay(1.0);
        for criterion in criteria {
            for (mass, viscosity) in [(ReactionMass::Lumped, 0.0), (ReactionMass::Consistent, 5.0)] {
                for split in [EnergySplit::Spectral, EnergySplit::Isotropic] {
                    let pf = pf_problem(criterion, mass, viscosity);
                    let mut inp = input(&mat, split, FracturePermeability::None);
                    inp.eps0 = Sym2::new(1e-3, -2e-3, 1e-3);
                    let nf = 3;
                    let ne = 4 * nf;
                    let (x, _) = state(nf, 20.0);
                    let viscous = (viscosity > 0.0).then_some((viscosity / 10.0, [0.0, 0.1, 0.2, 0.0]));
                    // The history is placed below (factor < 1: active) or above the force
                    // at each point of the state's own d.
                    let cases = [
                        ("intact", [0.0, 0.01, 0.0, 0.02], [2.0; 4]),
                        ("cracking", [0.2, 0.5, 0.4, 0.1], [0.5, 2.0, 0.9, 3.0]),
                        ("cracked", [0.97, 0.99, 0.98, 0.96], [0.5; 4]),
                    ];
                    for (what, d, factors) in cases {
                        let forces = probe_forces(&pf, &g, &inp, nf, &x, &d);
                        let h_n: [f64; 4] = [0, 1, 2, 3].map(|q| factors[q] * forces[q]);
                        let el = phase_field_element(&pf, &g, &inp, nf, &x, &d, &h_n, viscous);
                        let expected = [0, 1, 2, 3].map(|q| factors[q] < 1.0 || forces[q] <= 0.0);
                        assert_eq!(el.active, expected, "{criterion:?} {split:?} {what}: forces {forces:?}");
                        if what == "cracking" {
                            assert_eq!(
                                expected,
                                [true, false, true, false],
                                "{criterion:?} {split:?}: forces {forces:?}"
                            );
                        }
                        for j in 0..ne {
                            // Displacements reach 2e-3 m here: a step of 1e-9 m keeps round-off small.
                            let h = if j % 3 == 2 { 1.0 } else { 1e-9 };
                            let (mut xp, mut xm) = (x.clone(), x.clone());
                            xp[j] += h;
                            xm[j] -= h;
                            let rp = phase_field_element(&pf, &g, &inp, nf, &xp, &d, &h_n, viscous).r;
                            let rm = phase_field_element(&pf, &g, &inp, nf, &xm, &d, &h_n, viscous).r;
                            for a in 0..4 {
                                let fd = (rp[a] - rm[a]) / (2.0 * h);
                                let scale = row_max(&el.k_dx, a, ne).max(row_max(&el.k_dd, a, 4));
                                assert!(
                                    (fd - el.k_dx[a * ne + j]).abs() <= 1e-6 * scale,
                                    "{criterion:?} {split:?} {mass:?} {what}: ∂r[{a}]/∂x[{j}] = {} vs fd {fd}",
                                    el.k_dx[a * ne + j]
                                );
                            }
                        }
                        for b in 0..4 {
                            let h = 1e-7;
                            let (mut dp, mut dm) = (d, d);
                            dp[b] += h;
                            dm[b] -= h;
                            let rp = phase_field_element(&pf, &g, &inp, nf, &x, &dp, &h_n, viscous).r;
                            let rm = phase_field_element(&pf, &g, &inp, nf, &x, &dm, &h_n, viscous).r;
                            for a in 0..4 {
                                let fd = (rp[a] - rm[a]) / (2.0 * h);
                                let scale = row_max(&el.k_dd, a, 4);
                                assert!(
                                    (fd - el.k_dd[a * 4 + b]).abs() <= 1e-6 * scale,
                                    "{criterion:?} {split:?} {mass:?} {what}: ∂r[{a}]/∂d[{b}] = {} vs fd {fd}",
                                    el.k_dd[a * 4 + b]
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// At a tie, Hₙ = F (where every point that grew in the accepted step starts), the
    /// point is active and the tangent is the loading branch's: the one of a history just
    /// below the force, and the forward difference along a correction that loads it.
    #[test]
    fn a_tied_history_takes_the_loading_branch() {
        let g = geometry();
        let mat = clay(1.0);
        let criterion = Criterion::Rankine {
            sigma_cr: 0.5e6,
            zeta: 1.0,
            stress: RankineStress::Degraded,
        };
        let pf = pf_problem(criterion, ReactionMass::Lumped, 0.0);
        let inp = input(&mat, EnergySplit::Spectral, FracturePermeability::None);
        let nf = 3;
        let ne = 4 * nf;
        let (x, _) = state(nf, 20.0);
        let d = [0.2, 0.5, 0.4, 0.1];
        let forces = probe_forces(&pf, &g, &inp, nf, &x, &d);
        assert!(forces.iter().all(|&f| f > 0.0), "forces {forces:?}");
        let tied = phase_field_element(&pf, &g, &inp, nf, &x, &d, &forces, None);
        assert_eq!(tied.active, [true; 4]);
        let below = forces.map(|f| f * (1.0 - 1e-12));
        let loading = phase_field_element(&pf, &g, &inp, nf, &x, &d, &below, None);
        for a in 0..4 {
            let scale = row_max(&loading.k_dx, a, ne).max(row_max(&loading.k_dd, a, 4));
            for j in 0..ne {
                assert!((tied.k_dx[a * ne + j] - loading.k_dx[a * ne + j]).abs() <= 1e-9 * scale);
            }
        }
        // Scaling the displacements up raises every point's force: along it the residual
        // moves as the tied tangent says (a forward difference, the max having a kink).
        let h = 1e-7;
        let xp: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| if i % 3 == 2 { *v } else { v * (1.0 + h) })
            .collect();
        let grown = probe_forces(&pf, &g, &inp, nf, &xp, &d);
        assert!(grown.iter().zip(&forces).all(|(g, f)| g > f), "{grown:?} vs {forces:?}");
        let rp = phase_field_element(&pf, &g, &inp, nf, &xp, &d, &forces, None).r;
        for a in 0..4 {
            let predicted: f64 = (0..ne).map(|j| tied.k_dx[a * ne + j] * (xp[j] - x[j])).sum();
            let scale = tied.scale[a];
            assert!(
                (rp[a] - tied.r[a] - predicted).abs() <= 1e-5 * predicted.abs() + 1e-12 * scale,
                "row {a}: moved {} against {predicted}",
                rp[a] - tied.r[a]
            );
        }
    }

    /// The driving force at each Gauss point of the element.
    fn probe_forces(
        pf: &PhaseFieldProblem,
        g: &ElementGeometry,
        inp: &ElementInput,
        nf: usize,
        x: &[f64],
        d: &[f64; 4],
    ) -> [f64; 4] {
        [0, 1, 2, 3].map(|q| {
            let eps = modified_strain(&g.grad[q], nf, |i| x[i], &inp.eps0);
            let dq: f64 = (0..4).map(|a| g.n[q][a] * d[a]).sum();
            pf.setup
                .criterion
                .gradient(
                    inp.split,
                    &inp.mat.elastic,
                    inp.degradation_k,
                    pf.setup.length,
                    &eps,
                    dq,
                )
                .value
        })
    }

    /// The gradient's value is the staggered scheme's driving force, to the bit.
    #[test]
    fn the_force_gradient_carries_the_driving_force_of_the_staggered_scheme() {
        use crate::model::boundary::{Boundaries, FlowBc, MechanicalBc, SideBc};
        use crate::model::hm::{Flow, HmProblem, HmSetup};
        let free = SideBc::new(MechanicalBc::Free, FlowBc::NoFlow);
        let mesh = Mesh::uniform(2e-3, 2e-3, 2, 2);
        for stress in [RankineStress::Undegraded, RankineStress::Degraded] {
            for criterion in [
                Criterion::Griffith { gc: 1.0 },
                Criterion::Rankine {
                    sigma_cr: 0.5e6,
                    zeta: 1.0,
                    stress,
                },
            ] {
                let mat = clay(1.0);
                let hm = HmProblem::new(HmSetup::uniform(
                    mesh.clone(),
                    Flow::Water,
                    mat,
                    Sym2::new(-1e6, 2e5, 3e5),
                    Boundaries {
                        left: free,
                        right: free,
                        bottom: free,
                        top: free,
                        points: vec![],
                    },
                ));
                let pf = pf_problem(criterion, ReactionMass::Lumped, 0.0);
                let x: Vec<f64> = (0..hm.dofs.n_dofs()).map(|i| 1e-5 * (i as f64 * 0.61).sin()).collect();
                let d: Vec<f64> = (0..mesh.n_nodes()).map(|i| 0.1 * i as f64).collect();
                let mut out = vec![[0.0; 4]; mesh.n_elems()];
                pf.driving_force(&hm, &x, &d, &mut out);
                let nodal = hm.setup.mesh.elems();
                for (e, row) in out.iter().enumerate() {
                    let ge = &hm.geometry.elems[e];
                    let inp = ElementInput {
                        eps0: mat.elastic.fictitious_strain(&Sym2::new(-1e6, 2e5, 3e5)),
                        split: hm.setup.split,
                        degradation_k: hm.setup.degradation_k,
                        ..input(&mat, hm.setup.split, FracturePermeability::None)
                    };
                    let mut xe = [0.0; 12];
                    let mut idx = [0usize; 12];
                    hm.dofs.element_dofs(&nodal[e], &mut idx);
                    for (i, &k) in idx.iter().enumerate() {
                        xe[i] = x[k];
                    }
                    for q in 0..4 {
                        let eps = modified_strain(&ge.grad[q], 3, |i| xe[i], &inp.eps0);
                        let dq: f64 = (0..4).map(|a| ge.n[q][a] * d[nodal[e][a]]).sum();
                        let f = criterion.gradient(inp.split, &mat.elastic, inp.degradation_k, 0.5e-3, &eps, dq);
                        assert_eq!(f.value, row[q], "{criterion:?}, element {e}, point {q}");
                    }
                }
            }
        }
    }
}
