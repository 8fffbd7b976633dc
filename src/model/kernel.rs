//! The single-phase HM element kernel (Q4P4, backward Euler) and the pieces the two-phase
//! kernel shares with it: the modified strain, the momentum terms, the Eq. 68
//! stabilisation, the hydraulic properties at a Gauss point and the element inputs.
//!
//! Momentum (Eqs. 30, 64 with S_w = 1, gravity off): ∫ ∇ˢη : σ' − ∫ p ∇·η − ∫ η·t̄ = 0, with
//! the degraded split stress σ' = g(d) σ'⁺(ε̃) + σ'⁻(ε̃) of the modified strain ε̃ = ε + ε0
//! (Eqs. 28, 47–48); σ' = σ0 at u = 0, d = 0.
//!
//! Mass (Eq. 65 in volume form, multiplied by Δt):
//! ∫ θ [∇·(u − uₙ) + (φ/K_w)(p − pₙ)] + Δt ∫ ∇θ·(k/μ_w)∇p − Δt ∫ θ s/ρ_w
//! + (1/2G) ∫ (θ − Πθ)((p − pₙ) − Π(p − pₙ)) = 0.
//!
//! Grains are incompressible and the Biot coefficient is 1. For verification against
//! Sneddon's solution a crack pressure p_c can load the phase-field crack directly: it
//! adds p_c ∫ η·∇d, the variation of the work p_c V with V = −∫ u·∇d.

use crate::fem::ElementGeometry;
use crate::material::elasticity::{Elastic, Sym2};
use crate::material::hydraulics::{crack_normal, cubic_law, kozeny_carman, porosity, transition};
use crate::material::retention::PE_MATRIX;
use crate::material::split::{degradation, split_stress, DegradedStress, EnergySplit};
use nalgebra::{Matrix3, Vector3};

/// A node's water pressure follows its two displacements in both flows.
pub const OFF_P: usize = 2;

/// Pressure stabilisation of the equal-order Q4P4 element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stabilisation {
    None,
    /// Polynomial pressure projection, Eq. 68.
    Ppp,
}

/// Material of a zone (SI units).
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
    /// Biot coefficient of the intact material, α_m ∈ [0, 1]; the fractured material's is
    /// 1, and α(d) = α_m + (1 − α_m) Z(d) with the transition function of Eq. 55. The
    /// paper's model is α = 1 everywhere (the default). α_m = 0 makes the intact material
    /// purely elastic, as the closed forms of a fluid-driven crack in an impermeable
    /// elastic solid assume (`studies/verify_kregime.yaml`): with α = 1 the pore fluid of
    /// an impermeable matrix stiffens it to its undrained moduli, and that of the
    /// not yet permeable elements at a crack tip resists their opening. The porosity
    /// still follows ε_v (incompressible grains, MODEL.md), which is exact only at α = 1;
    /// the K-regime study, the one user of α_m < 1, holds the porosity fixed.
    pub biot_intact: f64,
    /// Gas entry value P_e of the intact material, Pa (two-phase runs; Eq. 58).
    pub entry_value: f64,
}

impl PoroMaterial {
    /// A material saturated with water at MODEL.md's constants: K_w = 2.2 GPa,
    /// ρ_w = 1000 kg/m³, μ_w = 1e-3 Pa s.
    pub fn with_water(elastic: Elastic, porosity: f64, permeability: f64) -> Self {
        Self {
            elastic,
            porosity,
            permeability,
            viscosity: 1e-3,
            fluid_bulk: 2.2e9,
            fluid_density: 1000.0,
            biot_intact: 1.0,
            entry_value: PE_MATRIX,
        }
    }

    /// Storage coefficient φ/K_w of this model (incompressible grains).
    pub fn storage(&self) -> f64 {
        self.porosity / self.fluid_bulk
    }
    pub fn mobility(&self) -> f64 {
        self.permeability / self.viscosity
    }
}

/// ε̃ = ε(u) + ε0 at a Gauss point, from a dof accessor over the element's local dofs.
pub(super) fn modified_strain(grad: &[[f64; 2]; 4], nf: usize, u: impl Fn(usize) -> f64, e0: &Sym2) -> Vector3<f64> {
    let mut e = Vector3::new(e0.xx, e0.yy, 2.0 * e0.xy);
    for a in 0..4 {
        let (ux, uy) = (u(nf * a), u(nf * a + 1));
        e[0] += grad[a][0] * ux;
        e[1] += grad[a][1] * uy;
        e[2] += grad[a][1] * ux + grad[a][0] * uy;
    }
    e
}

