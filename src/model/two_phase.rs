//! The two-phase (water + gas) element of the HM half of the staggered scheme (Sects. 4
//! and 5): unknowns u, p_w, p_g per node, the phase field d frozen.
//!
//! Momentum (Eq. 64): ∫ ∇ˢη : σ' − ∫ π ∇·η = ∫ η·t̄, with the average pore pressure
//! π = S_w p_w + (1 − S_w) p_g = p_g − S_w p_c (MODEL.md "Mechanics").
//!
//! Water (Eq. 65, volume form, times Δt) and gas (Eq. 66 in mass form with the ideal gas
//! ρ_g = p_g M/(R T), MODEL.md "Flow"), per node a of an element:
//! ΔW_a − Δt ∫ θ s_w/ρ_w + Δt ∫ ∇θ·(k k_rw/μ_w)∇p_w + Eq. 68 on p_w,
//! ΔG_a − Δt ∫ θ s_g + Δt ∫ ∇θ·ρ_g (k k_rg/μ_g)∇p_g + ρ̄_g × Eq. 68 on p_g
//! (ρ̄_g of the element-mean gas pressure), where ΔW_a and ΔG_a are the exact changes over
//! the step of the water and gas the element holds at node a ([`element_content`]):
//! W_a = (∫ N_a φ) S_w,a + ∫ N_a φ S_w p_w/K_w, G_a = (∫ N_a φ) ρ_g,a S_g,a.
//! The first part of W_a is the pore water, the second the extra water that compression
//! packs into it (the linearised density ρ_w (1 + p_w/K_w)); expanding ΔW gives Eq. 65's
//! S_w Δε_v + φ Δ S_w + φ S_w Δp_w/K_w, expanding ΔG Eq. 66's terms, but as differences of
//! one state function the stored masses are exact whatever the step, and the domain's
//! inventory Σ W, Σ G closes against what entered and left (mass-conservative, Celia et
//! al. 1990). The saturations of the pore terms are lumped at the nodes (each node's own
//! saturation and gas density, weighted by ∫ N_a φ); the compression term, the fluxes and
//! π are taken at the Gauss points.
//!
//! The start-of-step content is evaluated with the phase field at the step's start, so a
//! saturation change caused by d (the entry value blended by Z(d), Eqs. 54, 58) is stored
//! like any other ([`SaturationStorage::Conservative`]). The paper's chain rule
//! φ ∂S/∂p_c ṗ_c (Eqs. 50–51, 65–66) drops that part; [`SaturationStorage::ChainRule`]
//! reproduces it by evaluating the start content at the current d.
//!
//! S_g = 1 − S_w; the derivative of the storage with respect to p_c appears only in the
//! tangent. Near full saturation dS_w/dp_c → 0 (`retention::van_genuchten`), so the gas
//! equation of a water-filled matrix keeps only its small gas capacity φ S_g ρ_g/p_g, its
//! flux with the gas relative-permeability floor (Eq. 61) and the stabilisation: it stays
//! a well-posed diffusion problem for p_g, and the tangent stays continuous across
//! p_c = 0 (S_w = 1, zero slope on both sides).

use super::kernel::{
    add_momentum, hydraulic_point, modified_strain, point_porosity, ppp_matrix, real_strain, ElementInput,
    Stabilisation,
};
use crate::fem::ElementGeometry;
use crate::material::hydraulics::{blend, transition};
use crate::material::relperm::{
    fourar_lenormand_gas, fourar_lenormand_water, matrix_gas, mualem_water, MatrixGasRelPerm, RelPerm,
};
use crate::material::retention::{van_genuchten, RetentionBlend, Saturation, PE_FRACTURE, VG_M};
use crate::material::split::{degradation, split_stress, DegradedStress};

/// Molar gas constant, J/(mol K).
pub const GAS_CONSTANT: f64 = 8.314_462_618;

/// Local offsets of the water and gas pressures among a node's four unknowns.
pub const OFF_PW: usize = super::kernel::OFF_P;
pub const OFF_PG: usize = 3;

/// An ideal gas (MODEL.md "Flow" **[choice]**).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    /// Molar mass, kg/mol.
    pub molar_mass: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity: f64,
    /// Temperature, K.
    pub temperature: f64,
}

