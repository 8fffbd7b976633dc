//! Miehe spectral split of the modified strain in plane strain (Eqs. 27–29), the degradation
//! function (Eq. 26) and the Griffith (Eq. 40) and Rankine-type (Eq. 49) crack driving forces.
//!
//! Voigt order (xx, yy, xy). Strain vectors carry the engineering shear γ = 2ε_xy, stress vectors
//! σ_xy; tangents are dσ_voigt/dε_voigt. Tension positive. Plane strain: the third principal
//! strain is ε_zz = 0 and adds nothing to the split.
//!
//! The split is evaluated without eigenvectors. In 2-D, with ε1,2 = m ± r and s = ε − m I,
//! Σ_a φ(ε_a) n_a⊗n_a = ½(φ(ε1) + φ(ε2)) I + B s with B = (φ(ε1) − φ(ε2))/(ε1 − ε2). For the ramp
//! φ = ⟨·⟩₊ this divided difference is exactly 1, 0 or ε1/(ε1 − ε2) (the last only when the
//! eigenvalues have opposite signs, where it is well conditioned), and it tends to φ'(m) at
//! repeated eigenvalues; so the stress and the tangent are exact, and free of cancellation, at
//! repeated and near-repeated eigenvalues without any switch. At a kink (a zero principal value,
//! zero trace, zero strain) the Heaviside step takes H(0) = ½, the value central differences give.
//! The negative parts follow from ⟨x⟩₋ = −⟨−x⟩₊: ψ⁻(ε) = ψ⁺(−ε), σ⁻(ε) = −σ⁺(−ε), D⁻(ε) = D⁺(−ε).

use nalgebra::{Matrix3, Vector3};

/// Miehe spectral split of the (modified) strain in plane strain (Eqs. 27, 29): principal in-plane
/// strains ε1, ε2, with ε3 = ε_zz = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitResponse {
    /// ψ± = λ/2 ⟨tr ε⟩±² + μ Σ_a ⟨ε_a⟩±².
    pub psi_pos: f64,
    pub psi_neg: f64,
    /// σ± = λ⟨tr ε⟩± I + 2μ Σ_a ⟨ε_a⟩± n_a⊗n_a (in-plane, stress Voigt).
    pub stress_pos: Vector3<f64>,
    pub stress_neg: Vector3<f64>,
    /// σ±_zz = λ⟨tr ε⟩±.
    pub stress_zz_pos: f64,
    pub stress_zz_neg: f64,
    /// dσ±/dε in Voigt form.
    pub tangent_pos: Matrix3<f64>,
    pub tangent_neg: Matrix3<f64>,
}

/// Degraded effective stress and tangent, Eq. 28: σ' = g σ⁺ + σ⁻.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegradedStress {
    pub stress: Vector3<f64>,
    pub stress_zz: f64,
    pub tangent: Matrix3<f64>,
    /// Undegraded ψ⁺, for the Griffith driving force.
    pub psi_pos: f64,
}

/// Principal values closer to zero than this, relative to |m| + r, are below the rounding error
/// of m ± r; they are taken as exactly zero so that their sign is not decided by noise.
const ZERO_SNAP: f64 = 16.0 * f64::EPSILON;

fn ramp(x: f64) -> f64 {
    x.max(0.0)
}

/// Derivative of the ramp, with H(0) = ½ (the central-difference value at the kink).
pub fn heaviside(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        0.0
    } else {
        0.5
    }
}

/// (⟨e1⟩₊ − ⟨e2⟩₊)/(e1 − e2) for e1 ≥ e2, with its limit H(e1) at e1 = e2; exact by cases.
fn ramp_divided_difference(e1: f64, e2: f64) -> f64 {
    if e1 == e2 {
        heaviside(e1)
    } else if e2 >= 0.0 {
        1.0
    } else if e1 <= 0.0 {
        0.0
    } else {
        e1 / (e1 - e2)
    }
}

struct Part {
    psi: f64,
    stress: Vector3<f64>,
    stress_zz: f64,
    tangent: Matrix3<f64>,
}

