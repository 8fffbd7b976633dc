//! Fine-grid reference solution of 1-D two-phase (water + gas) flow in a rigid porous
//! column, to verify the finite-element two-phase model. Written from scratch as a
//! cell-centred finite-volume code; it shares only the constitutive laws
//! ([`van_genuchten`], [`mualem_water`], [`matrix_gas`]) with the model.
//!
//! On x ∈ [0, L], with p_c = p_g − p_w, S = S_w(p_c), S_g = 1 − S and ρ_g = p_g M/(R T):
//! - water (volume form): φ (S/K_w) ∂p_w/∂t + φ ∂S/∂t − ∂/∂x(k k_rw(S)/μ_w ∂p_w/∂x) = 0;
//! - gas (mass form): ∂(φ ρ_g S_g)/∂t − ∂/∂x(ρ_g k k_rg(S)/μ_g ∂p_g/∂x) = 0;
//! - x = 0: no water flow, p_g = `pg_left`; x = L: p_w = `pw_right`, p_g = `pg_right`;
//!   initially p_w = `pw0`, p_g = `pg0` everywhere.
//!
//! Discretisation:
//! - N equal cells of width h, unknowns p_w and p_g at the centres; backward Euler, fully
//!   implicit. Storage per cell in conservative form, φ h [S (p_w − p_wⁿ)/K_w + S − Sⁿ]
//!   for water and φ h [ρ_g S_g − (ρ_g S_g)ⁿ] for gas. Each face flux is computed once and
//!   enters its two cells with opposite signs, so each fluid balances to the Newton
//!   residual (round-off, 1e-13 relative or less); the water compression term is accumulated in
//!   [`Flows1d::water_compression`].
//! - Face mobilities (k k_rw/μ_w for water, ρ_g k k_rg/μ_g for gas, density included) are
//!   the arithmetic mean of the two sides. Chosen over phase upwinding because it is
//!   second order here, while upwinding was first order with 10–20× larger errors
//!   (max |ΔS_w| against 3200 cells: 1.0e-2, 5.4e-3, 2.5e-3 on 200, 400, 800 cells, against
//!   6.3e-4, 1.6e-4, 3.8e-5 with the mean). Capillarity and the gas floor keep the front
//!   continuous, so the mean gives no oscillations.
//! - The held pressures act at the end faces over the half-cell distance h/2. There the
//!   face mobility is the mean of the end cell's and the boundary state's: at x = L the
//!   held (p_w, p_g); at x = 0, S_w(`pg_left` − p_w,0) with ρ_g(`pg_left`), since without
//!   water flow p_w at the face equals p_w of the first cell to O(h²).
//! - Newton on the coupled 2N system with the analytic Jacobian, block tridiagonal with
//!   2×2 blocks, solved by the block Thomas algorithm; an update is scaled down to at most
//!   one entry value of p_c change. Steps are uniform within each output interval (at
//!   most `dt_max`, landing on the requested times); a step whose Newton fails is halved.
//!
//! [`Column1d::example`] (with [`EXAMPLE_END_TIME`] = 400 s) is helium drainage of a
//! 50 mm column: φ = 0.3, k = 1e-15 m², μ_w = 1e-3 Pa s, K_w = 2.2e9 Pa,
//! μ_g = 1.96e-5 Pa s, M = 4e-3 kg/mol, T = 293.15 K, P_e = 0.2 MPa, m = 0.45, the default
//! power-law gas permeability ((1 − S)³ + 1e-4), p_w0 = 1 MPa, p_g0 = 1.05 MPa
//! (S_w0 = 0.9658), `pg_left` = 1.5 MPa, `pw_right` = 1 MPa, `pg_right` = 1.05 MPa. Gas
//! enters at x = 0 and drives the water out at x = L behind a steep but resolved front
//! (S_w from 0.87 to 0.97 over 4.5 mm, 0.09 L); ahead of it gas pressure spreads through the
//! floor permeability, p_w rises with it and the water saturation rises slightly above
//! S_w0 (to 0.970). After the first 100 s the front (S_w = 0.9) advances at nearly
//! constant speed, about 0.064 L per 50 s, so the time scale follows from k: the viscous time
//! φ μ_w L²/(k Δp_g) ≈ 1700 s, and 400 s puts the front at 56 % of the column, far from
//! the steady state (uniform p_w, S_w(p_g − p_w) throughout). At 400 s (reference,
//! 800 cells, dt = 0.1 s): S_w(L/4) = 0.7934, S_w(L/2) = 0.8548, p_g(L/4) = 1.4360 MPa,
//! p_g(L/2) = 1.3187 MPa, front at x = 0.5633 L = 28.2 mm.
//!
//! Convergence at 400 s (tests below; max over 101 equally spaced points):
//! - space, 100 steps: max |ΔS_w| against 1600 cells 4.9e-4, 1.2e-4, 2.4e-5 and max |Δp_g|
//!   392, 96, 19 Pa on 200, 400, 800 cells: second order (ratio 4.1, then 5 as the
//!   comparison nears the finest grid); the front position converges too (7.8e-5,
//!   3.1e-5, 6.2e-6 L).
//! - time, 200 cells: the change on halving dt from 50, 100, 200, 400 steps is 4.8e-3,
//!   2.7e-3, 1.4e-3, 7.2e-4 in S_w and 2.9, 1.7, 0.9, 0.47 kPa in p_g: first order, the
//!   error being about 1.5e-3 (S_w) and 0.9 kPa (p_g) per second of dt, largest at the
//!   front. It dominates: with 100 steps (dt = 4 s) the time error is about 5e-3 in S_w
//!   (3 % of the drop of S_w) and 3.4 kPa (0.8 % of Δp_g), against 2.3e-3 and 1.8 kPa
//!   for the space error on 100 cells.
//! - recommended reference: [`REFERENCE_CELLS`] = 800 cells, [`REFERENCE_DT`] = 0.1 s
//!   (4000 steps, 3 s in release), estimated error max |ΔS_w| 2e-4, max |Δp_g| 150 Pa,
//!   front 5e-5 L, three quarters of it from the time step (test
//!   `reference_error_estimate`, ignored by default).

