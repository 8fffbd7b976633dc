//! Boundary conditions by named side, and their element-edge terms.

use crate::mesh::{Corner, Side};

/// Normal spring stiffness of a confining boundary, Pa/m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stiffness {
    Finite(f64),
    /// Constant volume: the normal displacement is held at zero.
    Infinite,
}

/// Mechanical condition on a side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MechanicalBc {
    /// Traction-free.
    Free,
    /// u·n = 0, no shear traction.
    Symmetry,
    /// Normal pressure P (compressive positive): t = −P n.
    Pressure(f64),
    /// Pressure plus a normal spring: t = −P n − k_n (u·n) n.
    Spring { pressure: f64, stiffness: Stiffness },
    /// Prescribed normal displacement u·n = value + rate · t (loading tests).
    Displacement { value: f64, rate: f64 },
}

/// Hydraulic condition on a side, for one fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlowBc {
    NoFlow,
    /// Fixed pressure (Dirichlet), Pa.
    Pressure(f64),
    /// Eq. 69: the fluid leaves at q = ρ k k_r/(μ l_q) ⟨p − p_cr⟩₊ per unit boundary length.
    Outflow(Outflow),
}

/// Parameters of the outflow condition of Eq. 69.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outflow {
    /// Critical pressure p_cr above which the fluid leaves, Pa.
    pub critical: f64,
    /// Characteristic length l_q, m (1 mm in Sect. 6.2).
    pub length: f64,
}

/// Conditions on one side: mechanical, water, and gas (two-phase runs only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideBc {
    pub mechanical: MechanicalBc,
    pub flow: FlowBc,
    pub gas: FlowBc,
}

impl SideBc {
    /// A side with a water condition and no gas flow.
    pub fn new(mechanical: MechanicalBc, flow: FlowBc) -> Self {
        Self {
            mechanical,
            flow,
            gas: FlowBc::NoFlow,
        }
    }

    /// The condition of one fluid on this side.
    pub fn fluid(&self, f: Fluid) -> FlowBc {
        match f {
            Fluid::Water => self.flow,
            Fluid::Gas => self.gas,
        }
    }
}

/// The two pore fluids of the two-phase model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fluid {
    Water,
    Gas,
}

/// A displacement component held at a corner (e.g. to remove a rigid-body mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedPoint {
    pub corner: Corner,
    /// 0 for x, 1 for y.
    pub component: usize,
    pub value: f64,
}

/// Conditions on all four sides plus point constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundaries {
    pub left: SideBc,
    pub right: SideBc,
    pub bottom: SideBc,
    pub top: SideBc,
    pub points: Vec<FixedPoint>,
}

impl Boundaries {
    pub fn side(&self, s: Side) -> &SideBc {
        match s {
            Side::Left => &self.left,
            Side::Right => &self.right,
            Side::Bottom => &self.bottom,
            Side::Top => &self.top,
        }
    }
}

/// Displacement component normal to an axis-aligned side.
pub fn normal_component(s: Side) -> usize {
    match s {
        Side::Left | Side::Right => 0,
        Side::Bottom | Side::Top => 1,
    }
}

/// Residual and tangent of a pressure-plus-spring edge of a Q4 side, for the two edge
/// nodes' displacement dofs (local order: node a, component i → 2a + i):
/// R_ai = ∫ N_a (P + k_n u·n) n_i dΓ, K_ai,bj = ∫ k_n N_a N_b n_i n_j dΓ.
pub fn spring_edge(
    length: f64,
    normal: [f64; 2],
    pressure: f64,
    kn: f64,
    u: &[f64; 4],
    r: &mut [f64; 4],
    k: &mut [f64; 16],
) {
    r.fill(0.0);
    k.fill(0.0);
    for g in crate::fem::shape::GAUSS_2 {
        let n = [0.5 * (1.0 - g), 0.5 * (1.0 + g)];
        let w = 0.5 * length;
        let un: f64 = (0..2)
            .map(|a| n[a] * (u[2 * a] * normal[0] + u[2 * a + 1] * normal[1]))
            .sum();
        for a in 0..2 {
            for i in 0..2 {
                r[2 * a + i] += w * n[a] * (pressure + kn * un) * normal[i];
                for b in 0..2 {
                    for j in 0..2 {
                        k[(2 * a + i) * 4 + 2 * b + j] += w * kn * n[a] * n[b] * normal[i] * normal[j];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_edge_gives_resultant_and_spring_tangent_is_exact() {
        let (mut r, mut k) = ([0.0; 4], [0.0; 16]);
        let u = [1e-3, 2e-3, -1e-3, 4e-3];
        spring_edge(0.5, [0.0, 1.0], 2e6, 0.0, &u, &mut r, &mut k);
        // Resultant P · L along the normal, split equally.
        assert!((r[1] + r[3] - 1e6).abs() < 1e-6);
        assert!(r[0].abs() < 1e-12 && r[2].abs() < 1e-12);
        // With a spring the residual is affine in u: tangent times Δu matches the change.
        let kn = 6e10;
        spring_edge(0.5, [0.0, 1.0], 2e6, kn, &u, &mut r, &mut k);
        let du = [3e-4, -2e-4, 1e-4, 5e-4];
        let u2: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + b).collect();
        let (mut r2, mut k2) = ([0.0; 4], [0.0; 16]);
        spring_edge(
            0.5,
            [0.0, 1.0],
            2e6,
            kn,
            &[u2[0], u2[1], u2[2], u2[3]],
            &mut r2,
            &mut k2,
        );
        for i in 0..4 {
            let pred: f64 = r[i] + (0..4).map(|j| k[i * 4 + j] * du[j]).sum::<f64>();
            assert!((pred - r2[i]).abs() < 1e-6 * r2[i].abs().max(1.0));
        }
    }
}