/// Tensile part of the split. Tangent (tensor form, ŝ = s/r, P the 2-D deviatoric projector):
/// D⁺ = λ H(tr) I⊗I + 2μ [½A' I⊗I + ¼(H1 − H2)(I⊗ŝ + ŝ⊗I) + ½(A' − B) ŝ⊗ŝ + B P],
/// A' = ½(H1 + H2); the ŝ terms vanish unless the principal strains straddle zero.
/// `r` is the radius of Mohr's circle of `eps`, |((ε_xx − ε_yy)/2, ε_xy)|, the same for
/// ε and −ε (so the two parts share it); the tangent is zero unless asked for.
fn positive_part(lambda: f64, mu: f64, eps: &Vector3<f64>, r: f64, tangent: bool) -> Part {
    let (exx, eyy, exy) = (eps[0], eps[1], 0.5 * eps[2]);
    let tr = exx + eyy;
    let m = 0.5 * tr;
    let a = 0.5 * (exx - eyy);
    let tol = ZERO_SNAP * (m.abs() + r);
    let snap = |x: f64| if x.abs() <= tol { 0.0 } else { x };
    let (e1, e2) = (snap(m + r), snap(m - r));

    let i = Vector3::new(1.0, 1.0, 0.0);
    let s = Vector3::new(a, -a, exy);
    let s_hat = if r > 0.0 { s / r } else { Vector3::zeros() };
    let (h1, h2) = (heaviside(e1), heaviside(e2));
    let (p1, p2) = (ramp(e1), ramp(e2));
    let b = ramp_divided_difference(e1, e2);
    let am = 0.5 * (h1 + h2);
    let tp = ramp(tr);

    let psi = 0.5 * lambda * tp * tp + mu * (p1 * p1 + p2 * p2);
    let stress = i * (lambda * tp + mu * (p1 + p2)) + s * (2.0 * mu * b);
    let tangent = if tangent {
        let dev = Matrix3::new(0.5, -0.5, 0.0, -0.5, 0.5, 0.0, 0.0, 0.0, 0.5);
        let ii = i * i.transpose();
        let eig = ii * (0.5 * am)
            + (i * s_hat.transpose() + s_hat * i.transpose()) * (0.25 * (h1 - h2))
            + s_hat * s_hat.transpose() * (0.5 * (am - b))
            + dev * b;
        ii * (lambda * heaviside(tr)) + eig * (2.0 * mu)
    } else {
        Matrix3::zeros()
    };
    Part {
        psi,
        stress,
        stress_zz: lambda * tp,
        tangent,
    }
}

/// Miehe spectral split of the (modified) strain in plane strain (Eqs. 27, 29): principal in-plane
/// strains ε1, ε2, with ε3 = ε_zz = 0.
pub fn spectral_split(lambda: f64, mu: f64, eps: &Vector3<f64>) -> SplitResponse {
    spectral_split_with(lambda, mu, eps, true)
}

/// [`spectral_split`], with zero tangents unless `tangent`.
fn spectral_split_with(lambda: f64, mu: f64, eps: &Vector3<f64>, tangent: bool) -> SplitResponse {
    let r = (0.5 * (eps[0] - eps[1])).hypot(0.5 * eps[2]);
    let pos = positive_part(lambda, mu, eps, r, tangent);
    let neg = positive_part(lambda, mu, &(-eps), r, tangent);
    SplitResponse {
        psi_pos: pos.psi,
        psi_neg: neg.psi,
        stress_pos: pos.stress,
        stress_neg: -neg.stress,
        stress_zz_pos: pos.stress_zz,
        stress_zz_neg: -neg.stress_zz,
        tangent_pos: pos.tangent,
        tangent_neg: neg.tangent,
    }
}

/// Eq. 26: g(d) = (1 − k)(1 − d)² + k, with residual stiffness k.
pub fn degradation(d: f64, k: f64) -> f64 {
    (1.0 - k) * (1.0 - d).powi(2) + k
}

/// dg/dd = −2(1 − k)(1 − d).
pub fn degradation_derivative(d: f64, k: f64) -> f64 {
    -2.0 * (1.0 - k) * (1.0 - d)
}

/// Degraded effective stress and tangent, Eq. 28: σ' = g σ⁺ + σ⁻ (also for σ_zz and dσ'/dε).
pub fn degraded_stress(lambda: f64, mu: f64, eps: &Vector3<f64>, g: f64) -> DegradedStress {
    degraded_stress_with(lambda, mu, eps, g, true)
}