impl Gas {
    /// Helium at 20 °C, the gas of the tests the paper's parameters come from.
    pub const HELIUM: Gas = Gas {
        molar_mass: 4.0e-3,
        viscosity: 1.96e-5,
        temperature: 293.15,
    };

    /// dρ_g/dp_g = M/(R T), s²/m²; ρ_g = this × p_g.
    pub fn density_slope(&self) -> f64 {
        self.molar_mass / (GAS_CONSTANT * self.temperature)
    }
}

/// Retention and relative-permeability choices of a two-phase run (Sect. 4.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPhaseParams {
    pub gas: Gas,
    /// van Genuchten shape parameter m of matrix and fracture, Eq. 58.
    pub m: f64,
    /// Entry value of a developed fracture, Pa (the matrix value is the material's).
    pub fracture_entry_value: f64,
    pub blend: RetentionBlend,
    pub matrix_gas: MatrixGasRelPerm,
    pub storage: SaturationStorage,
}

/// How the storage counts the saturation change of a step (MODEL.md, "Decisions taken
/// after the gas studies ran").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SaturationStorage {
    /// The exact change of each fluid's content, the change of S through d included:
    /// mass-conservative, so an element that fractures at fixed p_c and loses its water
    /// (S_w from about 1 to about 0) expels that water into its neighbours.
    #[default]
    Conservative,
    /// The paper's φ ∂S/∂p_c ṗ_c (Eqs. 50–51, 65–66): the change through d is not stored,
    /// so that water vanishes (and the gas that fills the fracture appears) unaccounted.
    ChainRule,
}

impl Default for TwoPhaseParams {
    /// MODEL.md: helium, m = 0.45, fracture entry value 5 Pa, entry value blended, gas
    /// power law with the 1e-4 floor.
    fn default() -> Self {
        Self {
            gas: Gas::HELIUM,
            m: VG_M,
            fracture_entry_value: PE_FRACTURE,
            blend: RetentionBlend::EntryValue,
            matrix_gas: MatrixGasRelPerm::default(),
            storage: SaturationStorage::Conservative,
        }
    }
}

/// Saturation and relative permeabilities at a point, with their derivatives with
/// respect to the capillary pressure p_c = p_g − p_w.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PorePoint {
    pub s_w: f64,
    pub ds_dpc: f64,
    pub krw: f64,
    pub dkrw_dpc: f64,
    pub krg: f64,
    pub dkrg_dpc: f64,
}

/// The retention curves of the matrix and of the fracture that Eq. 54 blends at `z`
/// (one curve twice with [`RetentionBlend::EntryValue`]).
pub(super) fn retention_pair(params: &TwoPhaseParams, pe_matrix: f64, pc: f64, z: f64) -> (Saturation, Saturation) {
    let m = params.m;
    match params.blend {
        RetentionBlend::EntryValue => {
            let pe = z * params.fracture_entry_value + (1.0 - z) * pe_matrix;
            let s = van_genuchten(pc, pe, m);
            (s, s)
        }
        RetentionBlend::Saturation => (
            van_genuchten(pc, pe_matrix, m),
            van_genuchten(pc, params.fracture_entry_value, m),
        ),
    }
}

/// The matrix's (p) and the fracture's (f) retention and relative permeabilities that
/// [`pore_point`] blends at `z`.
pub(super) struct PoreLaws {
    pub sp: Saturation,
    pub sf: Saturation,
    pub wp: RelPerm,
    pub wf: RelPerm,
    pub gp: RelPerm,
    pub gf: RelPerm,
}

impl PoreLaws {
    /// The point's properties, each blended at `z` by Eq. 54 ([`pore_point`]).
    pub(super) fn blended(&self, z: f64) -> PorePoint {
        let PoreLaws { sp, sf, wp, wf, gp, gf } = self;
        PorePoint {
            s_w: blend(z, sf.s_w, sp.s_w),
            ds_dpc: blend(z, sf.ds_dpc, sp.ds_dpc),
            krw: blend(z, wf.kr, wp.kr),
            dkrw_dpc: blend(z, wf.dkr_ds * sf.ds_dpc, wp.dkr_ds * sp.ds_dpc),
            krg: blend(z, gf.kr, gp.kr),
            dkrg_dpc: blend(z, gf.dkr_ds * sf.ds_dpc, gp.dkr_ds * sp.ds_dpc),
        }
    }
}