use crate::material::relperm::{matrix_gas, mualem_water, MatrixGasRelPerm};
use crate::material::retention::van_genuchten;

/// Universal gas constant, J/(mol K).
pub const GAS_CONSTANT: f64 = 8.314462618;

/// End time of [`Column1d::example`], s.
pub const EXAMPLE_END_TIME: f64 = 400.0;
/// Cells and step, s, recommended for the reference solution of the example (see the
/// module documentation for its error).
pub const REFERENCE_CELLS: usize = 800;
pub const REFERENCE_DT: f64 = 0.1;

/// A rigid porous column, its fluids and its boundary and initial pressures (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Column1d {
    /// Length L, m.
    pub length: f64,
    /// Porosity φ.
    pub porosity: f64,
    /// Intrinsic permeability k, m².
    pub permeability: f64,
    /// Water viscosity μ_w, Pa s.
    pub water_viscosity: f64,
    /// Water bulk modulus K_w, Pa.
    pub water_bulk: f64,
    /// Gas viscosity μ_g, Pa s.
    pub gas_viscosity: f64,
    /// Gas molar mass M, kg/mol.
    pub molar_mass: f64,
    /// Temperature T, K.
    pub temperature: f64,
    /// van Genuchten entry value P_e, Pa.
    pub entry_value: f64,
    /// van Genuchten m (n = 1/(1 − m)), also the Mualem m.
    pub m: f64,
    /// Gas relative permeability law.
    pub gas_law: MatrixGasRelPerm,
    /// Initial water and gas pressures, Pa (uniform).
    pub pw0: f64,
    pub pg0: f64,
    /// Gas pressure held at x = 0, Pa (water: no flow there).
    pub pg_left: f64,
    /// Water and gas pressures held at x = L, Pa.
    pub pw_right: f64,
    pub pg_right: f64,
}

impl Column1d {
    /// The helium-drainage verification problem of the module documentation, to be run
    /// to [`EXAMPLE_END_TIME`].
    pub fn example() -> Self {
        Self {
            length: 0.05,
            porosity: 0.3,
            permeability: 1e-15,
            water_viscosity: 1e-3,
            water_bulk: 2.2e9,
            gas_viscosity: 1.96e-5,
            molar_mass: 4e-3,
            temperature: 293.15,
            entry_value: 0.2e6,
            m: 0.45,
            gas_law: MatrixGasRelPerm::default(),
            pw0: 1.0e6,
            pg0: 1.05e6,
            pg_left: 1.5e6,
            pw_right: 1.0e6,
            pg_right: 1.05e6,
        }
    }

    /// ρ_g/p_g = M/(R T), kg/(m³ Pa).
    fn gas_factor(&self) -> f64 {
        self.molar_mass / (GAS_CONSTANT * self.temperature)
    }

    fn check(&self) -> Result<(), String> {
        let positive = [
            ("length", self.length),
            ("porosity", self.porosity),
            ("permeability", self.permeability),
            ("water_viscosity", self.water_viscosity),
            ("water_bulk", self.water_bulk),
            ("gas_viscosity", self.gas_viscosity),
            ("molar_mass", self.molar_mass),
            ("temperature", self.temperature),
            ("entry_value", self.entry_value),
            ("pg0", self.pg0),
            ("pg_left", self.pg_left),
            ("pg_right", self.pg_right),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be positive and finite, got {v}"));
            }
        }
        for (name, v) in [("pw0", self.pw0), ("pw_right", self.pw_right)] {
            if !v.is_finite() {
                return Err(format!("{name} must be finite, got {v}"));
            }
        }
        if !(self.porosity < 1.0 && self.m > 0.0 && self.m < 1.0) {
            return Err(format!(
                "need porosity < 1 and 0 < m < 1, got {} and {}",
                self.porosity, self.m
            ));
        }
        Ok(())
    }
}

