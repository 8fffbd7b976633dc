//! Hydraulic laws as pure functions: porosity from the volumetric strain, Kozeny–Carman
//! matrix permeability (Eq. 56), the cubic-law fracture permeability (Eq. 57), the
//! matrix–fracture transition function Z(d) (Eq. 55) and the blend it drives (Eq. 54).
//! Each returns the value and its derivative, for the consistent tangent of the flow
//! equation. Retention and relative permeabilities of the two-phase model are in
//! [`super::retention`] and [`super::relperm`].

use super::elasticity::Sym2;

/// Porosity bounds: φ = φ0 + ε_v is clamped into [PHI_MIN, PHI_MAX] (MODEL.md choice).
pub const PHI_MIN: f64 = 1e-4;
pub const PHI_MAX: f64 = 0.99;

/// φ = φ0 + ε_v with the real (not modified) strain, for incompressible grains, and
/// dφ/dε_v (zero where clamped).
pub fn porosity(phi0: f64, eps_v: f64) -> (f64, f64) {
    let phi = phi0 + eps_v;
    if phi < PHI_MIN {
        (PHI_MIN, 0.0)
    } else if phi > PHI_MAX {
        (PHI_MAX, 0.0)
    } else {
        (phi, 1.0)
    }
}

/// Eq. 56: k = k0 (1 − φ0)²/φ0³ · φ³/(1 − φ)², and dk/dφ.
pub fn kozeny_carman(k0: f64, phi0: f64, phi: f64) -> (f64, f64) {
    let c = k0 * (1.0 - phi0).powi(2) / phi0.powi(3);
    let k = c * phi.powi(3) / (1.0 - phi).powi(2);
    let dk = c * (3.0 * phi * phi * (1.0 - phi) + 2.0 * phi.powi(3)) / (1.0 - phi).powi(3);
    (k, dk)
}

/// Eq. 55: Z(d) = ½ {tanh[θ_t (d − d_cr)] − tanh(−d_cr θ_t)}, so Z(0) = 0.
pub fn transition(d: f64, theta_t: f64, d_cr: f64) -> f64 {
    0.5 * ((theta_t * (d - d_cr)).tanh() - (-d_cr * theta_t).tanh())
}

/// Eq. 54: the transition value P = Z P_f + (1 − Z) P_p of a hydraulic property between
/// its fracture value P_f and its matrix value P_p, for Z = Z(d) of [`transition`].
pub fn blend(z: f64, fracture: f64, matrix: f64) -> f64 {
    z * fracture + (1.0 - z) * matrix
}

/// Cubic-law fracture permeability (Eq. 57) k_f = (w² + w_r²)/12 (I − n⊗n) with the
/// aperture w = h_e ⟨n·ε·n⟩₊ (the bracket is a MODEL.md choice) and a residual hydraulic
/// aperture w_r of a shut crack (0 in the paper), in stress-Voigt order (xx, yy, xy), and
/// its derivative with respect to the strain in Voigt form (engineering shear):
/// dk[i][j] = ∂k_i/∂ε_j.
pub struct CubicLaw {
    pub k: [f64; 3],
    pub dk: [[f64; 3]; 3],
    /// ∂k_i/∂n_m at fixed strain (the monolithic tangent's path through the crack normal).
    pub dk_dn: [[f64; 2]; 3],
}

pub fn cubic_law(h_e: f64, n: [f64; 2], eps: &Sym2, w_r: f64) -> CubicLaw {
    let opening = n[0] * n[0] * eps.xx + n[1] * n[1] * eps.yy + 2.0 * n[0] * n[1] * eps.xy;
    let p = [1.0 - n[0] * n[0], 1.0 - n[1] * n[1], -n[0] * n[1]];
    let kr = w_r * w_r / 12.0;
    // ∂p_i/∂n_m and ∂(n·ε·n)/∂n_m.
    let dp = [[-2.0 * n[0], 0.0], [0.0, -2.0 * n[1]], [-n[1], -n[0]]];
    let dopen = [
        2.0 * (n[0] * eps.xx + n[1] * eps.xy),
        2.0 * (n[1] * eps.yy + n[0] * eps.xy),
    ];
    if opening <= 0.0 {
        return CubicLaw {
            k: [kr * p[0], kr * p[1], kr * p[2]],
            dk: [[0.0; 3]; 3],
            dk_dn: dp.map(|row| row.map(|v| kr * v)),
        };
    }
    let w = h_e * opening;
    // dw/dε in Voigt form: ε_xy enters n·ε·n as 2 n_x n_y ε_xy = n_x n_y γ.
    let dw = [h_e * n[0] * n[0], h_e * n[1] * n[1], h_e * n[0] * n[1]];
    let mut dk = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            dk[i][j] = w / 6.0 * dw[j] * p[i];
        }
    }
    let c = w * w / 12.0 + kr;
    CubicLaw {
        k: [0, 1, 2].map(|i| c * p[i]),
        dk,
        dk_dn: [0, 1, 2].map(|i| [0, 1].map(|m| w / 6.0 * h_e * dopen[m] * p[i] + c * dp[i][m])),
    }
}

