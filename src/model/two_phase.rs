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
    fourar_lenormand_gas, fourar_lenormand_water, matrix_gas, mualem_water, MatrixGasRelPerm,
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
    let m = params.m;
    let (sp, sf) = retention_pair(params, pe_matrix, pc, z);
    let (wp, wf) = (mualem_water(sp.s_w, m), fourar_lenormand_water(sf.s_w));
    let (gp, gf) = (
        matrix_gas(params.matrix_gas, sp.s_w, m),
        fourar_lenormand_gas(sf.s_w, params.gas.viscosity, water_viscosity),
    );
    PorePoint {
        s_w: blend(z, sf.s_w, sp.s_w),
        ds_dpc: blend(z, sf.ds_dpc, sp.ds_dpc),
        krw: blend(z, wf.kr, wp.kr),
        dkrw_dpc: blend(z, wf.dkr_ds * sf.ds_dpc, wp.dkr_ds * sp.ds_dpc),
        krg: blend(z, gf.kr, gp.kr),
        dkrg_dpc: blend(z, gf.dkr_ds * sf.ds_dpc, gp.dkr_ds * sp.ds_dpc),
    }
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
mod tests {
    use super::*;
    use crate::material::elasticity::{Elastic, Sym2};
    use crate::material::split::EnergySplit;
    use crate::model::kernel::{FracturePermeability, Hydraulics, PoroMaterial};