/// Adds one Gauss point's momentum terms (Eq. 64) to an element with `nf` fields per node
/// and `ne` local dofs: the residual ∫ Bᵀσ' − π ∇·η + p_c N ∇d (weight `w`), its
/// magnitudes, and with `tangent` the displacement tangent ∫ Bᵀ D B. The pore pressure's
/// own derivative is the caller's (it differs between the flow models).
#[allow(clippy::too_many_arguments)]
pub(super) fn add_momentum(
    w: f64,
    n: &[f64; 4],
    dn: &[[f64; 2]; 4],
    nf: usize,
    sig: &Vector3<f64>,
    dmat: &Matrix3<f64>,
    pi: f64,
    crack_pressure: f64,
    grad_d: [f64; 2],
    ne: usize,
    tangent: bool,
    k: &mut [f64],
    r: &mut [f64],
    rref: &mut [f64],
) {
    let [ddx, ddy] = grad_d;
    for a in 0..4 {
        let (ax, ay) = (dn[a][0], dn[a][1]);
        let (ia, ja) = (nf * a, nf * a + 1);
        // Bᵀσ with B_a = [[ax, 0], [0, ay], [ay, ax]].
        let pcn = crack_pressure * n[a];
        r[ia] += w * (ax * sig[0] + ay * sig[2] - pi * ax + pcn * ddx);
        r[ja] += w * (ay * sig[1] + ax * sig[2] - pi * ay + pcn * ddy);
        rref[ia] += w * ((ax * sig[0]).abs() + (ay * sig[2]).abs() + (pi * ax).abs() + (pcn * ddx).abs());
        rref[ja] += w * ((ay * sig[1]).abs() + (ax * sig[2]).abs() + (pi * ay).abs() + (pcn * ddy).abs());
        if !tangent {
            continue;
        }
        for b in 0..4 {
            let (bx, by) = (dn[b][0], dn[b][1]);
            let (ib, jb) = (nf * b, nf * b + 1);
            // D B_b, columns for u_x and u_y of node b.
            let cx = [
                dmat[(0, 0)] * bx + dmat[(0, 2)] * by,
                dmat[(1, 0)] * bx + dmat[(1, 2)] * by,
                dmat[(2, 0)] * bx + dmat[(2, 2)] * by,
            ];
            let cy = [
                dmat[(0, 1)] * by + dmat[(0, 2)] * bx,
                dmat[(1, 1)] * by + dmat[(1, 2)] * bx,
                dmat[(2, 1)] * by + dmat[(2, 2)] * bx,
            ];
            k[ia * ne + ib] += w * (ax * cx[0] + ay * cx[2]);
            k[ia * ne + jb] += w * (ax * cy[0] + ay * cy[2]);
            k[ja * ne + ib] += w * (ay * cx[1] + ax * cx[2]);
            k[ja * ne + jb] += w * (ay * cy[1] + ax * cy[2]);
        }
    }
}

/// Eq. 68 on one element: (1/2G) ∫ (θ − Πθ)(δp − Πδp) = (1/2G) (M − m mᵀ/V) δp, from the
/// consistent mass matrix M and its row sums m (V = Σ m).
pub(super) fn ppp_matrix(mass: &[[f64; 4]; 4], mvec: &[f64; 4], mu: f64) -> [[f64; 4]; 4] {
    let vol: f64 = mvec.iter().sum();
    let tau = 1.0 / (2.0 * mu);
    let mut s = [[0.0; 4]; 4];
    for a in 0..4 {
        for b in 0..4 {
            s[a][b] = tau * (mass[a][b] - mvec[a] * mvec[b] / vol);
        }
    }
    s
}

/// How the hydraulic properties follow deformation and damage (Sect. 4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydraulics {
    /// φ = φ0 + ε_v in storage and permeability (otherwise φ = φ0).
    pub porosity_update: bool,
    /// Kozeny–Carman matrix permeability, Eq. 56 (otherwise k = k0).
    pub kozeny_carman: bool,
    pub fracture: FracturePermeability,
    /// Transition function Z(d), Eq. 55.
    pub theta_t: f64,
    pub d_cr: f64,
}