/// A field of a [`Profile1d`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Pw,
    Pg,
    Sw,
}

/// Cumulative exchanges through the ends, and the water stored by compression, from t = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flows1d {
    /// Gas mass that entered at x = 0, kg/m².
    pub gas_in: f64,
    /// Gas mass that left at x = L, kg/m².
    pub gas_out: f64,
    /// Water volume that entered at x = 0, m³/m² (zero: no flow there).
    pub water_in: f64,
    /// Water volume that left at x = L, m³/m².
    pub water_out: f64,
    /// Water volume stored by compression, ∫∫ φ (S/K_w) ∂p_w/∂t dx dt, m³/m².
    pub water_compression: f64,
}

/// The state of the column at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile1d {
    /// Time, s.
    pub t: f64,
    /// Cell centres, m.
    pub x: Vec<f64>,
    /// Water and gas pressures, Pa, and water saturation, per cell.
    pub pw: Vec<f64>,
    pub pg: Vec<f64>,
    pub s_w: Vec<f64>,
    /// [p_w, p_g, S_w] at x = 0 and at x = L: the held pressures, p_w(0) = p_w of the first
    /// cell (no flow), and S_w of the end's capillary pressure.
    pub ends: [[f64; 3]; 2],
    /// ∫ φ ρ_g S_g dx, kg/m².
    pub gas_mass: f64,
    /// ∫ φ S_w dx, m³/m².
    pub water_volume: f64,
    pub flows: Flows1d,
}

impl Profile1d {
    fn values(&self, field: Field) -> (&[f64], usize) {
        match field {
            Field::Pw => (&self.pw, 0),
            Field::Pg => (&self.pg, 1),
            Field::Sw => (&self.s_w, 2),
        }
    }

    /// `field` at `x` (clamped into [0, L]): linear between cell centres and between the
    /// end cells and the end values.
    pub fn at(&self, field: Field, x: f64) -> f64 {
        let (v, k) = self.values(field);
        let n = v.len();
        // The centres are h/2 and L − h/2.
        let length = self.x[0] + self.x[n - 1];
        let x = x.clamp(0.0, length);
        let node = |j: usize| match j {
            0 => (0.0, self.ends[0][k]),
            j if j == n + 1 => (length, self.ends[1][k]),
            j => (self.x[j - 1], v[j - 1]),
        };
        let j = self.x.partition_point(|&c| c <= x);
        let ((x0, v0), (x1, v1)) = (node(j), node(j + 1));
        if x1 > x0 {
            v0 + (v1 - v0) * (x - x0) / (x1 - x0)
        } else {
            v0
        }
    }

    /// The first x, from x = 0, at which S_w rises to `s`: 0 if S_w(0) ≥ s, None if
    /// S_w < s everywhere.
    pub fn front(&self, s: f64) -> Option<f64> {
        let n = self.s_w.len();
        let length = self.x[0] + self.x[n - 1];
        let mut nodes = vec![(0.0, self.ends[0][2])];
        nodes.extend(self.x.iter().copied().zip(self.s_w.iter().copied()));
        nodes.push((length, self.ends[1][2]));
        if nodes[0].1 >= s {
            return Some(0.0);
        }
        nodes
            .windows(2)
            .find(|w| w[1].1 >= s)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (s - w[0].1) / (w[1].1 - w[0].1))
    }

    /// Relative balance errors [gas, water] between `start` and `self` of one run: the
    /// change of stored mass (volume) minus what entered and left, over the largest of the
    /// terms.
    pub fn balance_errors(&self, start: &Profile1d) -> [f64; 2] {
        let (a, b) = (&start.flows, &self.flows);
        let gas = [
            self.gas_mass - start.gas_mass,
            b.gas_in - a.gas_in,
            b.gas_out - a.gas_out,
        ];
        let water = [
            self.water_volume - start.water_volume + b.water_compression - a.water_compression,
            b.water_in - a.water_in,
            b.water_out - a.water_out,
        ];
        [gas, water].map(|[stored, inflow, outflow]| {
            let scale = stored.abs().max(inflow.abs()).max(outflow.abs());
            if scale > 0.0 {
                (stored - inflow + outflow).abs() / scale
            } else {
                0.0
            }
        })
    }
}

/// Saturation, its p_c derivative, and the water (volume) and gas (mass) mobilities with
/// their derivatives with respect to (p_w, p_g) at one state.
#[derive(Clone, Copy, Debug, Default)]
struct Local {
    s: f64,
    ds: f64,
    /// k k_rw/μ_w, m²/(Pa s).
    lw: f64,
    lw_d: [f64; 2],
    /// ρ_g k k_rg/μ_g, kg/(m Pa s).
    lg: f64,
    lg_d: [f64; 2],
}