pub(super) fn pore_laws(params: &TwoPhaseParams, pe_matrix: f64, water_viscosity: f64, pc: f64, z: f64) -> PoreLaws {
    let m = params.m;
    let (sp, sf) = retention_pair(params, pe_matrix, pc, z);
    PoreLaws {
        wp: mualem_water(sp.s_w, m),
        wf: fourar_lenormand_water(sf.s_w),
        gp: matrix_gas(params.matrix_gas, sp.s_w, m),
        gf: fourar_lenormand_gas(sf.s_w, params.gas.viscosity, water_viscosity),
        sp,
        sf,
    }
}

/// The saturation and its slope of [`pore_point`] alone, to the bit, without the relative
/// permeabilities (the lumped storage and the outputs need only these).
pub fn pore_saturation(params: &TwoPhaseParams, pe_matrix: f64, pc: f64, z: f64) -> Saturation {
    let (sp, sf) = retention_pair(params, pe_matrix, pc, z);
    Saturation {
        s_w: blend(z, sf.s_w, sp.s_w),
        ds_dpc: blend(z, sf.ds_dpc, sp.ds_dpc),
    }
}

/// Retention (Eq. 58) and relative permeabilities (Eqs. 59–63) at capillary pressure
/// `pc` where the transition function is `z` = Z(d) (Eq. 55) and the matrix entry value
/// is `pe_matrix` (`water_viscosity` enters the viscosity ratio of Eq. 63). Each property is blended between its matrix and fracture value by
/// Eq. 54: the relative permeabilities always, the retention by `params.blend`: with
/// [`RetentionBlend::EntryValue`] one curve of the blended entry value gives one S_w for
/// both relative-permeability laws; with [`RetentionBlend::Saturation`] each law takes the
/// saturation of its own curve.
pub fn pore_point(params: &TwoPhaseParams, pe_matrix: f64, water_viscosity: f64, pc: f64, z: f64) -> PorePoint {
    pore_laws(params, pe_matrix, water_viscosity, pc, z).blended(z)
}

/// Water volume and gas mass an element stores over a step (per metre of thickness).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stored {
    pub water: f64,
    pub gas: f64,
}

/// The fluids an element holds, per node a (the storage of row a, see the module doc):
/// water as volume at the reference density, m² per metre of thickness (W_a), and gas
/// mass, kg/m (G_a).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementContent {
    pub water: [f64; 4],
    pub gas: [f64; 4],
}

impl ElementContent {
    /// The element's water volume and gas mass.
    pub fn total(&self) -> Stored {
        Stored {
            water: self.water.iter().sum(),
            gas: self.gas.iter().sum(),
        }
    }
}

/// W_a and G_a of one element at local state `x` (per node u_x, u_y, p_w, p_g) with nodal
/// phase field `d` and nodal water saturations `s_nodal` (this element's entry value):
/// the content whose change the storage of [`two_phase_element`] is, evaluated the same
/// way.
pub fn element_content(
    g: &ElementGeometry,
    inp: &ElementInput,
    tp: &TwoPhaseParams,
    x: &[f64],
    d: &[f64; 4],
    s_nodal: &[f64; 4],
) -> ElementContent {
    const NF: usize = 4;
    let m = inp.mat;
    let hy = &inp.hydraulics;
    let mut c = ElementContent::default();
    let mut pore = [0.0; 4];
    for q in 0..4 {
        let (w, n, dn) = (g.wdet[q], &g.n[q], &g.grad[q]);
        let eps = modified_strain(dn, NF, |i| x[i], &inp.eps0);
        let (phi, _) = point_porosity(inp, &real_strain(inp, &eps));
        let at = |off: usize| (0..4).map(|a| n[a] * x[NF * a + off]).sum::<f64>();
        let (pw, pg) = (at(OFF_PW), at(OFF_PG));
        let dq = (0..4).map(|a| n[a] * d[a]).sum::<f64>();
        let z = transition(dq, hy.theta_t, hy.d_cr);
        let s = pore_saturation(tp, m.entry_value, pg - pw, z).s_w;
        // Grouped as in the element's residual, so that both give the same bits.
        let ww = phi * s * pw / m.fluid_bulk;
        for a in 0..4 {
            let wn = w * n[a];
            pore[a] += wn * phi;
            c.water[a] += wn * ww;
        }
    }
    let cg = tp.gas.density_slope();
    for a in 0..4 {
        let rho = cg * x[NF * a + OFF_PG];
        c.water[a] += pore[a] * s_nodal[a];
        c.gas[a] = pore[a] * rho * (1.0 - s_nodal[a]);
    }
    c
}