impl Hydraulics {
    /// Constant porosity and permeability, no fracture flow (classical Biot).
    pub const CONSTANT: Hydraulics = Hydraulics {
        porosity_update: false,
        kozeny_carman: false,
        fracture: FracturePermeability::None,
        theta_t: 50.0,
        d_cr: 0.9,
    };
    /// MODEL.md defaults: deforming porosity, Kozeny–Carman, cubic law, θ_t = 50, d_cr = 0.9.
    pub const DEFAULT: Hydraulics = Hydraulics {
        porosity_update: true,
        kozeny_carman: true,
        fracture: FracturePermeability::CubicLaw { residual_aperture: 0.0 },
        theta_t: 50.0,
        d_cr: 0.9,
    };
}

/// Permeability of the fractured material, blended with the matrix's through Z(d), Eq. 54.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FracturePermeability {
    /// No fracture flow: the matrix permeability everywhere.
    None,
    /// Eq. 57 with the aperture from the strain, plus a residual hydraulic aperture, m,
    /// with which a shut crack still conducts along itself (0 in the paper).
    CubicLaw { residual_aperture: f64 },
    /// k_f = f k_p I (Sect. 6.2 uses f = 10).
    Multiplier(f64),
}

/// Storage and permeability at a Gauss point, with their strain derivatives.
pub(super) struct HydraulicPoint {
    pub porosity: f64,
    pub dporosity_dev: f64,
    pub storage: f64,
    pub dstorage_dev: f64,
    /// Permeability tensor (xx, yy, xy), m².
    pub k: [f64; 3],
    /// ∂k_i/∂ε_j (Voigt, engineering shear).
    pub dk: [[f64; 3]; 3],
}

/// The real strain ε = ε̃ − ε0 (Voigt ε̃ with engineering shear): porosity and aperture
/// follow deformation, not the fictitious ε0.
pub(super) fn real_strain(inp: &ElementInput, eps_tilde: &Vector3<f64>) -> Sym2 {
    Sym2::new(
        eps_tilde[0] - inp.eps0.xx,
        eps_tilde[1] - inp.eps0.yy,
        0.5 * eps_tilde[2] - inp.eps0.xy,
    )
}

/// Porosity at real strain `eps` and its derivative in ε_v (φ0 without the update).
pub(super) fn point_porosity(inp: &ElementInput, eps: &Sym2) -> (f64, f64) {
    if inp.hydraulics.porosity_update {
        porosity(inp.mat.porosity, eps.trace())
    } else {
        (inp.mat.porosity, 0.0)
    }
}

/// The intact matrix's isotropic permeability at porosity `phi` (Kozeny–Carman, or the
/// constant one) and its derivative in ε_v, given dφ/dε_v = `dphi`.
pub(super) fn matrix_permeability(inp: &ElementInput, phi: f64, dphi: f64) -> (f64, f64) {
    let m = inp.mat;
    if inp.hydraulics.kozeny_carman {
        let (k, dk) = kozeny_carman(m.permeability, m.porosity, phi);
        (k, dk * dphi)
    } else {
        (m.permeability, 0.0)
    }
}

