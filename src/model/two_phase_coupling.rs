//! The phase-field columns of the two-phase element's residual
//! ([`two_phase_element`](super::two_phase::two_phase_element)): the block of the coupled
//! tangent that the monolithic scheme needs with `flow: two_phase` (#34). The residual
//! depends on the nodal phase field through g(d) on the tensile stress (Eq. 28) and the
//! crack pressure's work; through the blended permeability of Eq. 54 (Z(d) and the cubic
//! law's crack normal); through the retention and relative permeabilities blended at Z(d)
//! (Eqs. 54, 58–63), at the Gauss points (the average pore pressure π, the mobilities and
//! the compressed water) and at the nodes (the lumped storage); and, with the chain-rule
//! storage, through the start content, which that form takes at the current d.

use super::coupling::permeability_damage_derivative;
use super::kernel::{hydraulic_point, modified_strain, point_porosity, real_strain, ElementInput};
use super::two_phase::{pore_laws, retention_pair, PoreLaws, SaturationStorage, TwoPhaseParams, OFF_PG, OFF_PW};
use crate::fem::ElementGeometry;
use crate::material::hydraulics::{blend, transition, transition_derivative};
use crate::material::retention::{RetentionBlend, Saturation};
use crate::material::split::{degradation_derivative, degraded_part};

/// Derivatives in the transition value Z of the point properties of
/// [`pore_point`](super::two_phase::pore_point) that the residual uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoreDz {
    pub s_w: f64,
    pub krw: f64,
    pub krg: f64,
}

/// ∂/∂Z of S_w, k_rw and k_rg at capillary pressure `pc` and transition value `z`. With
/// the entry value blended, S_w depends on p_c/P_e alone, so ∂S_w/∂P_e = −(p_c/P_e)
/// ∂S_w/∂p_c, and P_e moves by P_f − P_p per unit Z; each relative permeability changes
/// through the blend and through S_w. With the saturations blended, only the blend moves.
pub fn pore_point_dz(params: &TwoPhaseParams, pe_matrix: f64, water_viscosity: f64, pc: f64, z: f64) -> PoreDz {
    laws_dz(
        params,
        &pore_laws(params, pe_matrix, water_viscosity, pc, z),
        pe_matrix,
        pc,
        z,
    )
}

/// [`pore_point_dz`] from the laws already evaluated at the point.
fn laws_dz(params: &TwoPhaseParams, laws: &PoreLaws, pe_matrix: f64, pc: f64, z: f64) -> PoreDz {
    let PoreLaws { sp, sf, wp, wf, gp, gf } = laws;
    let ds = saturation_dz(params, sp, sf, pe_matrix, pc, z);
    match params.blend {
        RetentionBlend::EntryValue => PoreDz {
            s_w: ds,
            krw: wf.kr - wp.kr + blend(z, wf.dkr_ds, wp.dkr_ds) * ds,
            krg: gf.kr - gp.kr + blend(z, gf.dkr_ds, gp.dkr_ds) * ds,
        },
        RetentionBlend::Saturation => PoreDz {
            s_w: ds,
            krw: wf.kr - wp.kr,
            krg: gf.kr - gp.kr,
        },
    }
}

/// ∂S_w/∂Z of [`pore_point_dz`] from the matrix's and fracture's retention `sp`, `sf`.
fn saturation_dz(params: &TwoPhaseParams, sp: &Saturation, sf: &Saturation, pe_matrix: f64, pc: f64, z: f64) -> f64 {
    match params.blend {
        RetentionBlend::EntryValue if pc > 0.0 => {
            let pe = blend(z, params.fracture_entry_value, pe_matrix);
            -(pc / pe) * sp.ds_dpc * (params.fracture_entry_value - pe_matrix)
        }
        RetentionBlend::EntryValue => 0.0,
        RetentionBlend::Saturation => sf.s_w - sp.s_w,
    }
}

/// ∂S_w/∂Z alone (the storage needs no relative permeability).
fn pore_saturation_dz(params: &TwoPhaseParams, pe_matrix: f64, pc: f64, z: f64) -> f64 {
    let (sp, sf) = retention_pair(params, pe_matrix, pc, z);
    saturation_dz(params, &sp, &sf, pe_matrix, pc, z)
}