/// Residual `r` and row-major tangent `k` (16 × 16) of one two-phase element; local dofs
/// per node (u_x, u_y, p_w, p_g). `d` is the frozen nodal phase field, `nodal` the nodal
/// saturations of `x` for this element's entry value and `start` the element's content at
/// the step's start ([`element_content`]); returns the content's change. `rref` receives
/// per row the sum of the magnitudes of the residual's terms, with the fluid present
/// (φ S_w p_w/K_w for water) among them, as for the single-phase element; for gas the mass
/// the pores would hold if full of gas, φ ρ_g, since a water-filled matrix holds almost
/// none and every term of its gas rows may vanish (a residual is then judged against the
/// gas it could hold). Without `tangent`, `k` is left untouched (the residual of a chord
/// step).
#[allow(clippy::too_many_arguments)]
pub fn two_phase_element(
    g: &ElementGeometry,
    inp: &ElementInput,
    tp: &TwoPhaseParams,
    x: &[f64],
    xn: &[f64],
    d: &[f64; 4],
    nodal: &[Saturation; 4],
    start: &ElementContent,
    tangent: bool,
    k: &mut [f64],
    r: &mut [f64],
    rref: &mut [f64],
) -> Stored {
    const NF: usize = 4;
    const NE: usize = 16;
    if tangent {
        k[..NE * NE].fill(0.0);
    }
    r[..NE].fill(0.0);
    rref[..NE].fill(0.0);
    let m = inp.mat;
    let (lam, mu) = (m.elastic.lambda, m.elastic.mu);
    let (dt, kw, muw, mug) = (inp.dt, m.fluid_bulk, m.viscosity, tp.gas.viscosity);
    let c = tp.gas.density_slope();
    let hy = &inp.hydraulics;
    let mut mass = [[0.0; 4]; 4];
    let mut mvec = [0.0; 4];
    let mut phi_w = [0.0; 4];
    let mut compression = [0.0; 4];
    let mut dphi_w = [[0.0; 8]; 4];
    for q in 0..4 {
        let w = g.wdet[q];
        let n = &g.n[q];
        let dn = &g.grad[q];
        let eps = modified_strain(dn, NF, |i| x[i], &inp.eps0);
        let at = |v: &[f64; 4]| (0..4).map(|a| n[a] * v[a]).sum::<f64>();
        let dq = at(d);
        let grad_d = (0..4).fold([0.0, 0.0], |acc, a| {
            [acc[0] + dn[a][0] * d[a], acc[1] + dn[a][1] * d[a]]
        });
        let DegradedStress {
            stress: sig,
            tangent: dmat,
            ..
        } = split_stress(inp.split, lam, mu, &eps, degradation(dq, inp.degradation_k), tangent);
        let (mut pw, mut pg, mut pw_n) = (0.0, 0.0, 0.0);
        let (mut gw, mut gg) = ([0.0; 2], [0.0; 2]);
        for a in 0..4 {
            let (pwa, pga) = (x[NF * a + OFF_PW], x[NF * a + OFF_PG]);
            pw += n[a] * pwa;
            pg += n[a] * pga;
            pw_n += n[a] * xn[NF * a + OFF_PW];
            for i in 0..2 {
                gw[i] += dn[a][i] * pwa;
                gg[i] += dn[a][i] * pga;
            }
        }
        // Retention at the point for π, the relative permeabilities and the compression
        // term; the pore storage takes the nodal saturations (below).
        let pc = pg - pw;
        let pp = pore_point(tp, m.entry_value, muw, pc, transition(dq, hy.theta_t, hy.d_cr));
        let (s, sp) = (pp.s_w, pp.ds_dpc);
        // Average pore pressure π = p_g − S_w p_c and its derivatives.
        let pi = pg - s * pc;
        let (dpi_dpw, dpi_dpg) = (s + sp * pc, 1.0 - s - sp * pc);
        add_momentum(
            w,
            n,
            dn,
            NF,
            &sig,
            &dmat,
            pi,
            inp.crack_pressure,
            grad_d,
            NE,
            tangent,
            k,
            r,
            rref,
        );

        let hp = hydraulic_point(inp, &eps, dq, grad_d);
        let (phi, dphi) = (hp.porosity, hp.dporosity_dev);
        let kt = hp.k;
        let kdot = |v: [f64; 2]| [kt[0] * v[0] + kt[2] * v[1], kt[2] * v[0] + kt[1] * v[1]];
        // Strain derivative of K v, per Voigt strain component j.
        let dkdot = |v: [f64; 2], j: usize| {
            [
                hp.dk[0][j] * v[0] + hp.dk[2][j] * v[1],
                hp.dk[2][j] * v[0] + hp.dk[1][j] * v[1],
            ]
        };
        let (kgw, kgg) = (kdot(gw), kdot(gg));
        let dpw = pw - pw_n;
        // The water that compression packs into the pores, at the point (the pore water
        // and the gas are lumped, below): φ S_w p_w/K_w and its derivatives (per unit N_b)
        // in p_c, p_w (direct) and ε_v. Only its change enters the residual (the start's
        // content is subtracted below).
        let ww = phi * s * pw / kw;
        let dww_dpc = phi * sp * pw / kw;
        let dww_dpw = phi * s / kw;
        let dww_dev = dphi * s * pw / kw;
        let rho = c * pg;
        let (src_w, src_g) = (dt * inp.source, dt * inp.gas_source);
        let (mw, mg) = (pp.krw / muw, rho * pp.krg / mug);
        for a in 0..4 {
            let (ax, ay) = (dn[a][0], dn[a][1]);
            let (ia, ja, wa, ga) = (NF * a, NF * a + 1, NF * a + OFF_PW, NF * a + OFF_PG);
            let wn = w * n[a];
            // ∫ N_a φ and its strain derivative, the weights of the lumped storage.
            phi_w[a] += wn * phi;
            if tangent {
                for b in 0..4 {
                    dphi_w[a][2 * b] += wn * dphi * dn[b][0];
                    dphi_w[a][2 * b + 1] += wn * dphi * dn[b][1];
                }
            }
            let fw = dt * mw * (ax * kgw[0] + ay * kgw[1]);
            let fg = dt * mg * (ax * kgg[0] + ay * kgg[1]);
            compression[a] += wn * ww;
            r[wa] += w * (-n[a] * src_w + fw);
            r[ga] += w * (-n[a] * src_g + fg);
            rref[wa] += w * (n[a] * (phi * s * (dpw.abs() + pw.abs()) / kw + src_w.abs()) + fw.abs());
            rref[ga] += w * (n[a] * src_g.abs() + fg.abs());
            mvec[a] += wn;
            // ∇N_a · (K ∇p) derivative parts that do not depend on b.
            let gw_dot = ax * kgw[0] + ay * kgw[1];
            let gg_dot = ax * kgg[0] + ay * kgg[1];
            for b in 0..4 {
                let nab = n[a] * n[b];
                mass[a][b] += w * nab;
                if !tangent {
                    continue;
                }
                let (bx, by) = (dn[b][0], dn[b][1]);
                let (ib, jb, wb, gb) = (NF * b, NF * b + 1, NF * b + OFF_PW, NF * b + OFF_PG);
                // Momentum coupling −∫ π ∇·η.
                k[ia * NE + wb] -= w * ax * dpi_dpw * n[b];
                k[ja * NE + wb] -= w * ay * dpi_dpw * n[b];
                k[ia * NE + gb] -= w * ax * dpi_dpg * n[b];
                k[ja * NE + gb] -= w * ay * dpi_dpg * n[b];
                let kgrad_b = kdot([bx, by]);
                let lap = ax * kgrad_b[0] + ay * kgrad_b[1];
                // Water row.
                let dfw_dpc = dt * pp.dkrw_dpc / muw * gw_dot;
                k[wa * NE + wb] += w * (nab * (dww_dpw - dww_dpc) + dt * mw * lap - dfw_dpc * n[b]);
                k[wa * NE + gb] += w * (nab * dww_dpc + dfw_dpc * n[b]);
                // Gas row.
                let dfg_dpc = dt * rho * pp.dkrg_dpc / mug * gg_dot;
                let dfg_dpg = dt * c * pp.krg / mug * gg_dot;
                k[ga * NE + gb] += w * (dt * mg * lap + (dfg_dpg + dfg_dpc) * n[b]);
                k[ga * NE + wb] -= w * dfg_dpc * n[b];
                // Strain dependence: ε = (bx u_x, by u_y, by u_x + bx u_y) per node b.
                for (col, de) in [(ib, [bx, 0.0, by]), (jb, [0.0, by, bx])] {
                    let dev = de[0] + de[1];
                    let (mut dfw, mut dfg) = (0.0, 0.0);
                    for (j, &dej) in de.iter().enumerate() {
                        if dej != 0.0 {
                            let (vw, vg) = (dkdot(gw, j), dkdot(gg, j));
                            dfw += dej * (ax * vw[0] + ay * vw[1]);
                            dfg += dej * (ax * vg[0] + ay * vg[1]);
                        }
                    }
                    k[wa * NE + col] += w * (n[a] * dww_dev * dev + dt * mw * dfw);
                    k[ga * NE + col] += w * dt * mg * dfg;
                }
            }
        }
    }
    // The pore water and the gas, lumped at the nodes: row a takes node a's saturation
    // and gas density, weighted by ∫ N_a φ. Evaluated at the Gauss points these storages
    // are not monotone at a sharp saturation front: on a 0.5 mm mesh of the 1-D drainage
    // test they drove the gas pressure of a water-filled node ahead of the front to
    // −1.4 MPa. At full saturation the pore water's change is ∫ N_a Δφ = ∫ N_a Δε_v, the
    // consistent term of `flow: water`.
    let mut stored = Stored::default();
    for a in 0..4 {
        let (wa, ga) = (NF * a + OFF_PW, NF * a + OFF_PG);
        let Saturation { s_w: s, ds_dpc: sp } = nodal[a];
        let fphi = phi_w[a];
        let rho = c * x[ga];
        // ΔW_a = ∫N_a φ S_a + compression − W_a,ₙ; ΔG_a = ∫N_a φ ρ_a S_g,a − G_a,ₙ.
        let dw = fphi * s + compression[a] - start.water[a];
        let dg = fphi * rho * (1.0 - s) - start.gas[a];
        r[wa] += dw;
        r[ga] += dg;
        stored.water += dw;
        stored.gas += dg;
        rref[wa] += dw.abs();
        rref[ga] += fphi * rho + dg.abs();
        if !tangent {
            continue;
        }
        let (dww_dpc, dwg_dpc, dwg_dpg) = (fphi * sp, -fphi * rho * sp, fphi * c * (1.0 - s));
        k[wa * NE + wa] -= dww_dpc;
        k[wa * NE + ga] += dww_dpc;
        k[ga * NE + ga] += dwg_dpg + dwg_dpc;
        k[ga * NE + wa] -= dwg_dpc;
        for b in 0..4 {
            for off in 0..2 {
                let j = 2 * b + off;
                k[wa * NE + NF * b + off] += dphi_w[a][j] * s;
                k[ga * NE + NF * b + off] += dphi_w[a][j] * rho * (1.0 - s);
            }
        }
    }
    if inp.stabilisation == Stabilisation::Ppp {
        // Eq. 68 on both pressures; the gas one in mass form, times ρ̄_g = c Π p_g.
        let vol: f64 = mvec.iter().sum();
        let st = ppp_matrix(&mass, &mvec, mu);
        let pg_mean = (0..4).map(|b| mvec[b] * x[NF * b + OFF_PG]).sum::<f64>() / vol;
        let rho_bar = c * pg_mean;
        let mut sdp = [0.0; 4];
        for a in 0..4 {
            for b in 0..4 {
                let s = st[a][b];
                let (wa, wb) = (NF * a + OFF_PW, NF * b + OFF_PW);
                let (ga, gb) = (NF * a + OFF_PG, NF * b + OFF_PG);
                r[wa] += s * (x[wb] - xn[wb]);
                rref[wa] += (s * (x[wb] - xn[wb])).abs();
                sdp[a] += s * (x[gb] - xn[gb]);
                if tangent {
                    k[wa * NE + wb] += s;
                    k[ga * NE + gb] += rho_bar * s;
                }
            }
        }
        for a in 0..4 {
            let ga = NF * a + OFF_PG;
            r[ga] += rho_bar * sdp[a];
            rref[ga] += (rho_bar * sdp[a]).abs();
            if !tangent {
                continue;
            }
            for b in 0..4 {
                k[ga * NE + NF * b + OFF_PG] += c * mvec[b] / vol * sdp[a];
            }
        }
    }
    stored
}

#[cfg(test)]
pub(super) mod tests;