/// [`degraded_stress`], with a zero tangent unless `tangent`.
fn degraded_stress_with(lambda: f64, mu: f64, eps: &Vector3<f64>, g: f64, tangent: bool) -> DegradedStress {
    let sp = spectral_split_with(lambda, mu, eps, tangent);
    DegradedStress {
        stress: sp.stress_pos * g + sp.stress_neg,
        stress_zz: g * sp.stress_zz_pos + sp.stress_zz_neg,
        tangent: sp.tangent_pos * g + sp.tangent_neg,
        psi_pos: sp.psi_pos,
    }
}

/// Which part of the strain energy is degraded and drives the crack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnergySplit {
    /// Spectral split of Eqs. 27–29 (the model's default): compression is not degraded.
    Spectral,
    /// No split: all of ψ is degraded and drives the crack (Bourdin et al.). A fully
    /// broken band then carries no stress in any direction, as Sneddon's crack faces do.
    Isotropic,
}

/// Degraded stress, tangent and driving energy for the chosen split (Eq. 28 for
/// `Spectral`; g C ε and ψ = ½ ε:C:ε for `Isotropic`). Without `tangent` the spectral
/// split leaves the tangent zero (residuals and driving forces need none).
pub fn split_stress(
    split: EnergySplit,
    lambda: f64,
    mu: f64,
    eps: &Vector3<f64>,
    g: f64,
    tangent: bool,
) -> DegradedStress {
    match split {
        EnergySplit::Spectral => degraded_stress_with(lambda, mu, eps, g, tangent),
        EnergySplit::Isotropic => {
            let c = lambda + 2.0 * mu;
            let d = Matrix3::new(c, lambda, 0.0, lambda, c, 0.0, 0.0, 0.0, mu);
            let s = d * eps;
            DegradedStress {
                stress: s * g,
                stress_zz: g * lambda * (eps[0] + eps[1]),
                tangent: d * g,
                psi_pos: 0.5 * eps.dot(&s),
            }
        }
    }
}

/// The part of the stress that g(d) multiplies, σ' = g σ_g + (σ' − g σ_g): σ⁺ and σ⁺_zz
/// for `Spectral`, C ε and λ tr ε for `Isotropic` (∂σ'/∂g, for the monolithic tangent).
pub fn degraded_part(split: EnergySplit, lambda: f64, mu: f64, eps: &Vector3<f64>) -> (Vector3<f64>, f64) {
    match split {
        EnergySplit::Spectral => {
            let sp = spectral_split_with(lambda, mu, eps, false);
            (sp.stress_pos, sp.stress_zz_pos)
        }
        EnergySplit::Isotropic => {
            let c = lambda + 2.0 * mu;
            let tr = eps[0] + eps[1];
            (
                Vector3::new(c * eps[0] + lambda * eps[1], lambda * eps[0] + c * eps[1], mu * eps[2]),
                lambda * tr,
            )
        }
    }
}

/// ∂σ'_zz/∂ε (Voigt) of [`split_stress`] at degradation `g`.
pub fn stress_zz_gradient(split: EnergySplit, lambda: f64, eps: &Vector3<f64>, g: f64) -> Vector3<f64> {
    let c = match split {
        EnergySplit::Spectral => {
            let tr = eps[0] + eps[1];
            g * heaviside(tr) + heaviside(-tr)
        }
        EnergySplit::Isotropic => g,
    };
    Vector3::new(lambda * c, lambda * c, 0.0)
}

/// Driving forces (the phase-field equation's H before taking the history maximum).
/// Eq. 40: 2ψ⁺/(Gc/l).
pub fn griffith_driving_force(psi_pos: f64, gc: f64, l: f64) -> f64 {
    2.0 * psi_pos * l / gc
}

/// Eq. 49: ζ⟨Σ_a (⟨σ_a⟩₊/σ_cr)² − 1⟩₊ over the three principal values (in-plane two from the
/// Voigt stress, plus σ_zz).
pub fn rankine_driving_force(stress: &Vector3<f64>, stress_zz: f64, sigma_cr: f64, zeta: f64) -> f64 {
    let ([s1, s2], _) = principal_2d(stress);
    let sum: f64 = [s1, s2, stress_zz].iter().map(|&s| (ramp(s) / sigma_cr).powi(2)).sum();
    zeta * ramp(sum - 1.0)
}