pub(super) fn hydraulic_point(
    inp: &ElementInput,
    eps_tilde: &Vector3<f64>,
    d: f64,
    grad_d: [f64; 2],
) -> HydraulicPoint {
    let (m, h) = (inp.mat, &inp.hydraulics);
    let eps = real_strain(inp, eps_tilde);
    let (phi, dphi) = point_porosity(inp, &eps);
    let (kp, dkp) = matrix_permeability(inp, phi, dphi);
    let iso = [1.0, 1.0, 0.0];
    let z = if h.fracture == FracturePermeability::None {
        0.0
    } else {
        transition(d, h.theta_t, h.d_cr)
    };
    let mut k = [0.0; 3];
    let mut dk = [[0.0; 3]; 3];
    for i in 0..3 {
        k[i] = (1.0 - z) * kp * iso[i];
        for j in 0..2 {
            dk[i][j] = (1.0 - z) * dkp * iso[i];
        }
    }
    // Where Z is exactly 0 (with the default θ_t = 50 and d_cr = 0.9, below d ≈ 0.52,
    // where tanh rounds to −1) the fracture term would add zeros: skipping it leaves k and
    // dk as they are, and spares the crack normal and the cubic law at nearly every Gauss
    // point.
    match h.fracture {
        _ if z == 0.0 => {}
        FracturePermeability::None => {}
        FracturePermeability::Multiplier(f) => {
            for i in 0..3 {
                k[i] += z * f * kp * iso[i];
                for j in 0..2 {
                    dk[i][j] += z * f * dkp * iso[i];
                }
            }
        }
        FracturePermeability::CubicLaw { residual_aperture } => {
            let c = cubic_law(inp.h_e, crack_normal(grad_d, inp.h_e, &eps), &eps, residual_aperture);
            for i in 0..3 {
                k[i] += z * c.k[i];
                for j in 0..3 {
                    dk[i][j] += z * c.dk[i][j];
                }
            }
        }
    }
    HydraulicPoint {
        porosity: phi,
        dporosity_dev: dphi,
        storage: phi / m.fluid_bulk,
        dstorage_dev: dphi / m.fluid_bulk,
        k,
        dk,
    }
}

/// Per-element inputs of the HM kernel.
pub struct ElementInput<'a> {
    pub mat: &'a PoroMaterial,
    pub eps0: Sym2,
    /// Volumetric water source s_w/ρ_w, 1/s.
    pub source: f64,
    /// Gas mass source s_g, kg/(m³ s) (two-phase only).
    pub gas_source: f64,
    pub dt: f64,
    pub stabilisation: Stabilisation,
    pub degradation_k: f64,
    pub split: EnergySplit,
    pub crack_pressure: f64,
    pub hydraulics: Hydraulics,
    /// Element size h_e of the cubic-law aperture, m.
    pub h_e: f64,
}