/// ∂r_i/∂d_b of the two-phase element's residual for its 16 dofs i (per node u_x, u_y,
/// p_w, p_g) and its four nodal phase-field values b, row-major into `kd` (16 × 4), at
/// local state `x` from the step's start `xn` with nodal phase field `d`. The nodal
/// saturations are those of this element's entry value, as the element takes them.
pub fn two_phase_damage_columns(
    g: &ElementGeometry,
    inp: &ElementInput,
    tp: &TwoPhaseParams,
    x: &[f64],
    xn: &[f64],
    d: &[f64; 4],
    kd: &mut [f64],
) {
    const NF: usize = 4;
    const NE: usize = 16;
    kd[..NE * 4].fill(0.0);
    let m = inp.mat;
    let hy = &inp.hydraulics;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    let (dt, kw, muw, mug) = (inp.dt, m.fluid_bulk, m.viscosity, tp.gas.viscosity);
    let c = tp.gas.density_slope();
    let chain_rule = tp.storage == SaturationStorage::ChainRule;
    // ∫ N_a φ at x and, for the chain-rule start content, at xn.
    let (mut phi_w, mut phi_wn) = ([0.0; 4], [0.0; 4]);
    let at = |v: &[f64], n: &[f64; 4], off: usize| (0..4).map(|a| n[a] * v[NF * a + off]).sum::<f64>();
    for q in 0..4 {
        let (w, n, dn) = (g.wdet[q], &g.n[q], &g.grad[q]);
        let eps = modified_strain(dn, NF, |i| x[i], &inp.eps0);
        let dq: f64 = (0..4).map(|a| n[a] * d[a]).sum();
        let grad_d = (0..4).fold([0.0, 0.0], |acc, a| {
            [acc[0] + dn[a][0] * d[a], acc[1] + dn[a][1] * d[a]]
        });
        let (pos, _) = degraded_part(inp.split, lam, mu, &eps);
        let dg = degradation_derivative(dq, inp.degradation_k);
        let (pw, pg) = (at(x, n, OFF_PW), at(x, n, OFF_PG));
        let (mut gw, mut gg) = ([0.0; 2], [0.0; 2]);
        for a in 0..4 {
            for i in 0..2 {
                gw[i] += dn[a][i] * x[NF * a + OFF_PW];
                gg[i] += dn[a][i] * x[NF * a + OFF_PG];
            }
        }
        let pc = pg - pw;
        let z = transition(dq, hy.theta_t, hy.d_cr);
        let dz = transition_derivative(dq, hy.theta_t, hy.d_cr);
        let laws = pore_laws(tp, m.entry_value, muw, pc, z);
        let (pp, pz) = (laws.blended(z), laws_dz(tp, &laws, m.entry_value, pc, z));
        // π = p_g − S_w p_c, so ∂π/∂d(point) = −∂S_w/∂Z Z' p_c.
        let dpi = -pz.s_w * dz * pc;
        let hp = hydraulic_point(inp, &eps, dq, grad_d);
        let (phi, kt) = (hp.porosity, hp.k);
        let dk = permeability_damage_derivative(inp, &eps, dq, grad_d, n, dn);
        let kdot = |k: &[f64; 3], v: [f64; 2]| [k[0] * v[0] + k[2] * v[1], k[2] * v[0] + k[1] * v[1]];
        let (kgw, kgg) = (kdot(&kt, gw), kdot(&kt, gg));
        let rho = c * pg;
        let (mw, mg) = (pp.krw / muw, rho * pp.krg / mug);
        // Mobilities and compressed water per unit change of d at the point.
        let (dmw, dmg) = (pz.krw * dz / muw, rho * pz.krg * dz / mug);
        let dww = phi * pz.s_w * dz * pw / kw;
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja, wa, ga) = (NF * a, NF * a + 1, NF * a + OFF_PW, NF * a + OFF_PG);
            let tx = ax * pos[0] + ay * pos[2];
            let ty = ay * pos[1] + ax * pos[2];
            phi_w[a] += w * n[a] * phi;
            let gw_dot = ax * kgw[0] + ay * kgw[1];
            let gg_dot = ax * kgg[0] + ay * kgg[1];
            for b in 0..4 {
                let nb = n[b];
                kd[ia * 4 + b] += w * (dg * nb * tx - dpi * nb * ax + inp.crack_pressure * n[a] * dn[b][0]);
                kd[ja * 4 + b] += w * (dg * nb * ty - dpi * nb * ay + inp.crack_pressure * n[a] * dn[b][1]);
                let (dkw, dkg) = (kdot(&dk[b], gw), kdot(&dk[b], gg));
                let (dw_dot, dg_dot) = (ax * dkw[0] + ay * dkw[1], ax * dkg[0] + ay * dkg[1]);
                kd[wa * 4 + b] += w * (dt * (dmw * nb * gw_dot + mw * dw_dot) + n[a] * dww * nb);
                kd[ga * 4 + b] += w * dt * (dmg * nb * gg_dot + mg * dg_dot);
            }
        }
        if chain_rule {
            // The start content's compressed water, φₙ S_w(p_c,ₙ, Z(d)) p_w,ₙ/K_w.
            let epsn = modified_strain(dn, NF, |i| xn[i], &inp.eps0);
            let (phin, _) = point_porosity(inp, &real_strain(inp, &epsn));
            let (pwn, pgn) = (at(xn, n, OFF_PW), at(xn, n, OFF_PG));
            let dwwn = phin * pore_saturation_dz(tp, m.entry_value, pgn - pwn, z) * dz * pwn / kw;
            for a in 0..4 {
                phi_wn[a] += w * n[a] * phin;
                for b in 0..4 {
                    kd[(NF * a + OFF_PW) * 4 + b] -= w * n[a] * dwwn * n[b];
                }
            }
        }
    }
    // The lumped storage: node a's saturation depends on d_a alone.
    for a in 0..4 {
        let (wa, ga) = (NF * a + OFF_PW, NF * a + OFF_PG);
        let za = transition(d[a], hy.theta_t, hy.d_cr);
        let dza = transition_derivative(d[a], hy.theta_t, hy.d_cr);
        let ds = |v: &[f64]| {
            let pc = v[ga] - v[wa];
            pore_saturation_dz(tp, m.entry_value, pc, za) * dza
        };
        let s_d = ds(x);
        kd[wa * 4 + a] += phi_w[a] * s_d;
        kd[ga * 4 + a] -= phi_w[a] * c * x[ga] * s_d;
        if chain_rule {
            let s_dn = ds(xn);
            kd[wa * 4 + a] -= phi_wn[a] * s_dn;
            kd[ga * 4 + a] += phi_wn[a] * c * xn[ga] * s_dn;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::relperm::MatrixGasRelPerm;
    use crate::model::kernel::{FracturePermeability, Hydraulics};
    use crate::model::two_phase::tests::{clay, inputs, node_saturations, skewed_element, tangent_state};
    use crate::model::two_phase::{element_content, pore_point, two_phase_element};

    fn params(blend: RetentionBlend, storage: SaturationStorage) -> TwoPhaseParams {
        TwoPhaseParams {
            blend,
            matrix_gas: MatrixGasRelPerm::Mualem,
            storage,
            ..TwoPhaseParams::default()
        }
    }

    /// Central differences in Z of S_w, k_rw and k_rg, for both blends, across full
    /// saturation, the matrix entry value and far above it.
    #[test]
    fn the_z_derivatives_are_those_of_pore_point() {
        for blend in [RetentionBlend::EntryValue, RetentionBlend::Saturation] {
            let tp = params(blend, SaturationStorage::Conservative);
            for pc in [-1e5, 1e3, 0.2e6, 1e6, 5e6] {
                for z in [0.05, 0.4, 0.8, 0.97] {
                    // Central differences extrapolated (Richardson): k_rw ≈ 1 near full
                    // saturation loses digits to round-off at small steps, and S_w is
                    // steep in P_e where Z is near 1.
                    let central = |f: &dyn Fn(&crate::model::two_phase::PorePoint) -> f64, h: f64| {
                        let (p, m) = (
                            pore_point(&tp, 0.3e6, 1e-3, pc, z + h),
                            pore_point(&tp, 0.3e6, 1e-3, pc, z - h),
                        );
                        (f(&p) - f(&m)) / (2.0 * h)
                    };
                    let fd = |f: &dyn Fn(&crate::model::two_phase::PorePoint) -> f64| {
                        (4.0 * central(f, 5e-5) - central(f, 1e-4)) / 3.0
                    };
                    let dz = pore_point_dz(&tp, 0.3e6, 1e-3, pc, z);
                    for (what, fd, exact) in [
                        ("S_w", fd(&|p| p.s_w), dz.s_w),
                        ("k_rw", fd(&|p| p.krw), dz.krw),
                        ("k_rg", fd(&|p| p.krg), dz.krg),
                    ] {
                        assert!(
                            (fd - exact).abs() <= 1e-6 * fd.abs().max(1e-3),
                            "{blend:?} p_c = {pc}, Z = {z}: ∂{what}/∂Z {exact} against {fd}"
                        );
                    }
                }
            }
        }
    }

    /// The element residual at phase field `d`, with the start content as each storage
    /// form takes it (at `d_n`, or with the chain rule at `d`); `k` receives the tangent.
    #[allow(clippy::too_many_arguments)]
    fn residual(
        g: &ElementGeometry,
        inp: &ElementInput,
        tp: &TwoPhaseParams,
        x: &[f64],
        xn: &[f64],
        d: &[f64; 4],
        d_n: &[f64; 4],
        k: &mut [f64],
    ) -> Vec<f64> {
        let d_start = if tp.storage == SaturationStorage::ChainRule {
            d
        } else {
            d_n
        };
        let start = element_content(
            g,
            inp,
            tp,
            xn,
            d_start,
            &node_saturations(tp, inp, xn, d_start).map(|p| p.s_w),
        );
        let (mut r, mut rref) = (vec![0.0; 16], vec![0.0; 16]);
        two_phase_element(
            g,
            inp,
            tp,
            x,
            xn,
            d,
            &node_saturations(tp, inp, x, d),
            &start,
            true,
            k,
            &mut r,
            &mut rref,
        );
        r
    }

    /// The phase-field columns against central differences of the element residual in
    /// each nodal d, to 1e-6 of the row's largest entry (HM and d columns), at an intact
    /// state (Z ≈ 0: the degradation alone), a cracking one (Z switching across the
    /// element) and a cracked one, for both retention blends, both fracture
    /// permeabilities, both storage forms and a crack pressure.
    #[test]
    fn the_damage_columns_of_the_two_phase_residual_match_finite_differences() {
        let (g, mat, (x, xn)) = (skewed_element(), clay(), tangent_state());
        let states = [
            ("intact", [0.01, 0.02, 0.0, 0.03], [0.0; 4]),
            ("cracking", [0.1, 0.85, 0.95, 0.3], [0.05, 0.8, 0.9, 0.2]),
            ("cracked", [0.97, 0.99, 0.98, 0.995], [0.96, 0.98, 0.97, 0.99]),
        ];
        let forms = [
            (
                RetentionBlend::EntryValue,
                FracturePermeability::CubicLaw {
                    residual_aperture: 1e-6,
                },
                0.0,
            ),
            (RetentionBlend::Saturation, FracturePermeability::Multiplier(10.0), 0.0),
            (
                RetentionBlend::EntryValue,
                FracturePermeability::Multiplier(10.0),
                0.4e6,
            ),
        ];
        for storage in [SaturationStorage::Conservative, SaturationStorage::ChainRule] {
            for (blend, fracture, crack_pressure) in forms {
                let tp = params(blend, storage);
                let inp = ElementInput {
                    crack_pressure,
                    ..inputs(
                        &mat,
                        Hydraulics {
                            fracture,
                            ..Hydraulics::DEFAULT
                        },
                    )
                };
                for (state, d, d_n) in states {
                    let what = format!("{storage:?} {blend:?} {fracture:?} p_c,crack {crack_pressure}, {state}");
                    let mut k = vec![0.0; 256];
                    residual(&g, &inp, &tp, &x, &xn, &d, &d_n, &mut k);
                    let mut kd = [0.0; 64];
                    two_phase_damage_columns(&g, &inp, &tp, &x, &xn, &d, &mut kd);
                    let mut scratch = vec![0.0; 256];
                    for b in 0..4 {
                        let h = 1e-7;
                        let (mut dp, mut dm) = (d, d);
                        dp[b] += h;
                        dm[b] -= h;
                        let rp = residual(&g, &inp, &tp, &x, &xn, &dp, &d_n, &mut scratch);
                        let rm = residual(&g, &inp, &tp, &x, &xn, &dm, &d_n, &mut scratch);
                        for i in 0..16 {
                            let fd = (rp[i] - rm[i]) / (2.0 * h);
                            let row_max = (0..16)
                                .map(|c| k[i * 16 + c].abs())
                                .chain((0..4).map(|c| kd[i * 4 + c].abs()))
                                .fold(0.0, f64::max);
                            assert!(
                                (fd - kd[i * 4 + b]).abs() <= 1e-6 * row_max,
                                "{what}: ∂r[{i}]/∂d[{b}] = {} against {fd} (row max {row_max:.3e})",
                                kd[i * 4 + b]
                            );
                            // The d columns of a momentum row are small beside its
                            // stiffness: judged against themselves too, so that the
                            // pore pressure's dependence on d counts.
                            let d_max = (0..4).map(|c| kd[i * 4 + c].abs()).fold(0.0, f64::max);
                            assert!(
                                (fd - kd[i * 4 + b]).abs() <= 1e-5 * d_max + 1e-12 * row_max,
                                "{what}: ∂r[{i}]/∂d[{b}] = {} against {fd} (d columns' max {d_max:.3e})",
                                kd[i * 4 + b]
                            );
                        }
                    }
                }
            }
        }
    }
}