/// The tensile part Σ_a ⟨σ_a⟩₊ n_a⊗n_a of a symmetric 2x2 in stress-Voigt form (tensor
/// components xx, yy, xy): half the gradient of Σ_a ⟨σ_a⟩₊² with respect to the tensor.
pub fn tensile_part_2d(s: &Vector3<f64>) -> Vector3<f64> {
    let ([s1, s2], [c, si]) = principal_2d(s);
    let (p1, p2) = (ramp(s1), ramp(s2));
    // n1 = (c, si), n2 = (−si, c).
    Vector3::new(p1 * c * c + p2 * si * si, p1 * si * si + p2 * c * c, (p1 - p2) * c * si)
}

/// Principal values (descending) and the unit eigenvector of the first, of a symmetric 2x2 given
/// in stress-Voigt form; robust at repeated values (closed form, angle ½ atan2(s_xy, (s_xx − s_yy)/2),
/// which gives (1, 0) for an isotropic tensor).
pub fn principal_2d(s: &Vector3<f64>) -> ([f64; 2], [f64; 2]) {
    let m = 0.5 * (s[0] + s[1]);
    let a = 0.5 * (s[0] - s[1]);
    let r = a.hypot(s[2]);
    let theta = 0.5 * s[2].atan2(a);
    ([m + r, m - r], [theta.cos(), theta.sin()])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lame(e: f64, nu: f64) -> (f64, f64) {
        (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
    }

    fn stiffness(lambda: f64, mu: f64) -> Matrix3<f64> {
        let c = lambda + 2.0 * mu;
        Matrix3::new(c, lambda, 0.0, lambda, c, 0.0, 0.0, 0.0, mu)
    }

    /// Strain Voigt vector with principal values (e1, e2) and first principal direction at angle θ.
    fn rotated(e1: f64, e2: f64, theta: f64) -> Vector3<f64> {
        let (c, s) = (theta.cos(), theta.sin());
        Vector3::new(
            e1 * c * c + e2 * s * s,
            e1 * s * s + e2 * c * c,
            2.0 * (e1 - e2) * c * s,
        )
    }

    struct Lcg(u64);
    impl Lcg {
        /// Uniform in [−1, 1).
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        }
    }

    fn fd_step(eps: &Vector3<f64>) -> f64 {
        let n = eps.norm();
        if n > 0.0 {
            1e-7 * n
        } else {
            1e-10
        }
    }

    fn fd_jacobian(f: impl Fn(&Vector3<f64>) -> Vector3<f64>, eps: &Vector3<f64>) -> Matrix3<f64> {
        let h = fd_step(eps);
        let mut j = Matrix3::zeros();
        for k in 0..3 {
            let mut dv = Vector3::zeros();
            dv[k] = h;
            j.set_column(k, &((f(&(eps + dv)) - f(&(eps - dv))) / (2.0 * h)));
        }
        j
    }

    fn fd_gradient(f: impl Fn(&Vector3<f64>) -> f64, eps: &Vector3<f64>) -> Vector3<f64> {
        let h = fd_step(eps);
        let mut g = Vector3::zeros();
        for k in 0..3 {
            let mut dv = Vector3::zeros();
            dv[k] = h;
            g[k] = (f(&(eps + dv)) - f(&(eps - dv))) / (2.0 * h);
        }
        g
    }

    fn finite(sp: &SplitResponse) -> bool {
        [sp.psi_pos, sp.psi_neg, sp.stress_zz_pos, sp.stress_zz_neg]
            .iter()
            .all(|x| x.is_finite())
            && sp.stress_pos.iter().chain(sp.stress_neg.iter()).all(|x| x.is_finite())
            && sp
                .tangent_pos
                .iter()
                .chain(sp.tangent_neg.iter())
                .all(|x| x.is_finite())
    }

    /// Identities, tangents against central differences, and σ± = ∂ψ±/∂ε by central differences.
    fn check_state(lambda: f64, mu: f64, eps: &Vector3<f64>, label: &str) {
        let c = stiffness(lambda, mu);
        let cn = c.norm();
        let sp = spectral_split(lambda, mu, eps);
        assert!(finite(&sp), "{label}: non-finite {sp:?}");

        let ce = c * eps;
        let psi = 0.5 * eps.dot(&ce);
        let scale = cn * eps.norm();
        assert!(
            (sp.stress_pos + sp.stress_neg - ce).norm() <= 1e-13 * scale,
            "{label}: σ⁺ + σ⁻ ≠ Cε"
        );
        assert!(
            (sp.psi_pos + sp.psi_neg - psi).abs() <= 1e-13 * scale * eps.norm(),
            "{label}: ψ sum"
        );
        assert!(
            (sp.tangent_pos + sp.tangent_neg - c).norm() <= 1e-13 * cn,
            "{label}: D⁺ + D⁻ ≠ C"
        );
        assert!((sp.stress_zz_pos + sp.stress_zz_neg - lambda * (eps[0] + eps[1])).abs() <= 1e-13 * scale);
        assert!(sp.psi_pos >= 0.0 && sp.psi_neg >= 0.0, "{label}: negative energy");
        assert!(
            (sp.tangent_pos - sp.tangent_pos.transpose()).norm() <= 1e-13 * cn,
            "{label}: D⁺ asymmetric"
        );

        let dp = fd_jacobian(|e| spectral_split(lambda, mu, e).stress_pos, eps);
        let dn = fd_jacobian(|e| spectral_split(lambda, mu, e).stress_neg, eps);
        let errp = (dp - sp.tangent_pos).norm() / cn;
        let errn = (dn - sp.tangent_neg).norm() / cn;
        assert!(errp < 1e-6, "{label}: D⁺ vs FD {errp:e}\n{}\n{}", sp.tangent_pos, dp);
        assert!(errn < 1e-6, "{label}: D⁻ vs FD {errn:e}\n{}\n{}", sp.tangent_neg, dn);

        // At ε = 0 the stress is exactly zero and ψ is O(h²) on either side, so only ε ≠ 0 is checked.
        if scale > 0.0 {
            let gp = fd_gradient(|e| spectral_split(lambda, mu, e).psi_pos, eps);
            let gn = fd_gradient(|e| spectral_split(lambda, mu, e).psi_neg, eps);
            assert!((gp - sp.stress_pos).norm() / scale < 1e-6, "{label}: σ⁺ ≠ ∂ψ⁺/∂ε");
            assert!((gn - sp.stress_neg).norm() / scale < 1e-6, "{label}: σ⁻ ≠ ∂ψ⁻/∂ε");
        } else {
            assert_eq!(sp.stress_pos, Vector3::zeros(), "{label}");
        }
    }

    fn materials() -> [(f64, f64); 3] {
        [lame(307e6, 0.4), lame(307e6, 0.0), lame(1e9, 0.25)]
    }

    #[test]
    fn random_strains() {
        let mut rng = Lcg(0x5eed_1234);
        for (lambda, mu) in materials() {
            for k in 0..40 {
                let eps = Vector3::new(rng.next(), rng.next(), 2.0 * rng.next()) * 1e-3;
                check_state(lambda, mu, &eps, &format!("random {k} {eps:?}"));
            }
        }
    }

    #[test]
    fn special_states() {
        let t = 0.5235987755982988; // 30°
        let states = [
            ("uniaxial tension", Vector3::new(1e-3, 0.0, 0.0)),
            ("uniaxial compression", Vector3::new(0.0, -1e-3, 0.0)),
            ("uniaxial rotated", rotated(1e-3, 0.0, t)),
            ("pure shear γ", Vector3::new(0.0, 0.0, 2e-3)),
            ("pure shear axes", Vector3::new(1e-3, -1e-3, 0.0)),
            ("pure shear mixed", Vector3::new(6e-4, -6e-4, 1.6e-3)),
            ("isotropic tension", Vector3::new(1e-3, 1e-3, 0.0)),
            ("isotropic compression", Vector3::new(-1e-3, -1e-3, 0.0)),
            ("near-isotropic tension", Vector3::new(1e-3, 1e-3 * (1.0 + 1e-9), 0.0)),
            (
                "near-isotropic compression",
                Vector3::new(-1e-3, -1e-3 * (1.0 + 1e-9), 0.0),
            ),
            ("near-isotropic sheared", rotated(-2e-3, -2e-3 * (1.0 - 1e-9), t)),
            ("near-isotropic tiny shear", Vector3::new(1e-3, 1e-3, 1e-15)),
            // Eigenvalues 5·2⁻¹⁰ and exactly 0 (a 3-4-5 triangle).
            ("zero principal (exact)", Vector3::new(1.0, 4.0, 4.0) * 2f64.powi(-10)),
            ("zero principal (rotated)", rotated(2e-3, 0.0, t)),
            // Rounding puts m − r at −2e-19 and +2e-19 here: the snap to zero must apply.
            ("zero principal (rounded below)", rotated(2e-3, 0.0, 0.1)),
            ("zero principal (rounded above)", rotated(2e-3, 0.0, 1.543)),
            ("negative with zero principal", rotated(0.0, -2e-3, 1.1)),
            ("zero trace, rotated", rotated(1e-3, -1e-3, 0.3)),
            ("tiny pure shear", Vector3::new(3e-100, -3e-100, 1e-100)),
            ("zero strain", Vector3::zeros()),
        ];
        for (lambda, mu) in materials() {
            for (label, eps) in &states {
                check_state(lambda, mu, eps, label);
            }
        }
    }

    /// Repeated eigenvalues take the limit of the divided difference: D⁺ = C for isotropic tension,
    /// continuously on approach; D± = C/2 at zero strain.
    #[test]
    fn repeated_and_zero_limits() {
        let (lambda, mu) = lame(307e6, 0.4);
        let c = stiffness(lambda, mu);
        for rel in [0.0, 1e-15, 1e-12, 1e-9, 1e-6] {
            let sp = spectral_split(lambda, mu, &Vector3::new(1e-3, 1e-3 * (1.0 + rel), 1e-3 * rel));
            assert!((sp.tangent_pos - c).norm() <= 1e-14 * c.norm());
            assert!(sp.tangent_neg.norm() <= 1e-14 * c.norm());
            let sp = spectral_split(lambda, mu, &Vector3::new(-1e-3, -1e-3 * (1.0 + rel), -1e-3 * rel));
            assert!((sp.tangent_neg - c).norm() <= 1e-14 * c.norm());
            assert_eq!(sp.psi_pos, 0.0);
        }
        let sp = spectral_split(lambda, mu, &Vector3::zeros());
        assert!((sp.tangent_pos - c * 0.5).norm() <= 1e-14 * c.norm());
        assert!((sp.tangent_neg - c * 0.5).norm() <= 1e-14 * c.norm());
        assert_eq!(sp.stress_pos, Vector3::zeros());
        assert_eq!(sp.psi_pos + sp.psi_neg, 0.0);
    }

    /// Sect. 3.3: σh = 5, σv = 3 MPa compressive gives a tensile vertical ε0 and ψ⁺ = μ ε0_yy² ≈ 91 J/m³,
    /// so the Griffith force is non-zero although the stress C ε0 = σ0 is entirely compressive.
    #[test]
    fn poisson_effect_sect_3_3() {
        let (e, nu) = (307e6, 0.4);
        let (lambda, mu) = lame(e, nu);
        let eps0 = |sxx: f64, syy: f64| {
            let c = (1.0 + nu) / e;
            Vector3::new(
                c * ((1.0 - nu) * sxx - nu * syy),
                c * ((1.0 - nu) * syy - nu * sxx),
                0.0,
            )
        };
        let e0 = eps0(-5e6, -3e6);
        assert!(e0[1] > 0.0 && e0[0] + e0[1] < 0.0);
        let sp = spectral_split(lambda, mu, &e0);
        assert!((sp.psi_pos - mu * e0[1] * e0[1]).abs() <= 1e-12 * sp.psi_pos);
        assert!((sp.psi_pos - 91.2).abs() < 0.5, "ψ⁺ = {}", sp.psi_pos);
        let h = griffith_driving_force(sp.psi_pos, 1.0, 0.5e-3);
        assert!((h - 0.0912).abs() < 5e-4, "H = {h}");

        let sigma = stiffness(lambda, mu) * e0;
        assert!((sigma - Vector3::new(-5e6, -3e6, 0.0)).norm() < 1e-6);
        let szz = lambda * (e0[0] + e0[1]);
        assert!((szz - nu * (-8e6)).abs() < 1e-6);
        assert_eq!(rankine_driving_force(&sigma, szz, 0.5e6, 1.0), 0.0);

        let sp = spectral_split(lambda, mu, &eps0(-7e6, -5e6));
        assert_eq!(sp.psi_pos, 0.0);
        assert_eq!(griffith_driving_force(sp.psi_pos, 1.0, 0.5e-3), 0.0);
    }

    /// Fig. 2 / Eq. 45: a pre-compressed 1-D bar (ν = 0) stores no tensile energy until the applied
    /// strain overcomes ε0 = σ0/E, then ψ⁺ = ½E(ε + ε0)².
    #[test]
    fn precompressed_bar() {
        let e = 307e6;
        let (lambda, mu) = lame(e, 0.0);
        assert_eq!(lambda, 0.0);
        let eps0 = -5e6 / e;
        for k in 0..=60 {
            let eps = 3.0 * eps0.abs() * k as f64 / 60.0;
            let total = eps + eps0;
            let sp = spectral_split(lambda, mu, &Vector3::new(total, 0.0, 0.0));
            if total <= 0.0 {
                assert_eq!(sp.psi_pos, 0.0, "ε = {eps}");
                assert_eq!(sp.stress_pos, Vector3::zeros());
            } else {
                let want = 0.5 * e * total * total;
                assert!((sp.psi_pos - want).abs() <= 1e-12 * want, "ε = {eps}");
            }
            let g = 0.25;
            let ds = degraded_stress(lambda, mu, &Vector3::new(total, 0.0, 0.0), g);
            let want = if total > 0.0 { g * e * total } else { e * total };
            assert!((ds.stress[0] - want).abs() <= 1e-9 * e * eps0.abs());
        }
    }

    #[test]
    fn rankine_uniaxial() {
        let (scr, zeta) = (0.5e6, 1.0);
        for s in [0.1e6, 0.4e6, 0.5e6] {
            assert_eq!(rankine_driving_force(&Vector3::new(s, 0.0, 0.0), 0.0, scr, zeta), 0.0);
        }
        for s in [0.6e6, 1.0e6, 2.5e6] {
            let want = zeta * ((s / scr).powi(2) - 1.0);
            for th in [0.0, 0.4, 1.3] {
                let (c, sn) = (f64::cos(th), f64::sin(th));
                let v = Vector3::new(s * c * c, s * sn * sn, s * c * sn);
                let got = rankine_driving_force(&v, 0.0, scr, 2.0 * zeta);
                assert!((got - 2.0 * want).abs() <= 1e-12 * want, "{got} vs {}", 2.0 * want);
            }
            let got = rankine_driving_force(&Vector3::new(0.0, 0.0, 0.0), s, scr, zeta);
            assert!((got - want).abs() <= 1e-12 * want);
        }
        assert_eq!(
            rankine_driving_force(&Vector3::new(-5e6, -3e6, 0.0), -3.2e6, scr, zeta),
            0.0
        );
        let biaxial = rankine_driving_force(&Vector3::new(0.4e6, 0.4e6, 0.0), 0.0, scr, zeta);
        assert!((biaxial - (2.0 * 0.64 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn isotropic_split_degrades_everything() {
        let (l, m) = lame(2.0, 0.3);
        let eps = Vector3::new(1e-3, -2e-3, 5e-4);
        let iso = split_stress(EnergySplit::Isotropic, l, m, &eps, 0.25, true);
        let full = stiffness(l, m) * eps;
        assert!((iso.stress - full * 0.25).norm() < 1e-15);
        assert!((iso.psi_pos - 0.5 * eps.dot(&full)).abs() < 1e-18);
        let sp = split_stress(EnergySplit::Spectral, l, m, &eps, 1.0, true);
        assert!((sp.stress - full).norm() < 1e-14);
    }

    /// Without a tangent the spectral split gives the same stress, σ_zz and ψ⁺ to the bit
    /// (residual-only assemblies and driving forces rely on it), at mixed, tensile,
    /// compressive and repeated principal strains.
    #[test]
    fn the_split_without_tangent_is_the_same_stress() {
        let (l, m) = lame(307e6, 0.4);
        for eps in [
            Vector3::new(1e-3, -2e-3, 5e-4),
            Vector3::new(2e-3, 1e-3, -3e-4),
            Vector3::new(-2e-3, -1e-3, 3e-4),
            Vector3::new(1e-3, 1e-3, 0.0),
        ] {
            let full = split_stress(EnergySplit::Spectral, l, m, &eps, 0.3, true);
            let bare = split_stress(EnergySplit::Spectral, l, m, &eps, 0.3, false);
            assert_eq!(
                (bare.stress, bare.stress_zz, bare.psi_pos),
                (full.stress, full.stress_zz, full.psi_pos),
                "{eps:?}"
            );
            assert_eq!(bare.tangent, Matrix3::zeros());
            assert!(full.tangent.norm() > 0.0);
        }
    }

    #[test]
    fn degradation_function() {
        let k = 1e-6;
        assert_eq!(degradation(0.0, k), 1.0);
        assert_eq!(degradation(1.0, k), k);
        for d in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let h = 1e-6;
            let fd = (degradation(d + h, k) - degradation(d - h, k)) / (2.0 * h);
            assert!((fd - degradation_derivative(d, k)).abs() < 1e-8);
        }
    }

    #[test]
    fn degraded_stress_consistency() {
        let (lambda, mu) = lame(307e6, 0.4);
        let c = stiffness(lambda, mu);
        let mut rng = Lcg(42);
        for _ in 0..20 {
            let eps = Vector3::new(rng.next(), rng.next(), 2.0 * rng.next()) * 1e-3;
            let undamaged = degraded_stress(lambda, mu, &eps, 1.0);
            assert!((undamaged.stress - c * eps).norm() <= 1e-13 * c.norm() * eps.norm());
            assert!((undamaged.tangent - c).norm() <= 1e-13 * c.norm());
            let g = degradation(0.7, 1e-6);
            let ds = degraded_stress(lambda, mu, &eps, g);
            let fd = fd_jacobian(|e| degraded_stress(lambda, mu, e, g).stress, &eps);
            assert!((fd - ds.tangent).norm() < 1e-6 * c.norm());
            let sp = spectral_split(lambda, mu, &eps);
            assert_eq!(ds.psi_pos, sp.psi_pos);
            assert!((ds.stress_zz - (g * sp.stress_zz_pos + sp.stress_zz_neg)).abs() < 1e-6);
        }
    }

    #[test]
    fn principal_values_and_vector() {
        let mut rng = Lcg(7);
        for _ in 0..30 {
            let s = Vector3::new(rng.next(), rng.next(), rng.next()) * 1e6;
            let ([s1, s2], [nx, ny]) = principal_2d(&s);
            assert!(s1 >= s2);
            assert!((nx * nx + ny * ny - 1.0).abs() < 1e-15);
            // S n = s1 n.
            let (sn_x, sn_y) = (s[0] * nx + s[2] * ny, s[2] * nx + s[1] * ny);
            assert!((sn_x - s1 * nx).hypot(sn_y - s1 * ny) < 1e-9 * 1e6);
            assert!((s1 + s2 - s[0] - s[1]).abs() < 1e-9);
        }
        let (v, n) = principal_2d(&Vector3::new(-3.0, -3.0, 0.0));
        assert_eq!(v, [-3.0, -3.0]);
        assert_eq!(n, [1.0, 0.0]);
        let (v, n) = principal_2d(&Vector3::new(-3.0, -3.0, 1e-12));
        assert!((v[0] - v[1] - 2e-12).abs() < 1e-15);
        assert!((n[0] - n[1]).abs() < 1e-12 && (n[0] * n[0] + n[1] * n[1] - 1.0).abs() < 1e-15);
        let (_, n) = principal_2d(&Vector3::new(1.0, 2.0, 0.0));
        assert!(n[0].abs() < 1e-15 && (n[1].abs() - 1.0).abs() < 1e-15);
    }
}