/// ∂n_i/∂(∇d)_j of [`crack_normal`] where it follows ∇d, (I − n⊗n)/|∇d|; `None` where
/// the normal comes from the strain (it does not depend on d there).
pub fn crack_normal_jacobian(grad_d: [f64; 2], h_e: f64) -> Option<[[f64; 2]; 2]> {
    let g = grad_d[0].hypot(grad_d[1]);
    if g * h_e < 1e-6 {
        return None;
    }
    let n = [grad_d[0] / g, grad_d[1] / g];
    Some([0, 1].map(|i| [0, 1].map(|j| (f64::from(u8::from(i == j)) - n[i] * n[j]) / g)))
}

/// dZ/dd of [`transition`]: ½ θ_t (1 − tanh²[θ_t (d − d_cr)]).
pub fn transition_derivative(d: f64, theta_t: f64, d_cr: f64) -> f64 {
    let t = (theta_t * (d - d_cr)).tanh();
    0.5 * theta_t * (1.0 - t * t)
}

/// Crack normal: ∇d/|∇d|, or, where the phase field is flat (|∇d| h_e < 1e-6), the
/// direction of the largest principal strain (MODEL.md choice).
pub fn crack_normal(grad_d: [f64; 2], h_e: f64, eps: &Sym2) -> [f64; 2] {
    let g = grad_d[0].hypot(grad_d[1]);
    if g * h_e >= 1e-6 {
        return [grad_d[0] / g, grad_d[1] / g];
    }
    let theta = 0.5 * (2.0 * eps.xy).atan2(eps.xx - eps.yy);
    [theta.cos(), theta.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kozeny_carman_is_k0_at_phi0_and_its_derivative_is_exact() {
        let (k0, phi0) = (3.4e-21, 0.044);
        assert!((kozeny_carman(k0, phi0, phi0).0 / k0 - 1.0).abs() < 1e-14);
        for phi in [0.01, 0.044, 0.3, 0.9] {
            let h = 1e-7;
            let fd = (kozeny_carman(k0, phi0, phi + h).0 - kozeny_carman(k0, phi0, phi - h).0) / (2.0 * h);
            let dk = kozeny_carman(k0, phi0, phi).1;
            assert!((fd - dk).abs() < 1e-6 * dk.abs(), "phi {phi}: {fd} vs {dk}");
        }
        // More open pores conduct more.
        assert!(kozeny_carman(k0, phi0, 0.05).0 > k0);
    }

    #[test]
    fn porosity_follows_volumetric_strain_and_is_clamped() {
        assert_eq!(porosity(0.044, 0.01), (0.054, 1.0));
        assert_eq!(porosity(0.044, -0.1), (PHI_MIN, 0.0));
        assert_eq!(porosity(0.044, 2.0), (PHI_MAX, 0.0));
    }

    #[test]
    fn derivatives_of_the_transition_the_cubic_law_and_the_crack_normal_match_finite_differences() {
        for d in [0.3, 0.85, 0.9, 0.97] {
            let h = 1e-7;
            let fd = (transition(d + h, 50.0, 0.9) - transition(d - h, 50.0, 0.9)) / (2.0 * h);
            let exact = transition_derivative(d, 50.0, 0.9);
            assert!((fd - exact).abs() <= 1e-6 * exact.max(1e-12), "d {d}: {fd} vs {exact}");
        }
        let normal = |t: f64| [t.cos(), t.sin()];
        for (eps, wr) in [
            (Sym2::new(3e-3, 5e-3, 1e-3), 1e-6),
            (Sym2::new(-3e-3, -5e-3, 1e-4), 1e-6),
        ] {
            let n = normal(0.7);
            let c = cubic_law(1e-3, n, &eps, wr);
            for m in 0..2 {
                let h = 1e-7;
                let (mut a, mut b) = (n, n);
                a[m] += h;
                b[m] -= h;
                let (kp, km) = (cubic_law(1e-3, a, &eps, wr).k, cubic_law(1e-3, b, &eps, wr).k);
                for i in 0..3 {
                    let fd = (kp[i] - km[i]) / (2.0 * h);
                    let scale = c.dk_dn.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
                    assert!(
                        (fd - c.dk_dn[i][m]).abs() <= 1e-6 * scale,
                        "{i},{m}: {fd} vs {}",
                        c.dk_dn[i][m]
                    );
                }
            }
        }
        let (grad, he) = ([300.0, -700.0], 1e-3);
        let jac = crack_normal_jacobian(grad, he).unwrap();
        let flat = Sym2::new(0.0, 0.0, 0.0);
        for j in 0..2 {
            let h = 1e-4;
            let (mut a, mut b) = (grad, grad);
            a[j] += h;
            b[j] -= h;
            let (np, nm) = (crack_normal(a, he, &flat), crack_normal(b, he, &flat));
            for i in 0..2 {
                let fd = (np[i] - nm[i]) / (2.0 * h);
                assert!((fd - jac[i][j]).abs() <= 1e-6 / 700.0, "{i},{j}: {fd} vs {}", jac[i][j]);
            }
        }
        assert!(crack_normal_jacobian([1e-4, 0.0], he).is_none());
    }

    #[test]
    fn transition_is_zero_intact_and_near_one_broken() {
        assert!(transition(0.0, 50.0, 0.9).abs() < 1e-15);
        assert!(transition(0.5, 50.0, 0.9) < 1e-8);
        assert!((transition(0.9, 50.0, 0.9) - 0.5).abs() < 1e-15);
        assert!(transition(1.0, 50.0, 0.9) > 0.99);
    }

    #[test]
    fn transition_matches_hand_computed_values() {
        // θ_t = 50, d_cr = 0.9, so tanh(−d_cr θ_t) = −tanh 45 = −1 in double precision.
        // Z(0) = ½(tanh(−45) + tanh 45) = 0 exactly (tanh is odd).
        assert_eq!(transition(0.0, 50.0, 0.9), 0.0);
        // Z(d_cr) = ½(tanh 0 + tanh 45) = ½.
        assert_eq!(transition(0.9, 50.0, 0.9), 0.5);
        // Z(1) = ½(tanh 5 + tanh 45) = ½(0.99990920426259513 + 1) = 0.99995460213129757.
        assert!((transition(1.0, 50.0, 0.9) - 0.999_954_602_131_297_6).abs() < 1e-15);
        // Z(0.85) = ½(tanh(−2.5) + 1) = ½(1 − 0.98661429815143028) = 0.0066928509242848554.
        assert!((transition(0.85, 50.0, 0.9) / 0.006_692_850_924_284_855_4 - 1.0).abs() < 1e-12);
        // Eq. 54 at Z = 0.25 between 10 (fracture) and 2 (matrix): 2.5 + 1.5 = 4.
        assert_eq!(blend(0.25, 10.0, 2.0), 4.0);
    }

    #[test]
    fn cubic_law_of_an_opening_horizontal_crack() {
        // Normal along y: flow along x only, k_xx = w²/12 with w = h ε_yy.
        let eps = Sym2::new(1e-4, 2e-2, 0.0);
        let c = cubic_law(0.25e-3, [0.0, 1.0], &eps, 0.0);
        let w = 0.25e-3 * 2e-2;
        assert!((c.k[0] - w * w / 12.0).abs() < 1e-24 && c.k[1].abs() < 1e-30 && c.k[2].abs() < 1e-30);
        // Closed (compressive normal strain): no fracture flow.
        let closed = Sym2::new(0.0, -1e-3, 0.0);
        assert_eq!(cubic_law(0.25e-3, [0.0, 1.0], &closed, 0.0).k, [0.0; 3]);
        // A residual aperture: the shut crack conducts w_r²/12 along itself, the open one
        // (w² + w_r²)/12.
        let wr = 1e-6;
        let shut = cubic_law(0.25e-3, [0.0, 1.0], &closed, wr).k;
        assert!((shut[0] - wr * wr / 12.0).abs() < 1e-15 * shut[0] && shut[1].abs() < 1e-30);
        let open = cubic_law(0.25e-3, [0.0, 1.0], &eps, wr).k;
        assert!((open[0] - (w * w + wr * wr) / 12.0).abs() < 1e-12 * open[0]);
        // Derivative against central differences, for an inclined normal.
        let n = [0.6, 0.8];
        let eps = Sym2::new(3e-3, 5e-3, 1e-3);
        let c = cubic_law(1e-3, n, &eps, 1e-6);
        let v = [eps.xx, eps.yy, 2.0 * eps.xy];
        for j in 0..3 {
            let (mut a, mut b) = (v, v);
            a[j] += 1e-8;
            b[j] -= 1e-8;
            let kp = cubic_law(1e-3, n, &Sym2::new(a[0], a[1], 0.5 * a[2]), 1e-6).k;
            let km = cubic_law(1e-3, n, &Sym2::new(b[0], b[1], 0.5 * b[2]), 1e-6).k;
            for i in 0..3 {
                let fd = (kp[i] - km[i]) / 2e-8;
                assert!(
                    (fd - c.dk[i][j]).abs() < 1e-6 * c.dk[i][j].abs().max(1e-20),
                    "{i},{j}: {fd} vs {}",
                    c.dk[i][j]
                );
            }
        }
    }

    #[test]
    fn crack_normal_falls_back_to_the_largest_principal_strain() {
        assert_eq!(crack_normal([0.0, 2.0], 1e-3, &Sym2::default()), [0.0, 1.0]);
        let n = crack_normal([0.0, 0.0], 1e-3, &Sym2::new(0.0, 1e-3, 0.0));
        assert!(n[0].abs() < 1e-12 && (n[1].abs() - 1.0).abs() < 1e-12);
    }
}