    fn inputs(mat: &PoroMaterial, hydraulics: Hydraulics) -> ElementInput<'_> {
        ElementInput {
            mat,
            eps0: Sym2::new(-1e-2, 2e-3, 3e-3),
            source: 0.0,
            gas_source: 1e-3,
            dt: 10.0,
            stabilisation: Stabilisation::Ppp,
            degradation_k: 1e-6,
            split: EnergySplit::Spectral,
            crack_pressure: 0.0,
            hydraulics,
            h_e: 1e-3,
        }
    }

    /// The nodal saturations of a local state, as a caller evaluates them.
    fn node_saturations(tp: &TwoPhaseParams, inp: &ElementInput, x: &[f64], d: &[f64; 4]) -> [Saturation; 4] {
        std::array::from_fn(|a| {
            let h = &inp.hydraulics;
            let pc = x[4 * a + OFF_PG] - x[4 * a + OFF_PW];
            pore_saturation(tp, inp.mat.entry_value, pc, transition(d[a], h.theta_t, h.d_cr))
        })
    }

    /// Clay of 0.3 MPa entry value that no fluid flows through.
    fn sealed_clay() -> PoroMaterial {
        PoroMaterial {
            entry_value: 0.3e6,
            permeability: 0.0,
            ..PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
        }
    }

    /// Inputs whose element residual is the storage alone: no source, no flux, no
    /// stabilisation.
    fn storage_only(mat: &PoroMaterial) -> ElementInput<'_> {
        ElementInput {
            gas_source: 0.0,
            stabilisation: Stabilisation::None,
            ..inputs(
                mat,
                Hydraulics {
                    fracture: FracturePermeability::None,
                    ..Hydraulics::DEFAULT
                },
            )
        }
    }

    /// The storage is the exact change of the content: with no flow, no source and no
    /// stabilisation, the element's residual rows sum to content(x, d) − content(xₙ, dₙ)
    /// for each fluid, and `stored` is that change, at a state that deforms (porosity
    /// change), desaturates and fractures (the entry value falls with d) at once; a step
    /// that changes nothing stores nothing.
    #[test]
    fn the_storage_is_the_change_of_the_content() {
        let g = ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]]);
        let mat = sealed_clay();
        let inp = storage_only(&mat);
        let tp = TwoPhaseParams::default();
        let (d, d_n) = ([0.1, 0.97, 0.99, 0.3], [0.0, 0.5, 0.6, 0.1]);
        let (mut x, mut xn) = (vec![0.0; 16], vec![0.0; 16]);
        for i in 0..16 {
            let s = (i as f64 * 0.37).sin();
            (x[i], xn[i]) = match i % 4 {
                2 => (1e6 * (1.0 + 0.2 * s), 1e6),
                3 => (1.3e6 + 0.4e6 * s, 1.05e6),
                _ => (3e-5 * s, 0.5e-5 * s),
            };
        }
        let content = |x: &[f64], d: &[f64; 4]| {
            element_content(&g, &inp, &tp, x, d, &node_saturations(&tp, &inp, x, d).map(|p| p.s_w))
        };
        let (now, start) = (content(&x, &d), content(&xn, &d_n));
        let (mut k, mut r, mut rref) = ([0.0; 256], [0.0; 16], [0.0; 16]);
        let nodal = node_saturations(&tp, &inp, &x, &d);
        let stored = two_phase_element(
            &g, &inp, &tp, &x, &xn, &d, &nodal, &start, false, &mut k, &mut r, &mut rref,
        );
        let (dw, dg) = (
            now.total().water - start.total().water,
            now.total().gas - start.total().gas,
        );
        assert!(dw.abs() > 1e-3 * start.total().water && dg.abs() > 1e-3 * start.total().gas);
        let rw: f64 = (0..4).map(|a| r[4 * a + OFF_PW]).sum();
        let rg: f64 = (0..4).map(|a| r[4 * a + OFF_PG]).sum();
        for (what, got, want) in [
            ("rows w", rw, dw),
            ("rows g", rg, dg),
            ("stored w", stored.water, dw),
            ("stored g", stored.gas, dg),
        ] {
            assert!((got - want).abs() <= 1e-12 * want.abs(), "{what}: {got} vs {want}");
        }
        let still = two_phase_element(
            &g,
            &inp,
            &tp,
            &xn,
            &xn,
            &d_n,
            &node_saturations(&tp, &inp, &xn, &d_n),
            &start,
            false,
            &mut k,
            &mut r,
            &mut rref,
        );
        assert_eq!((still.water, still.gas), (0.0, 0.0));
    }

    /// An element that opens (ε_v from 0 to 0.2) and fractures (d from 0 to 1, so its
    /// entry value falls from 0.3 MPa to 5 Pa and it drains at the same p_c) in one step,
    /// uniform in space: it stores exactly Δ(φ S_w) (1 + p_w/K_w) = (φ S_w − φₙ S_wₙ) V
    /// (1 + p_w/K_w) of water, which is to say it gives up the water it held, no more. The
    /// storage before the inventory, S_w Δε_v + φₙ₊₁ (S_w − S_wₙ) (+ φ S_w Δp_w/K_w, zero
    /// here), differs from that by Δφ ΔS_w V: it released about 5.5 times the water the
    /// element held.
    #[test]
    fn an_element_that_opens_and_drains_gives_up_the_water_it_held() {
        let (h, ev) = (1e-3, 0.2);
        let g = ElementGeometry::new(&[[0.0, 0.0], [h, 0.0], [h, h], [0.0, h]]);
        let mat = sealed_clay();
        let inp = storage_only(&mat);
        let tp = TwoPhaseParams::default();
        let corners = [[0.0, 0.0], [h, 0.0], [h, h], [0.0, h]];
        let (mut x, mut xn) = (vec![0.0; 16], vec![0.0; 16]);
        for a in 0..4 {
            // u = (ε_v/2) x: ε_xx = ε_yy = ε_v/2.
            x[4 * a] = 0.5 * ev * corners[a][0];
            x[4 * a + 1] = 0.5 * ev * corners[a][1];
            for v in [&mut x, &mut xn] {
                v[4 * a + OFF_PW] = 1e6;
                v[4 * a + OFF_PG] = 1.05e6;
            }
        }
        let (d, d_n) = ([1.0; 4], [0.0; 4]);
        let nodal = node_saturations(&tp, &inp, &x, &d);
        let nodal_n = node_saturations(&tp, &inp, &xn, &d_n);
        let (s, s_n) = (nodal[0].s_w, nodal_n[0].s_w);
        assert!(s_n > 0.98 && s < 0.01, "the element drains: S_w {s_n} → {s}");
        let start = element_content(&g, &inp, &tp, &xn, &d_n, &nodal_n.map(|p| p.s_w));
        let (mut k, mut r, mut rref) = ([0.0; 256], [0.0; 16], [0.0; 16]);
        let stored = two_phase_element(
            &g, &inp, &tp, &x, &xn, &d, &nodal, &start, false, &mut k, &mut r, &mut rref,
        );
        let (vol, phi0, phi) = (h * h, 0.044, 0.044 + ev);
        let exact = (phi * s - phi0 * s_n) * vol * (1.0 + 1e6 / mat.fluid_bulk);
        assert!(
            (stored.water - exact).abs() <= 1e-12 * exact.abs(),
            "{} vs {exact}",
            stored.water
        );
        let before = (s * ev + phi * (s - s_n)) * vol;
        assert!((before - exact - ev * (s - s_n) * vol).abs() < 1e-3 * exact.abs());
        assert!(
            before / exact > 5.0,
            "the old form released {before}, the element held {exact}"
        );
    }

    /// The two-phase tangent is the exact derivative of the residual (central
    /// differences of the residual-only kernel, that of chord steps), on a damaged
    /// element partly desaturated (p_c across the entry value), for both retention
    /// blends, both matrix gas laws and both fracture permeabilities.
    #[test]
    fn two_phase_tangent_matches_finite_differences() {
        let g = ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]]);
        let mat = PoroMaterial {
            entry_value: 0.3e6,
            ..PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
        };
        let cases = [
            (
                RetentionBlend::EntryValue,
                MatrixGasRelPerm::default(),
                FracturePermeability::Multiplier(10.0),
            ),
            (
                RetentionBlend::Saturation,
                MatrixGasRelPerm::Mualem,
                FracturePermeability::Multiplier(10.0),
            ),
            (
                RetentionBlend::EntryValue,
                MatrixGasRelPerm::default(),
                FracturePermeability::CubicLaw { residual_aperture: 0.0 },
            ),
        ];
        for (blend, gas_law, fracture) in cases {
            let tp = TwoPhaseParams {
                blend,
                matrix_gas: gas_law,
                ..TwoPhaseParams::default()
            };
            let inp = inputs(
                &mat,
                Hydraulics {
                    fracture,
                    ..Hydraulics::DEFAULT
                },
            );
            let d = [0.1, 0.85, 0.95, 0.3];
            let d_n = [0.05, 0.8, 0.9, 0.2];
            let (mut x, mut xn) = (vec![0.0; 16], vec![0.0; 16]);
            for i in 0..16 {
                let s = (i as f64 * 0.37).sin();
                match i % 4 {
                    2 => {
                        x[i] = 1e6 * (1.0 + 0.2 * s);
                        xn[i] = 1e6;
                    }
                    3 => {
                        x[i] = 1.3e6 + 0.4e6 * s;
                        xn[i] = 1.05e6;
                    }
                    _ => {
                        x[i] = 1e-5 * s;
                        xn[i] = 0.5e-5 * s;
                    }
                }
            }
            let (mut k, mut r, mut rref) = (vec![0.0; 256], vec![0.0; 16], vec![0.0; 16]);
            let nodal = |x: &[f64], d: &[f64; 4]| node_saturations(&tp, &inp, x, d);
            let start = element_content(&g, &inp, &tp, &xn, &d_n, &nodal(&xn, &d_n).map(|p| p.s_w));
            two_phase_element(
                &g,
                &inp,
                &tp,
                &x,
                &xn,
                &d,
                &nodal(&x, &d),
                &start,
                true,
                &mut k,
                &mut r,
                &mut rref,
            );
            let (mut kp, mut rp, mut rm) = (vec![0.0; 256], vec![0.0; 16], vec![0.0; 16]);
            for j in 0..16 {
                let h = if j % 4 >= 2 { 1.0 } else { 1e-11 };
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                two_phase_element(
                    &g,
                    &inp,
                    &tp,
                    &xp,
                    &xn,
                    &d,
                    &nodal(&xp, &d),
                    &start,
                    false,
                    &mut kp,
                    &mut rp,
                    &mut rref,
                );
                two_phase_element(
                    &g,
                    &inp,
                    &tp,
                    &xm,
                    &xn,
                    &d,
                    &nodal(&xm, &d),
                    &start,
                    false,
                    &mut kp,
                    &mut rm,
                    &mut rref,
                );
                for i in 0..16 {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let row_max = (0..16).map(|c| k[i * 16 + c].abs()).fold(0.0, f64::max);
                    assert!(
                        (fd - k[i * 16 + j]).abs() <= 1e-6 * row_max,
                        "{blend:?}, {gas_law:?}, {fracture:?}: K[{i}][{j}] = {} vs fd {fd}",
                        k[i * 16 + j]
                    );
                }
            }
        }
    }

    /// The saturation-only evaluation is pore_point's, bit for bit, for both blends across
    /// full saturation, the matrix entry value and the fracture's.
    #[test]
    fn pore_saturation_is_pore_points_saturation() {
        for blend in [RetentionBlend::EntryValue, RetentionBlend::Saturation] {
            let tp = TwoPhaseParams {
                blend,
                ..TwoPhaseParams::default()
            };
            for pc in [-1e3, 0.0, 3.0, 5.0, 1e3, 0.3e6, 18e6, 1e8] {
                for z in [0.0, 0.2, 0.7, 1.0] {
                    let p = pore_point(&tp, 18e6, 1e-3, pc, z);
                    let s = pore_saturation(&tp, 18e6, pc, z);
                    assert_eq!((s.s_w, s.ds_dpc), (p.s_w, p.ds_dpc), "{blend:?}, p_c {pc}, Z {z}");
                }
            }
        }
    }

    /// Hand-computed values of the pore point: matrix (Z = 0) at p_c = P_e, where
    /// S_w = 2^(−m); fracture (Z = 1) Fourar–Lenormand at the same saturation.
    #[test]
    fn pore_point_matches_hand_values() {
        let tp = TwoPhaseParams::default();
        let m = tp.m;
        let s = 2f64.powf(-m);
        let p = pore_point(&tp, 18e6, 1e-3, 18e6, 0.0);
        assert!((p.s_w - s).abs() < 1e-14);
        let krw = s.sqrt() * (1.0 - (1.0 - s.powf(1.0 / m)).powf(m)).powi(2);
        assert!((p.krw - krw).abs() < 1e-14);
        assert!((p.krg - ((1.0 - s).powi(3) + 1e-4)).abs() < 1e-14);
        let f = pore_point(&tp, 18e6, 1e-3, 5.0, 1.0);
        assert!((f.s_w - s).abs() < 1e-14);
        assert!((f.krw - 0.5 * s * s * (3.0 - s)).abs() < 1e-14);
        let sg = 1.0 - s;
        let r = 1.96e-5 / 1e-3;
        assert!((f.krg - (sg.powi(3) + 1.5 * r * sg * (1.0 - sg * sg))).abs() < 1e-14);
        // Saturated (p_c ≤ 0): S_w = 1, k_rw = 1, k_rg = floor, all slopes zero.
        let w = pore_point(&tp, 18e6, 1e-3, -1e3, 0.0);
        assert_eq!(
            (w.s_w, w.ds_dpc, w.krw, w.dkrw_dpc, w.dkrg_dpc),
            (1.0, 0.0, 1.0, 0.0, 0.0)
        );
        assert!((w.krg - 1e-4).abs() < 1e-18);
    }
}