/// Residual `r` and row-major tangent `k` of one element with `nf` fields per node
/// (u_x, u_y[, p]); `d` holds the frozen nodal phase field. `rref` receives, per row, the
/// sum of the magnitudes of the terms of the residual (including the stored fluid S·p),
/// so that "converged" means small compared with the stresses and fluid volumes present
/// even when they balance exactly. `stored` receives the water volume the element stores
/// over the step, ∫ (α Δε_v + S Δp) (Eq. 50 in volume form; 0 without flow). Without
/// `tangent`, `k` is left untouched (the residual of a chord step).
#[allow(clippy::too_many_arguments)]
pub fn hm_element(
    g: &ElementGeometry,
    inp: &ElementInput,
    nf: usize,
    x: &[f64],
    xn: &[f64],
    d: &[f64; 4],
    tangent: bool,
    k: &mut [f64],
    r: &mut [f64],
    rref: &mut [f64],
    stored: &mut f64,
) {
    let ne = 4 * nf;
    let flow = nf == 3;
    if tangent {
        k.fill(0.0);
    }
    r.fill(0.0);
    rref.fill(0.0);
    *stored = 0.0;
    let m = inp.mat;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    let dt = inp.dt;
    let mut mass = [[0.0; 4]; 4];
    let mut mvec = [0.0; 4];
    for q in 0..4 {
        let w = g.wdet[q];
        let n = &g.n[q];
        let dn = &g.grad[q];
        let eps = modified_strain(dn, nf, |i| x[i], &inp.eps0);
        let dq: f64 = (0..4).map(|a| n[a] * d[a]).sum();
        let (ddx, ddy) = (0..4).fold((0.0, 0.0), |acc, a| (acc.0 + dn[a][0] * d[a], acc.1 + dn[a][1] * d[a]));
        let DegradedStress {
            stress: sig,
            tangent: dmat,
            ..
        } = split_stress(inp.split, lam, mu, &eps, degradation(dq, inp.degradation_k), tangent);
        let (mut div_inc, mut p, mut dp, mut gpx, mut gpy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let alpha = if flow && m.biot_intact != 1.0 {
            let h = &inp.hydraulics;
            m.biot_intact + (1.0 - m.biot_intact) * transition(dq, h.theta_t, h.d_cr)
        } else {
            1.0
        };
        if flow {
            for a in 0..4 {
                let pa = x[nf * a + OFF_P];
                div_inc += dn[a][0] * (x[nf * a] - xn[nf * a]) + dn[a][1] * (x[nf * a + 1] - xn[nf * a + 1]);
                p += n[a] * pa;
                dp += n[a] * (pa - xn[nf * a + OFF_P]);
                gpx += dn[a][0] * pa;
                gpy += dn[a][1] * pa;
            }
        }
        add_momentum(
            w,
            n,
            dn,
            nf,
            &sig,
            &dmat,
            alpha * p,
            inp.crack_pressure,
            [ddx, ddy],
            ne,
            tangent,
            k,
            r,
            rref,
        );
        if !flow {
            continue;
        }
        let hp = hydraulic_point(inp, &eps, dq, [ddx, ddy]);
        let (kxx, kyy, kxy) = (hp.k[0], hp.k[1], hp.k[2]);
        let visc = m.viscosity;
        // Darcy: q = −(K/μ_w)∇p; here the mobility flux (K/μ_w)∇p and its strain derivative.
        let (qx, qy) = ((kxx * gpx + kxy * gpy) / visc, (kxy * gpx + kyy * gpy) / visc);
        let mut dq_de = [[0.0; 3]; 2];
        if tangent {
            for j in 0..3 {
                dq_de[0][j] = (hp.dk[0][j] * gpx + hp.dk[2][j] * gpy) / visc;
                dq_de[1][j] = (hp.dk[2][j] * gpx + hp.dk[1][j] * gpy) / visc;
            }
        }
        let storage = hp.storage;
        *stored += w * (alpha * div_inc + storage * dp);
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja, pa) = (nf * a, nf * a + 1, nf * a + OFF_P);
            let flux = dt * (ax * qx + ay * qy);
            r[pa] += w * (n[a] * (alpha * div_inc + storage * dp - dt * inp.source) + flux);
            rref[pa] += w
                * (n[a] * ((alpha * div_inc).abs() + storage * (dp.abs() + p.abs()) + (dt * inp.source).abs())
                    + flux.abs());
            mvec[a] += w * n[a];
            for b in 0..4 {
                mass[a][b] += w * n[a] * n[b];
                if !tangent {
                    continue;
                }
                let (bx, by) = (dn[b][0], dn[b][1]);
                let (ib, jb, pb) = (nf * b, nf * b + 1, nf * b + OFF_P);
                // Coupling −∫ α p ∇·η and ∫ θ α ∇·u.
                k[ia * ne + pb] -= w * alpha * ax * n[b];
                k[ja * ne + pb] -= w * alpha * ay * n[b];
                // dε/du_bx = (bx, 0, by), dε/du_by = (0, by, bx) in Voigt form.
                let dflux_x = ax * (dq_de[0][0] * bx + dq_de[0][2] * by) + ay * (dq_de[1][0] * bx + dq_de[1][2] * by);
                let dflux_y = ax * (dq_de[0][1] * by + dq_de[0][2] * bx) + ay * (dq_de[1][1] * by + dq_de[1][2] * bx);
                let dstore = n[a] * hp.dstorage_dev * dp;
                k[pa * ne + ib] += w * (alpha * n[a] * bx + dstore * bx + dt * dflux_x);
                k[pa * ne + jb] += w * (alpha * n[a] * by + dstore * by + dt * dflux_y);
                let kgrad = ax * (kxx * bx + kxy * by) + ay * (kxy * bx + kyy * by);
                k[pa * ne + pb] += w * (storage * n[a] * n[b] + dt * kgrad / visc);
            }
        }
    }
    if flow && inp.stabilisation == Stabilisation::Ppp {
        let st = ppp_matrix(&mass, &mvec, mu);
        for a in 0..4 {
            for b in 0..4 {
                let s = st[a][b];
                let (pa, pb) = (nf * a + OFF_P, nf * b + OFF_P);
                if tangent {
                    k[pa * ne + pb] += s;
                }
                r[pa] += s * (x[pb] - xn[pb]);
                rref[pa] += (s * (x[pb] - xn[pb])).abs();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clay() -> PoroMaterial {
        PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
    }

    /// Below d ≈ 0.5 the transition Z(d) rounds to exactly 0, and a cracked material's
    /// permeability and its strain derivative are the matrix's to the bit; near d = 1 the
    /// cubic law adds to them.
    #[test]
    fn the_fracture_term_adds_nothing_where_the_transition_is_zero() {
        let mat = clay();
        let input = |fracture| ElementInput {
            mat: &mat,
            eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
            source: 0.0,
            gas_source: 0.0,
            dt: 10.0,
            stabilisation: Stabilisation::Ppp,
            degradation_k: 1e-6,
            split: EnergySplit::Spectral,
            crack_pressure: 0.0,
            hydraulics: Hydraulics {
                fracture,
                ..Hydraulics::DEFAULT
            },
            h_e: 1e-3,
        };
        let cubic = input(FracturePermeability::CubicLaw {
            residual_aperture: 1e-6,
        });
        let matrix = input(FracturePermeability::None);
        let eps = Vector3::new(-8e-3, 4e-3, 5e-3);
        for (d, grad) in [(0.0, [0.0, 0.0]), (0.3, [0.0, 400.0]), (0.5, [200.0, 0.0])] {
            assert_eq!(transition(d, 50.0, 0.9), 0.0);
            let (c, m) = (
                hydraulic_point(&cubic, &eps, d, grad),
                hydraulic_point(&matrix, &eps, d, grad),
            );
            assert_eq!((c.k, c.dk), (m.k, m.dk), "d = {d}");
        }
        let (c, m) = (
            hydraulic_point(&cubic, &eps, 0.95, [0.0, 400.0]),
            hydraulic_point(&matrix, &eps, 0.95, [0.0, 400.0]),
        );
        assert!(c.k[0] > 1e3 * m.k[0], "{:?} vs {:?}", c.k, m.k);
    }

    /// The tangent is the exact derivative of the residual (central differences of the
    /// residual-only kernel, that of chord steps), with and without flow, for a damaged
    /// element whose strain has mixed-sign principal values.
    #[test]
    fn element_tangent_matches_finite_differences() {
        let g = ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]]);
        for (nf, biot_intact) in [(2, 1.0), (3, 1.0), (3, 0.3)] {
            let mat = PoroMaterial { biot_intact, ..clay() };
            let ne = 4 * nf;
            let inp = ElementInput {
                mat: &mat,
                eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
                source: 3e-4,
                gas_source: 0.0,
                dt: 10.0,
                stabilisation: Stabilisation::Ppp,
                degradation_k: 1e-6,
                split: EnergySplit::Spectral,
                crack_pressure: 1e6,
                hydraulics: Hydraulics::DEFAULT,
                h_e: 1e-3,
            };
            let d = [0.1, 0.7, 0.95, 0.3];
            let mut x = vec![0.0; ne];
            let mut xn = vec![0.0; ne];
            for i in 0..ne {
                let s = (i as f64 * 0.37).sin();
                if nf == 3 && i % 3 == 2 {
                    x[i] = 1e6 * (1.0 + s);
                    xn[i] = 1e6;
                } else {
                    x[i] = 1e-5 * s;
                    xn[i] = 0.5e-5 * s;
                }
            }
            let (mut k, mut r, mut rref) = (vec![0.0; ne * ne], vec![0.0; ne], vec![0.0; ne]);
            let mut stored = 0.0;
            hm_element(&g, &inp, nf, &x, &xn, &d, true, &mut k, &mut r, &mut rref, &mut stored);
            let (mut kp, mut rp, mut rm) = (vec![0.0; ne * ne], vec![0.0; ne], vec![0.0; ne]);
            for j in 0..ne {
                let h = if nf == 3 && j % 3 == 2 { 1.0 } else { 1e-11 };
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                hm_element(
                    &g,
                    &inp,
                    nf,
                    &xp,
                    &xn,
                    &d,
                    false,
                    &mut kp,
                    &mut rp,
                    &mut rref,
                    &mut stored,
                );
                hm_element(
                    &g,
                    &inp,
                    nf,
                    &xm,
                    &xn,
                    &d,
                    false,
                    &mut kp,
                    &mut rm,
                    &mut rref,
                    &mut stored,
                );
                for i in 0..ne {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let row_max = (0..ne).map(|c| k[i * ne + c].abs()).fold(0.0, f64::max);
                    assert!(
                        (fd - k[i * ne + j]).abs() <= 1e-6 * row_max,
                        "nf {nf}, α_m {biot_intact}: K[{i}][{j}] = {} vs fd {fd}",
                        k[i * ne + j]
                    );
                }
            }
        }
    }
}