fn local(col: &Column1d, pw: f64, pg: f64) -> Local {
    let sat = van_genuchten(pg - pw, col.entry_value, col.m);
    let krw = mualem_water(sat.s_w, col.m);
    let krg = matrix_gas(col.gas_law, sat.s_w, col.m);
    let aw = col.permeability / col.water_viscosity;
    let ag = col.gas_factor() * col.permeability / col.gas_viscosity;
    // Derivatives with respect to p_c.
    let dlw = aw * krw.dkr_ds * sat.ds_dpc;
    let dlg = ag * pg * krg.dkr_ds * sat.ds_dpc;
    Local {
        s: sat.s_w,
        ds: sat.ds_dpc,
        lw: aw * krw.kr,
        lw_d: [-dlw, dlw],
        lg: ag * pg * krg.kr,
        lg_d: [-dlg, dlg + ag * krg.kr],
    }
}

type Block = [[f64; 2]; 2];

/// Face mobility of one phase, the arithmetic mean of sides a and b, with its derivatives
/// with respect to (p_w,a, p_g,a, p_w,b, p_g,b).
fn face_mobility(a: (f64, [f64; 4]), b: (f64, [f64; 4])) -> (f64, [f64; 4]) {
    let mut d = [0.0; 4];
    for (k, dk) in d.iter_mut().enumerate() {
        *dk = 0.5 * (a.1[k] + b.1[k]);
    }
    (0.5 * (a.0 + b.0), d)
}

/// Flux a → b of phase `ph` (0 water, 1 gas) over the distance `dist` and its derivatives
/// with respect to (p_w,a, p_g,a, p_w,b, p_g,b).
fn face_flux(ph: usize, pa: f64, pb: f64, dist: f64, a: (f64, [f64; 4]), b: (f64, [f64; 4])) -> (f64, [f64; 4]) {
    let dp = pa - pb;
    let (lam, dlam) = face_mobility(a, b);
    let mut d = dlam.map(|v| v * dp / dist);
    d[ph] += lam / dist;
    d[2 + ph] -= lam / dist;
    (lam * dp / dist, d)
}

/// A cell's mobility and its derivatives placed as side a (`right` false) or b of a face.
fn side(l: f64, d: [f64; 2], right: bool) -> (f64, [f64; 4]) {
    if right {
        (l, [0.0, 0.0, d[0], d[1]])
    } else {
        (l, [d[0], d[1], 0.0, 0.0])
    }
}

/// The exchanges of one step.
#[derive(Clone, Copy, Debug, Default)]
struct StepFlows {
    gas_in: f64,
    gas_out: f64,
    water_out: f64,
    compression: f64,
}

/// The discretised column: cell count and width, ρ_g/p_g, and the state held at x = L.
struct Column<'a> {
    col: &'a Column1d,
    n: usize,
    h: f64,
    c: f64,
    right: Local,
}

/// The Newton system: block rows of J (2×2 blocks coupling cell i to i − 1, i, i + 1,
/// rows [water, gas], columns [p_w, p_g]) and the residuals.
struct System {
    lower: Vec<Block>,
    diag: Vec<Block>,
    upper: Vec<Block>,
    r: Vec<[f64; 2]>,
}

impl System {
    fn new(n: usize) -> Self {
        Self {
            lower: vec![[[0.0; 2]; 2]; n],
            diag: vec![[[0.0; 2]; 2]; n],
            upper: vec![[[0.0; 2]; 2]; n],
            r: vec![[0.0; 2]; n],
        }
    }
}

