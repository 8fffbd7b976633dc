//! Isotropic linear elasticity in plane strain, with the fictitious initial strain of
//! Eq. 48 that puts the clay's swelling pressure in as an initial effective stress.
//!
//! Voigt order (xx, yy, xy). Strains carry the engineering shear γ = 2 ε_xy in Voigt
//! vectors; `Sym2` holds tensor components. Tension positive.

use nalgebra::{Matrix3, Vector3};

/// Symmetric 2-D tensor in tensor components.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sym2 {
    pub xx: f64,
    pub yy: f64,
    pub xy: f64,
}

impl Sym2 {
    pub fn new(xx: f64, yy: f64, xy: f64) -> Self {
        Self { xx, yy, xy }
    }
    /// Strain tensor → Voigt vector with engineering shear.
    pub fn strain_voigt(&self) -> Vector3<f64> {
        Vector3::new(self.xx, self.yy, 2.0 * self.xy)
    }
    /// Stress tensor → Voigt vector.
    pub fn stress_voigt(&self) -> Vector3<f64> {
        Vector3::new(self.xx, self.yy, self.xy)
    }
    pub fn from_strain_voigt(v: &Vector3<f64>) -> Self {
        Self {
            xx: v[0],
            yy: v[1],
            xy: 0.5 * v[2],
        }
    }
    pub fn trace(&self) -> f64 {
        self.xx + self.yy
    }
}

/// Lamé parameters of an isotropic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elastic {
    pub lambda: f64,
    pub mu: f64,
}

impl Elastic {
    pub fn from_young_poisson(e: f64, nu: f64) -> Self {
        Self {
            lambda: e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            mu: e / (2.0 * (1.0 + nu)),
        }
    }
    pub fn young(&self) -> f64 {
        self.mu * (3.0 * self.lambda + 2.0 * self.mu) / (self.lambda + self.mu)
    }
    pub fn poisson(&self) -> f64 {
        self.lambda / (2.0 * (self.lambda + self.mu))
    }
    /// Constrained (oedometric) modulus λ + 2μ.
    pub fn constrained(&self) -> f64 {
        self.lambda + 2.0 * self.mu
    }

    /// Plane-strain stiffness D in Voigt form: σ = D ε with engineering shear.
    pub fn plane_strain_matrix(&self) -> Matrix3<f64> {
        let (l, m) = (self.lambda, self.mu);
        Matrix3::new(l + 2.0 * m, l, 0.0, l, l + 2.0 * m, 0.0, 0.0, 0.0, m)
    }

    /// Fictitious strain ε0 = C⁻¹ σ0 in plane strain (Eq. 48): the strain that the
    /// undamaged skeleton would need to carry σ0 with ε_zz = 0.
    pub fn fictitious_strain(&self, sigma0: &Sym2) -> Sym2 {
        let (e, nu) = (self.young(), self.poisson());
        let c = (1.0 + nu) / e;
        Sym2 {
            xx: c * ((1.0 - nu) * sigma0.xx - nu * sigma0.yy),
            yy: c * ((1.0 - nu) * sigma0.yy - nu * sigma0.xx),
            xy: c * sigma0.xy,
        }
    }

    /// Undamaged effective stress of a (modified) strain, with σ_zz of plane strain.
    pub fn stress(&self, eps: &Sym2) -> Stress {
        let tr = eps.trace();
        Stress {
            s: Sym2 {
                xx: self.lambda * tr + 2.0 * self.mu * eps.xx,
                yy: self.lambda * tr + 2.0 * self.mu * eps.yy,
                xy: 2.0 * self.mu * eps.xy,
            },
            zz: self.lambda * tr,
        }
    }
}

/// In-plane stress and the out-of-plane normal stress of plane strain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stress {
    pub s: Sym2,
    pub zz: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moduli_round_trip() {
        let m = Elastic::from_young_poisson(307e6, 0.4);
        assert!((m.young() / 307e6 - 1.0).abs() < 1e-14);
        assert!((m.poisson() - 0.4).abs() < 1e-14);
    }

    /// Eq. 48 inverts plane-strain Hooke's law: C : ε0 = σ0 in-plane, with
    /// σ_zz = ν (σ_xx + σ_yy) from ε_zz = 0.
    #[test]
    fn fictitious_strain_matches_hooke() {
        let m = Elastic::from_young_poisson(307e6, 0.4);
        for s0 in [
            Sym2::new(-5e6, -5e6, 0.0),
            Sym2::new(-5e6, -3e6, 0.0),
            Sym2::new(-7e6, -5e6, 1.2e6),
        ] {
            let e0 = m.fictitious_strain(&s0);
            let back = m.stress(&e0);
            for (a, b) in [(back.s.xx, s0.xx), (back.s.yy, s0.yy), (back.s.xy, s0.xy)] {
                assert!((a - b).abs() < 1e-8 * 1e6, "{a} vs {b}");
            }
            assert!((back.zz - 0.4 * (s0.xx + s0.yy)).abs() < 1e-2);
            let dv = m.plane_strain_matrix() * e0.strain_voigt();
            assert!((dv - s0.stress_voigt()).norm() < 1e-2);
        }
        // Sect. 3.3: σv = 3, σh = 5 MPa (compressive) gives a tensile vertical ε0.
        let e0 = m.fictitious_strain(&Sym2::new(-5e6, -3e6, 0.0));
        assert!(e0.yy > 0.0 && (e0.yy - 9.12e-4).abs() < 1e-5, "{}", e0.yy);
    }
}