impl Column<'_> {
    /// Residuals (storage change plus dt times the net outflow, per cell, water in m³/m²,
    /// gas in kg/m²) and their Jacobian at the new pressures `pw`, `pg`.
    fn assemble(&self, old: &[[f64; 3]], pw: &[f64], pg: &[f64], dt: f64, sys: &mut System) -> StepFlows {
        let col = self.col;
        let (n, h, c) = (self.n, self.h, self.c);
        let vol = col.porosity * h;
        let loc: Vec<Local> = (0..n).map(|i| local(col, pw[i], pg[i])).collect();
        let mut flows = StepFlows::default();
        for i in 0..n {
            let (l, [pwn, pgn, sn]) = (loc[i], old[i]);
            let dpw = pw[i] - pwn;
            let comp = vol * l.s * dpw / col.water_bulk;
            flows.compression += comp;
            sys.r[i] = [
                comp + vol * (l.s - sn),
                vol * c * (pg[i] * (1.0 - l.s) - pgn * (1.0 - sn)),
            ];
            sys.diag[i] = [
                [
                    vol * (l.s / col.water_bulk - l.ds * dpw / col.water_bulk - l.ds),
                    vol * (l.ds * dpw / col.water_bulk + l.ds),
                ],
                [vol * c * pg[i] * l.ds, vol * c * ((1.0 - l.s) - pg[i] * l.ds)],
            ];
            sys.lower[i] = [[0.0; 2]; 2];
            sys.upper[i] = [[0.0; 2]; 2];
        }
        // Interior faces.
        for i in 0..n - 1 {
            let (a, b) = (&loc[i], &loc[i + 1]);
            let fw = face_flux(
                0,
                pw[i],
                pw[i + 1],
                h,
                side(a.lw, a.lw_d, false),
                side(b.lw, b.lw_d, true),
            );
            let fg = face_flux(
                1,
                pg[i],
                pg[i + 1],
                h,
                side(a.lg, a.lg_d, false),
                side(b.lg, b.lg_d, true),
            );
            for (ph, (q, d)) in [fw, fg].into_iter().enumerate() {
                sys.r[i][ph] += dt * q;
                sys.r[i + 1][ph] -= dt * q;
                for k in 0..2 {
                    sys.diag[i][ph][k] += dt * d[k];
                    sys.upper[i][ph][k] += dt * d[2 + k];
                    sys.lower[i + 1][ph][k] -= dt * d[k];
                    sys.diag[i + 1][ph][k] -= dt * d[2 + k];
                }
            }
        }
        // x = 0: gas from the held pressure into cell 0; the boundary's saturation is that
        // of p_g,left − p_w,0.
        {
            let b = local(col, pw[0], col.pg_left);
            let ghost = (b.lg, [0.0, 0.0, b.lg_d[0], 0.0]);
            let (q, d) = face_flux(
                1,
                col.pg_left,
                pg[0],
                0.5 * h,
                ghost,
                side(loc[0].lg, loc[0].lg_d, true),
            );
            sys.r[0][1] -= dt * q;
            for k in 0..2 {
                sys.diag[0][1][k] -= dt * d[2 + k];
            }
            flows.gas_in = dt * q;
        }
        // x = L: both phases from the last cell to the held pressures.
        {
            let (a, g) = (&loc[n - 1], &self.right);
            let fw = face_flux(
                0,
                pw[n - 1],
                col.pw_right,
                0.5 * h,
                side(a.lw, a.lw_d, false),
                (g.lw, [0.0; 4]),
            );
            let fg = face_flux(
                1,
                pg[n - 1],
                col.pg_right,
                0.5 * h,
                side(a.lg, a.lg_d, false),
                (g.lg, [0.0; 4]),
            );
            for (ph, (q, d)) in [fw, fg].into_iter().enumerate() {
                sys.r[n - 1][ph] += dt * q;
                for k in 0..2 {
                    sys.diag[n - 1][ph][k] += dt * d[k];
                }
            }
            flows.water_out = dt * fw.0;
            flows.gas_out = dt * fg.0;
        }
        flows
    }
}

/// Inverse of a 2×2 block, None if it is singular.
fn inv2(m: &Block) -> Option<Block> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

fn mul(a: &Block, b: &Block) -> Block {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn mulv(a: &Block, v: [f64; 2]) -> [f64; 2] {
    [a[0][0] * v[0] + a[0][1] * v[1], a[1][0] * v[0] + a[1][1] * v[1]]
}

/// Solves the block-tridiagonal system for x = J⁻¹ r (block Thomas algorithm, no
/// pivoting between blocks); None if a pivot block is singular.
fn thomas(sys: &System) -> Option<Vec<[f64; 2]>> {
    let n = sys.r.len();
    let mut cp = vec![[[0.0; 2]; 2]; n];
    let mut rp = vec![[0.0; 2]; n];
    for i in 0..n {
        let mut m = sys.diag[i];
        let mut r = sys.r[i];
        if i > 0 {
            let lc = mul(&sys.lower[i], &cp[i - 1]);
            let lr = mulv(&sys.lower[i], rp[i - 1]);
            for a in 0..2 {
                r[a] -= lr[a];
                for b in 0..2 {
                    m[a][b] -= lc[a][b];
                }
            }
        }
        let inv = inv2(&m)?;
        cp[i] = mul(&inv, &sys.upper[i]);
        rp[i] = mulv(&inv, r);
    }
    let mut x = rp;
    for i in (0..n - 1).rev() {
        let cx = mulv(&cp[i], x[i + 1]);
        x[i] = [x[i][0] - cx[0], x[i][1] - cx[1]];
    }
    Some(x)
}

/// Newton iterations per step before the step is halved.
const NEWTON_MAX: usize = 30;
/// Scaled residual (saturation units, see [`Column::step`]) accepted at once.
const TIGHT_TOL: f64 = 1e-14;
/// Below this scaled residual an iteration that no longer gains a factor 10 has reached
/// round-off, and is accepted.
const LOOSE_TOL: f64 = 1e-9;
/// Halvings of a failed step before `solve` gives up.
const HALVINGS_MAX: usize = 16;

impl Column<'_> {
    /// One backward-Euler step of `dt` from `old` ([p_w, p_g, S_w] per cell): the new
    /// state and the step's exchanges, or None if Newton does not converge.
    ///
    /// The water residuals are scaled by φ h and the gas residuals by φ h ρ_g(p_max), so
    /// both read as saturations. Newton stops at a scaled residual below [`TIGHT_TOL`], or
    /// below [`LOOSE_TOL`] once an iteration gains less than a factor 10 (the round-off
    /// floor, about 1e-12 on 1600 cells, set by the differences of nearby pressures).
    fn step(&self, old: &[[f64; 3]], dt: f64, sys: &mut System) -> Option<(Vec<[f64; 3]>, StepFlows)> {
        let col = self.col;
        let n = self.n;
        let mut pw: Vec<f64> = old.iter().map(|s| s[0]).collect();
        let mut pg: Vec<f64> = old.iter().map(|s| s[1]).collect();
        let w_scale = col.porosity * self.h;
        let g_scale = w_scale * self.c * col.pg0.max(col.pg_left).max(col.pg_right);
        let mut last = f64::INFINITY;
        for _ in 0..NEWTON_MAX {
            let flows = self.assemble(old, &pw, &pg, dt, sys);
            let norm = sys
                .r
                .iter()
                .map(|r| (r[0] / w_scale).abs().max((r[1] / g_scale).abs()))
                .fold(0.0, f64::max);
            if !norm.is_finite() {
                return None;
            }
            if norm < TIGHT_TOL || (norm < LOOSE_TOL && norm > 0.1 * last) {
                let state = (0..n)
                    .map(|i| [pw[i], pg[i], van_genuchten(pg[i] - pw[i], col.entry_value, col.m).s_w])
                    .collect();
                return Some((state, flows));
            }
            last = norm;
            let dx = thomas(sys)?;
            // Damping: at most one entry value of capillary-pressure change per iteration,
            // and no gas pressure cut below a tenth of its value.
            let mut alpha: f64 = 1.0;
            for i in 0..n {
                let dpc = (dx[i][0] - dx[i][1]).abs();
                if dpc * alpha > col.entry_value {
                    alpha = col.entry_value / dpc;
                }
                if dx[i][1] * alpha > 0.9 * pg[i] {
                    alpha = 0.9 * pg[i] / dx[i][1];
                }
            }
            for i in 0..n {
                pw[i] -= alpha * dx[i][0];
                pg[i] -= alpha * dx[i][1];
            }
        }
        None
    }

    /// Advances `state` by `dt`, halving the step (recursively) where Newton fails.
    fn advance(
        &self,
        state: &mut Vec<[f64; 3]>,
        flows: &mut Flows1d,
        dt: f64,
        depth: usize,
        sys: &mut System,
    ) -> Result<(), String> {
        if let Some((new, f)) = self.step(state, dt, sys) {
            *state = new;
            flows.gas_in += f.gas_in;
            flows.gas_out += f.gas_out;
            flows.water_out += f.water_out;
            flows.water_compression += f.compression;
            return Ok(());
        }
        if depth >= HALVINGS_MAX {
            return Err(format!("Newton failed with dt = {dt:e} s after {depth} halvings"));
        }
        self.advance(state, flows, 0.5 * dt, depth + 1, sys)?;
        self.advance(state, flows, 0.5 * dt, depth + 1, sys)
    }

    /// The public view of `state` at time `t`.
    fn profile(&self, t: f64, state: &[[f64; 3]], flows: Flows1d) -> Profile1d {
        let col = self.col;
        let (n, h) = (self.n, self.h);
        let pw: Vec<f64> = state.iter().map(|s| s[0]).collect();
        let pg: Vec<f64> = state.iter().map(|s| s[1]).collect();
        let s_w: Vec<f64> = state.iter().map(|s| s[2]).collect();
        let vol = col.porosity * h;
        let left = van_genuchten(col.pg_left - pw[0], col.entry_value, col.m).s_w;
        Profile1d {
            t,
            x: (0..n).map(|i| (i as f64 + 0.5) * h).collect(),
            gas_mass: (0..n).map(|i| vol * self.c * pg[i] * (1.0 - s_w[i])).sum(),
            water_volume: s_w.iter().map(|s| vol * s).sum(),
            ends: [[pw[0], col.pg_left, left], [col.pw_right, col.pg_right, self.right.s]],
            pw,
            pg,
            s_w,
            flows,
        }
    }
}

/// Profiles at `times` (ascending, ≥ 0, each landed on exactly) on `cells` equal cells
/// with steps of at most `dt_max` s.
pub fn solve(col: &Column1d, cells: usize, times: &[f64], dt_max: f64) -> Result<Vec<Profile1d>, String> {
    col.check()?;
    if cells < 2 {
        return Err(format!("need at least 2 cells, got {cells}"));
    }
    if !(dt_max.is_finite() && dt_max > 0.0) {
        return Err(format!("dt_max must be positive, got {dt_max}"));
    }
    let h = col.length / cells as f64;
    let column = Column {
        col,
        n: cells,
        h,
        c: col.gas_factor(),
        right: local(col, col.pw_right, col.pg_right),
    };
    let s0 = van_genuchten(col.pg0 - col.pw0, col.entry_value, col.m).s_w;
    let mut state = vec![[col.pw0, col.pg0, s0]; cells];
    let mut flows = Flows1d::default();
    let mut sys = System::new(cells);
    let mut t = 0.0;
    let mut out = Vec::with_capacity(times.len());
    for &t_out in times {
        if !(t_out.is_finite() && t_out >= t) {
            return Err(format!(
                "times must be finite, ≥ 0 and ascending, got {t_out} after {t}"
            ));
        }
        let span = t_out - t;
        if span > 0.0 {
            let k = (span / dt_max * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let mut t_step = t;
            for j in 1..=k {
                let t_next = if j == k { t_out } else { t + span * j as f64 / k as f64 };
                column.advance(&mut state, &mut flows, t_next - t_step, 0, &mut sys)?;
                t_step = t_next;
            }
        }
        t = t_out;
        out.push(column.profile(t, &state, flows));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Differences between two profiles: max |ΔS_w| and max |Δp_g| (Pa) at 101 equally
    /// spaced points, and the difference of the S_w = 0.9 fronts over L.
    fn differences(a: &Profile1d, b: &Profile1d, length: f64) -> [f64; 3] {
        let mut d = [0.0_f64; 3];
        for k in 0..=100 {
            let x = k as f64 / 100.0 * length;
            d[0] = d[0].max((a.at(Field::Sw, x) - b.at(Field::Sw, x)).abs());
            d[1] = d[1].max((a.at(Field::Pg, x) - b.at(Field::Pg, x)).abs());
        }
        d[2] = (a.front(0.9).unwrap() - b.front(0.9).unwrap()).abs() / length;
        d
    }

    fn at_end(col: &Column1d, cells: usize, dt: f64) -> Profile1d {
        solve(col, cells, &[EXAMPLE_END_TIME], dt).unwrap().pop().unwrap()
    }

    #[test]
    fn each_fluid_balances_to_round_off() {
        let t = EXAMPLE_END_TIME;
        let mualem = Column1d {
            gas_law: MatrixGasRelPerm::Mualem,
            ..Column1d::example()
        };
        for col in [Column1d::example(), mualem] {
            let p = solve(&col, 200, &[0.0, 0.3 * t, t], t / 100.0).unwrap();
            for (a, b) in [(0, 1), (1, 2), (0, 2)] {
                let [gas, water] = p[b].balance_errors(&p[a]);
                println!("{:?} {a} → {b}: gas {gas:.1e}, water {water:.1e}", col.gas_law);
                assert!(gas <= 1e-9 && water <= 1e-9, "{gas:e} {water:e}");
            }
            // Something moved: gas came in and stayed, water left, none entered at x = 0.
            let (start, end) = (&p[0], &p[2]);
            assert!(end.flows.gas_in > 0.0 && end.gas_mass > 2.0 * start.gas_mass);
            assert!(end.flows.water_out > 0.0 && end.water_volume < start.water_volume);
            assert_eq!(end.flows.water_in, 0.0);
            // The ends and the centres are the interpolation's nodes.
            assert_eq!(end.at(Field::Sw, 0.0), end.ends[0][2]);
            assert_eq!(end.at(Field::Pg, -1.0), col.pg_left);
            assert_eq!(end.at(Field::Pw, col.length), col.pw_right);
            assert_eq!(end.at(Field::Pw, end.x[7]), end.pw[7]);
            let mid = 0.5 * (end.x[7] + end.x[8]);
            assert!((end.at(Field::Pg, mid) - 0.5 * (end.pg[7] + end.pg[8])).abs() < 1e-9);
        }
    }

    /// The same 100 steps on 200 to 1600 cells: the differences from 1600 cells fall by
    /// about 4 per halving of h.
    #[test]
    fn grid_convergence_is_second_order() {
        let col = Column1d::example();
        let dt = EXAMPLE_END_TIME / 100.0;
        let runs: Vec<Profile1d> = [200, 400, 800, 1600].iter().map(|&n| at_end(&col, n, dt)).collect();
        let finest = &runs[3];
        let d: Vec<[f64; 3]> = runs[..3].iter().map(|p| differences(p, finest, col.length)).collect();
        for (p, e) in runs.iter().zip(&d) {
            println!(
                "N {:4}: |ΔS_w| {:.2e}, |Δp_g| {:6.1} Pa, Δfront/L {:.1e}",
                p.x.len(),
                e[0],
                e[1],
                e[2]
            );
        }
        assert!(d[0][0] < 1e-3 && d[0][1] < 1e3 && d[0][2] < 2e-4, "{:?}", d[0]);
        for k in 0..2 {
            let (s, p) = (d[k][0] / d[k + 1][0], d[k][1] / d[k + 1][1]);
            println!("ratio {s:.2} (S_w), {p:.2} (p_g), {:.2} (front)", d[k][2] / d[k + 1][2]);
            assert!(s > 3.0 && p > 3.0, "{s} {p}");
            assert!(d[k][2] > d[k + 1][2]);
        }
    }

    /// Backward Euler on 200 cells with 50 to 800 steps: each halving of dt halves the
    /// change of the result (from 25 steps the first ratio is still 1.56).
    #[test]
    fn step_convergence_is_first_order() {
        let col = Column1d::example();
        let runs: Vec<Profile1d> = [50.0, 100.0, 200.0, 400.0, 800.0]
            .iter()
            .map(|&k| at_end(&col, 200, EXAMPLE_END_TIME / k))
            .collect();
        let d: Vec<[f64; 3]> = runs.windows(2).map(|w| differences(&w[0], &w[1], col.length)).collect();
        for (k, e) in d.iter().enumerate() {
            println!(
                "{} → {} steps: |ΔS_w| {:.2e}, |Δp_g| {:6.1} Pa, Δfront/L {:.1e}",
                50 << k,
                100 << k,
                e[0],
                e[1],
                e[2]
            );
        }
        for k in 0..3 {
            for q in 0..3 {
                let ratio = d[k][q] / d[k + 1][q];
                assert!((1.6..2.6).contains(&ratio), "{k} {q}: {ratio}");
            }
        }
    }

    #[test]
    fn equilibrium_is_preserved() {
        let col = Column1d {
            pg_left: 1.05e6,
            pw_right: 1.0e6,
            ..Column1d::example()
        };
        let p = solve(&col, 50, &[0.0, 1.0, EXAMPLE_END_TIME], 7.0).unwrap();
        let s0 = van_genuchten(col.pg0 - col.pw0, col.entry_value, col.m).s_w;
        for q in &p {
            for i in 0..50 {
                assert!((q.pw[i] - col.pw0).abs() <= 1e-9 && (q.pg[i] - col.pg0).abs() <= 1e-9);
                assert!((q.s_w[i] - s0).abs() <= 1e-15);
            }
            assert_eq!(q.flows, p[0].flows);
            assert!((q.gas_mass - p[0].gas_mass).abs() <= 1e-15 * p[0].gas_mass);
        }
    }

    /// The recommended reference (800 cells, dt = 0.1 s) against twice the cells, half and
    /// twice the step. About 15 s:
    /// `cargo test --release --lib two_phase_1d -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn reference_error_estimate() {
        let col = Column1d::example();
        let start = std::time::Instant::now();
        let reference = at_end(&col, REFERENCE_CELLS, REFERENCE_DT);
        println!("reference in {:.2} s", start.elapsed().as_secs_f64());
        let finer_grid = at_end(&col, 2 * REFERENCE_CELLS, REFERENCE_DT);
        let shorter_steps = at_end(&col, REFERENCE_CELLS, 0.5 * REFERENCE_DT);
        let coarser = at_end(&col, REFERENCE_CELLS, 2.0 * REFERENCE_DT);
        // Second order in h and first order in dt: the error is about 4/3 of the change on
        // halving h plus twice the change on halving dt.
        let h = differences(&reference, &finer_grid, col.length);
        let t = differences(&reference, &shorter_steps, col.length);
        let t2 = differences(&coarser, &reference, col.length);
        let show = |d: [f64; 3]| format!("|ΔS_w| {:.1e}, |Δp_g| {:.0} Pa, Δfront/L {:.1e}", d[0], d[1], d[2]);
        println!("change with h/2: {}; dt/2: {}; 2 dt: {}", show(h), show(t), show(t2));
        let e: [f64; 3] = std::array::from_fn(|q| 4.0 / 3.0 * h[q] + 2.0 * t[q]);
        println!("estimated error of the reference: {}", show(e));
        let r = &reference;
        println!(
            "x = 0: p_w {:.0}, S_w {:.4}; max S_w {:.4}; gas in {:.3e} out {:.3e} kg/m², water out {:.3e} m",
            r.ends[0][0],
            r.ends[0][2],
            r.s_w.iter().copied().fold(0.0, f64::max),
            r.flows.gas_in,
            r.flows.gas_out,
            r.flows.water_out
        );
        let l = col.length;
        for (name, p) in [
            ("reference", &reference),
            ("finer grid", &finer_grid),
            ("dt/2", &shorter_steps),
        ] {
            println!(
                "{name}: S_w(L/4) {:.5}, S_w(L/2) {:.5}, p_g(L/4) {:.0}, p_g(L/2) {:.0}, front/L {:.5}",
                p.at(Field::Sw, 0.25 * l),
                p.at(Field::Sw, 0.5 * l),
                p.at(Field::Pg, 0.25 * l),
                p.at(Field::Pg, 0.5 * l),
                p.front(0.9).unwrap() / l
            );
        }
    }
}
