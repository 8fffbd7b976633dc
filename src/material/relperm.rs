//! Relative permeabilities of the two-phase model as functions of the effective
//! saturation (S_e = S_w, no residual): in the matrix the Mualem–van Genuchten water law
//! (Eq. 59) and, for gas, the power law with a floor (Eq. 61, the default) or the Mualem
//! law (Eq. 60); in the fracture the Fourar–Lenormand laws for water and gas (Eqs. 62–63).
//! Each returns k_r and dk_r/dS_w. The saturation is clamped into [0, 1] (with a zero
//! derivative outside), and the ends of the interval return finite values and slopes, so
//! the Newton tangent never holds NaN or infinity.

/// Exponent n_r of the matrix gas power law, Eq. 61 (3 in the paper).
pub const GAS_POWER_EXPONENT: f64 = 3.0;
/// The floor added to Eq. 61 so that a saturated matrix keeps a little gas permeability
/// (10⁻⁴ in the paper).
pub const GAS_POWER_FLOOR: f64 = 1e-4;
/// Width δ of the interval [1 − δ, 1] of S_e in which the water Mualem law (Eq. 59) is
/// replaced by a quadratic, see [`mualem_water`]. A numerical device, not a model choice.
pub const MUALEM_CAP_WIDTH: f64 = 1e-6;

/// A relative permeability and its derivative with respect to the water saturation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelPerm {
    pub kr: f64,
    pub dkr_ds: f64,
}

/// The matrix gas law **[choice]**.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MatrixGasRelPerm {
    /// Eq. 61 plus a floor: (1 − S_e)^exponent + floor (MODEL.md default: 3, 10⁻⁴).
    PowerLaw { exponent: f64, floor: f64 },
    /// Eq. 60, with the van Genuchten m of the retention curve.
    Mualem,
}

impl Default for MatrixGasRelPerm {
    fn default() -> Self {
        MatrixGasRelPerm::PowerLaw {
            exponent: GAS_POWER_EXPONENT,
            floor: GAS_POWER_FLOOR,
        }
    }
}

/// Powers of S_e shared by the Mualem laws, accurate at both ends of (0, 1):
/// a = S_e^(1/m), b = 1 − a and ln b.
struct MualemTerms {
    a: f64,
    b: f64,
    ln_b: f64,
}

fn mualem_terms(s_e: f64, m: f64) -> MualemTerms {
    let t = s_e.ln() / m;
    let a = t.exp();
    // 1 − a from expm1 keeps its digits as S_e → 1; ln(1 − a) from ln_1p keeps them as
    // S_e → 0.
    let b = -t.exp_m1();
    let ln_b = if a < 0.5 { (-a).ln_1p() } else { b.ln() };
    MualemTerms { a, b, ln_b }
}

/// Eq. 59 on the open interval, where it is smooth:
/// k = √S [1 − (1 − S^(1/m))^m]² and
/// dk/dS = f²/(2√S) + 2√S f (1 − S^(1/m))^(m−1) S^(1/m − 1), f = 1 − (1 − S^(1/m))^m.
fn mualem_water_open(s_e: f64, m: f64) -> RelPerm {
    let MualemTerms { a, ln_b, .. } = mualem_terms(s_e, m);
    let f = -(m * ln_b).exp_m1();
    let sq = s_e.sqrt();
    RelPerm {
        kr: sq * f * f,
        dkr_ds: f * f / (2.0 * sq) + 2.0 * sq * f * ((m - 1.0) * ln_b).exp() * a / s_e,
    }
}

/// Matrix water relative permeability, Mualem–van Genuchten (Eq. 59), 0 < m < 1.
///
/// Eq. 59 has k_rw(0) = 0, k_rw(1) = 1 and, because (1 − S^(1/m))^(m−1) diverges, an
/// infinite slope at S_e = 1 (near 1, dk/dS grows like (1 − S_e)^(m−1)). Composed with
/// the retention curve the slope in p_c diverges too, like (p_c/P_e)^(n−2) for n < 2, so
/// the law cannot be used as it stands next to full saturation, where the matrix sits.
/// Returned here:
/// - S_e ≤ 0: k = 0, dk/dS = 0. The exact slope tends to 0 there (k ≈ m² S_e^(2/m + 1/2)),
///   so this is the limit, not a cut.
/// - 0 < S_e < 1 − δ (δ = [`MUALEM_CAP_WIDTH`]): Eq. 59 and its exact derivative.
/// - 1 − δ ≤ S_e ≤ 1: the quadratic q(u) = 1 − A u + B u², u = 1 − S_e, that matches the
///   value and the slope of Eq. 59 at S_e = 1 − δ and gives q = 1 at S_e = 1. Eq. 59 is
///   convex there, so B > 0 and the slope A − 2 B u stays positive, rising to
///   A = 2 (1 − k_δ)/δ − k'_δ at S_e = 1 (about 8.9e3 for m = 0.45). The law is C¹ and
///   monotonic, k_rw(1) = 1 exactly, and it departs from Eq. 59 only on [1 − δ, 1], by
///   less than 1 − k_δ ≈ 6e-3.
/// - S_e > 1: k = 1, dk/dS = 0.
///
/// Through the retention curve, dk_rw/dp_c = A · dS_w/dp_c → 0 as p_c → 0⁺, matching the
/// saturated branch.
pub fn mualem_water(s_e: f64, m: f64) -> RelPerm {
    if s_e <= 0.0 {
        return RelPerm { kr: 0.0, dkr_ds: 0.0 };
    }
    if s_e > 1.0 {
        return RelPerm { kr: 1.0, dkr_ds: 0.0 };
    }
    let delta = MUALEM_CAP_WIDTH;
    if s_e < 1.0 - delta {
        return mualem_water_open(s_e, m);
    }
    let at = mualem_water_open(1.0 - delta, m);
    let b = (1.0 - at.kr - at.dkr_ds * delta) / (delta * delta);
    let a = 2.0 * (1.0 - at.kr) / delta - at.dkr_ds;
    let u = 1.0 - s_e;
    RelPerm {
        kr: 1.0 - a * u + b * u * u,
        dkr_ds: a - 2.0 * b * u,
    }
}

/// Matrix gas relative permeability, Mualem–van Genuchten (Eq. 60), 0 < m < 1:
/// k = √(1 − S) (1 − S^(1/m))^(2m) and
/// dk/dS = −(1 − S^(1/m))^(2m)/(2√(1 − S)) − 2√(1 − S) (1 − S^(1/m))^(2m−1) S^(1/m − 1).
///
/// Near S_e = 1, 1 − S^(1/m) ≈ (1 − S_e)/m and both slope terms shrink like
/// (1 − S_e)^(2m − 1/2), so the slope tends to 0 for m > 1/4 (m = 0.45 here) and only its
/// evaluation at S_e = 1 itself is 0/0. Returned: S_e ≥ 1: k = 0, dk/dS = 0 (the limit);
/// S_e ≤ 0: k = 1 and, at S_e = 0, the one-sided slope −½ (the S^(1/m − 1) term vanishes);
/// below 0, slope 0.
pub fn mualem_gas(s_e: f64, m: f64) -> RelPerm {
    if s_e >= 1.0 {
        return RelPerm { kr: 0.0, dkr_ds: 0.0 };
    }
    if s_e < 0.0 {
        return RelPerm { kr: 1.0, dkr_ds: 0.0 };
    }
    let MualemTerms { b, ln_b, .. } = mualem_terms(s_e, m);
    let sq = (1.0 - s_e).sqrt();
    let b2m = (2.0 * m * ln_b).exp();
    // S^(1/m − 1) through the logarithm, so that S_e = 0 gives 0 rather than 0/0.
    let s_pow = ((1.0 / m - 1.0) * s_e.ln()).exp();
    RelPerm {
        kr: sq * b2m,
        dkr_ds: -b2m / (2.0 * sq) - 2.0 * sq * b2m / b * s_pow,
    }
}

/// Matrix gas relative permeability, power law (Eq. 61) with a floor:
/// k = (1 − S_e)^n_r + floor, dk/dS = −n_r (1 − S_e)^(n_r − 1), S_e clamped into [0, 1].
/// At S_e = 1 the floor remains (k = floor, slope 0 for n_r > 1); at S_e = 0,
/// k = 1 + floor and the slope is −n_r.
pub fn power_law_gas(s_e: f64, exponent: f64, floor: f64) -> RelPerm {
    let inside = (0.0..=1.0).contains(&s_e);
    let s_g = 1.0 - s_e.clamp(0.0, 1.0);
    RelPerm {
        kr: s_g.powf(exponent) + floor,
        dkr_ds: if inside {
            -exponent * s_g.powf(exponent - 1.0)
        } else {
            0.0
        },
    }
}

/// The matrix gas relative permeability by the selected law; `m` is the van Genuchten
/// parameter, used by [`MatrixGasRelPerm::Mualem`] only.
pub fn matrix_gas(law: MatrixGasRelPerm, s_e: f64, m: f64) -> RelPerm {
    match law {
        MatrixGasRelPerm::PowerLaw { exponent, floor } => power_law_gas(s_e, exponent, floor),
        MatrixGasRelPerm::Mualem => mualem_gas(s_e, m),
    }
}

/// Fracture water relative permeability, Fourar–Lenormand (Eq. 62):
/// k = ½ S_w² (3 − S_w), dk/dS_w = (3/2) S_w (2 − S_w); a polynomial, with k(0) = 0 and
/// k(1) = 1 and slopes 0 and 3/2 there. S_w is clamped into [0, 1].
pub fn fourar_lenormand_water(s_w: f64) -> RelPerm {
    if !(0.0..=1.0).contains(&s_w) {
        let s = s_w.clamp(0.0, 1.0);
        return RelPerm {
            kr: 0.5 * s * s * (3.0 - s),
            dkr_ds: 0.0,
        };
    }
    RelPerm {
        kr: 0.5 * s_w * s_w * (3.0 - s_w),
        dkr_ds: 1.5 * s_w * (2.0 - s_w),
    }
}

/// Fracture gas relative permeability, Fourar–Lenormand (Eq. 63), with S_g = 1 − S_w and
/// the viscosity ratio r = μ_g/μ_w: k = S_g³ + (3/2) r S_g (1 − S_g²), and its derivative
/// with respect to S_w, dk/dS_w = −[3 S_g² + (3/2) r (1 − 3 S_g²)]. S_w is clamped into
/// [0, 1]; k(S_w = 1) = 0, k(S_w = 0) = 1.
///
/// With Eq. 62, k_rw + k_rg = 1 − (3/2)(1 − r) S_g (1 − S_g²): exactly 1 for equal
/// viscosities and at most 1 whenever the gas is the less viscous fluid (r ≤ 1).
pub fn fourar_lenormand_gas(s_w: f64, mu_g: f64, mu_w: f64) -> RelPerm {
    let r = mu_g / mu_w;
    let s_g = 1.0 - s_w.clamp(0.0, 1.0);
    let kr = s_g.powi(3) + 1.5 * r * s_g * (1.0 - s_g * s_g);
    if !(0.0..=1.0).contains(&s_w) {
        return RelPerm { kr, dkr_ds: 0.0 };
    }
    RelPerm {
        kr,
        dkr_ds: -(3.0 * s_g * s_g + 1.5 * r * (1.0 - 3.0 * s_g * s_g)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::retention::VG_M;

    /// Helium and water viscosities of MODEL.md, Pa s.
    const MU_G: f64 = 1.96e-5;
    const MU_W: f64 = 1.0e-3;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Central differences of `law` against its derivative at each S, with a step that
    /// stays inside [0, 1].
    fn check_derivative(name: &str, law: impl Fn(f64) -> RelPerm, points: &[f64]) {
        for &s in points {
            let h = 1e-4 * s.min(1.0 - s).min(1e-2);
            let fd = (law(s + h).kr - law(s - h).kr) / (2.0 * h);
            let dk = law(s).dkr_ds;
            // Rounding of the two values of k, divided by the step.
            let tol = 1e-6 * dk.abs() + 1e-15 * law(s).kr.abs() / h;
            assert!((fd - dk).abs() < tol, "{name} at S = {s}: {fd} vs {dk}");
        }
    }

    const POINTS: [f64; 13] = [
        1e-6,
        1e-3,
        0.05,
        0.1,
        0.3,
        0.5,
        0.8,
        0.9,
        0.99,
        0.999,
        1.0 - 1e-5,
        1.0 - 3e-6,
        1.0 - 5e-7,
    ];

    #[test]
    fn mualem_laws_match_hand_computed_values() {
        // m = 0.45; python3 (mpmath, 40 digits), derivatives by mpmath.diff.
        // Eq. 59 at S = 0.5: 0.5^(1/0.45) = 0.21431..., (1 − 0.21431)^0.45 = 0.89715...,
        // √0.5 (1 − 0.89715)² = 0.0074805405...
        let k = mualem_water(0.5, VG_M);
        assert!(rel(k.kr, 0.007_480_540_508_121_194) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, 0.078_671_617_755_333) < 1e-12, "{k:?}");
        // S = 0.9: 0.9^(1/0.45) = 0.79126..., 0.20874^0.45 = 0.49411...,
        // √0.9 (0.50589)² = 0.24278797...
        let k = mualem_water(0.9, VG_M);
        assert!(rel(k.kr, 0.242_787_967_068_481_14) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, 2.132_396_953_449_066) < 1e-12, "{k:?}");
        // S = 0.1: 0.1^(1/0.45) = 0.0059948..., f = 1 − 0.9940052^0.45 = 0.0027021...,
        // √0.1 · f² = 2.3089567e-6.
        let k = mualem_water(0.1, VG_M);
        assert!(rel(k.kr, 2.308_956_700_877_001e-6) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, 1.143_350_322_594_991_6e-4) < 1e-12, "{k:?}");
        // Eq. 60 at S = 0.5: √0.5 · 0.78566^0.9 = 0.56912886...; at S = 0.8:
        // √0.2 · (1 − 0.8^(1/0.45))^0.9 = 0.19205962 (the paper's "about 0.2" at 0.8).
        let k = mualem_gas(0.5, VG_M);
        assert!(rel(k.kr, 0.569_128_861_366_873_9) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, -1.190_089_940_385_264) < 1e-12, "{k:?}");
        let k = mualem_gas(0.8, VG_M);
        assert!(rel(k.kr, 0.192_059_615_831_048_1) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, -1.228_122_125_651_399_2) < 1e-12, "{k:?}");
        let k = mualem_gas(0.99, VG_M);
        assert!(rel(k.kr, 0.003_233_810_547_531_725) < 1e-12, "{k:?}");
        assert!(rel(k.dkr_ds, -0.450_946_611_907_441_1) < 1e-12, "{k:?}");
    }

    #[test]
    fn power_law_and_fourar_lenormand_match_hand_computed_values() {
        let law = MatrixGasRelPerm::default();
        // Eq. 61 + floor: S = 0.5: 0.5³ + 1e-4 = 0.1251, slope −3 · 0.25 = −0.75;
        // S = 0.8: 0.2³ + 1e-4 = 0.0081, slope −3 · 0.04 = −0.12.
        let k = matrix_gas(law, 0.5, VG_M);
        assert!(rel(k.kr, 0.1251) < 1e-12 && rel(k.dkr_ds, -0.75) < 1e-12, "{k:?}");
        let k = matrix_gas(law, 0.8, VG_M);
        assert!(rel(k.kr, 0.0081) < 1e-12 && rel(k.dkr_ds, -0.12) < 1e-12, "{k:?}");
        assert_eq!(matrix_gas(MatrixGasRelPerm::Mualem, 0.8, VG_M), mualem_gas(0.8, VG_M));
        // Eq. 62: S = 0.5: ½ · 0.25 · 2.5 = 0.3125, slope 1.5 · 0.5 · 1.5 = 1.125;
        // S = 0.2: ½ · 0.04 · 2.8 = 0.056, slope 1.5 · 0.2 · 1.8 = 0.54.
        let k = fourar_lenormand_water(0.5);
        assert!(rel(k.kr, 0.3125) < 1e-12 && rel(k.dkr_ds, 1.125) < 1e-12, "{k:?}");
        let k = fourar_lenormand_water(0.2);
        assert!(rel(k.kr, 0.056) < 1e-12 && rel(k.dkr_ds, 0.54) < 1e-12, "{k:?}");
        // Eq. 63, r = 1.96e-5/1e-3 = 0.0196: S_w = 0.5 (S_g = 0.5):
        // 0.125 + 1.5 · 0.0196 · 0.5 · 0.75 = 0.136025,
        // slope −(3 · 0.25 + 1.5 · 0.0196 · (1 − 0.75)) = −0.75735;
        // S_w = 0.2 (S_g = 0.8): 0.512 + 0.0294 · 0.8 · 0.36 = 0.5204672,
        // slope −(1.92 + 0.0294 · (1 − 1.92)) = −1.892952.
        let k = fourar_lenormand_gas(0.5, MU_G, MU_W);
        assert!(rel(k.kr, 0.136025) < 1e-12 && rel(k.dkr_ds, -0.75735) < 1e-12, "{k:?}");
        let k = fourar_lenormand_gas(0.2, MU_G, MU_W);
        assert!(
            rel(k.kr, 0.520_467_2) < 1e-12 && rel(k.dkr_ds, -1.892_952) < 1e-12,
            "{k:?}"
        );
    }

    #[test]
    fn derivatives_match_central_differences() {
        check_derivative("Mualem water", |s| mualem_water(s, VG_M), &POINTS);
        check_derivative("Mualem gas", |s| mualem_gas(s, VG_M), &POINTS);
        // The floor is an additive constant: without it the differences of k keep their
        // digits near S = 1, where the slope is of order (1 − S)².
        check_derivative("power law", |s| power_law_gas(s, 3.0, 0.0), &POINTS);
        for s in POINTS {
            assert_eq!(power_law_gas(s, 3.0, 1e-4).dkr_ds, power_law_gas(s, 3.0, 0.0).dkr_ds);
        }
        check_derivative("F–L water", fourar_lenormand_water, &POINTS);
        check_derivative("F–L gas", |s| fourar_lenormand_gas(s, MU_G, MU_W), &POINTS);
        // Across the join of the water cap at S = 1 − δ the law is C¹.
        let join = 1.0 - MUALEM_CAP_WIDTH;
        let below = mualem_water_open(join, VG_M);
        let at = mualem_water(join, VG_M);
        assert!(
            rel(at.kr, below.kr) < 1e-12 && rel(at.dkr_ds, below.dkr_ds) < 1e-9,
            "{at:?} {below:?}"
        );
    }

    #[test]
    fn limits_are_finite_and_as_stated() {
        // Water Mualem: k(0) = 0, k(1) = 1, finite slopes, monotonic up to 1 through the cap.
        assert_eq!(mualem_water(0.0, VG_M), RelPerm { kr: 0.0, dkr_ds: 0.0 });
        let one = mualem_water(1.0, VG_M);
        assert_eq!(one.kr, 1.0);
        assert!(
            one.dkr_ds.is_finite() && one.dkr_ds > 0.0 && one.dkr_ds < 1e4,
            "{one:?}"
        );
        let mut last = -1.0;
        for s in (0..=1000).map(|i| 1.0 - 3e-6 * (1.0 - i as f64 / 1000.0)) {
            let k = mualem_water(s, VG_M);
            assert!(k.kr > last && k.kr <= 1.0 && k.dkr_ds > 0.0, "S = {s}: {k:?}");
            last = k.kr;
        }
        let tiny = mualem_water(1e-300, VG_M);
        assert!(tiny.kr == 0.0 && tiny.dkr_ds.is_finite());
        // Gas Mualem: k(1) = 0 with the limiting slope 0; k(0) = 1 with slope −½; the
        // slope shrinks towards S = 1.
        assert_eq!(mualem_gas(1.0, VG_M), RelPerm { kr: 0.0, dkr_ds: 0.0 });
        assert_eq!(mualem_gas(0.0, VG_M), RelPerm { kr: 1.0, dkr_ds: -0.5 });
        let near = mualem_gas(1.0 - 1e-12, VG_M);
        assert!(
            near.kr > 0.0 && near.dkr_ds < 0.0 && near.dkr_ds.abs() < 1e-3,
            "{near:?}"
        );
        // Power law: the floor at full saturation.
        let law = MatrixGasRelPerm::default();
        assert_eq!(
            matrix_gas(law, 1.0, VG_M),
            RelPerm {
                kr: GAS_POWER_FLOOR,
                dkr_ds: 0.0
            }
        );
        assert_eq!(matrix_gas(law, 0.0, VG_M).kr, 1.0 + GAS_POWER_FLOOR);
        // Fourar–Lenormand: the ends, and k_rw + k_rg ≤ 1 for a gas less viscous than water
        // (= 1 for equal viscosities).
        assert_eq!(fourar_lenormand_water(0.0).kr, 0.0);
        assert_eq!(fourar_lenormand_water(1.0).kr, 1.0);
        assert_eq!(fourar_lenormand_gas(1.0, MU_G, MU_W).kr, 0.0);
        assert_eq!(fourar_lenormand_gas(0.0, MU_G, MU_W).kr, 1.0);
        for i in 0..=100 {
            let s = i as f64 / 100.0;
            let sum = fourar_lenormand_water(s).kr + fourar_lenormand_gas(s, MU_G, MU_W).kr;
            assert!(sum <= 1.0 + 1e-15, "S = {s}: {sum}");
            let equal = fourar_lenormand_water(s).kr + fourar_lenormand_gas(s, MU_W, MU_W).kr;
            assert!((equal - 1.0).abs() < 1e-15, "S = {s}: {equal}");
        }
        // Outside [0, 1] every law is clamped, with zero slope, and nothing is non-finite.
        for s in [-0.5, 1.5] {
            for k in [
                mualem_water(s, VG_M),
                mualem_gas(s, VG_M),
                matrix_gas(law, s, VG_M),
                fourar_lenormand_water(s),
                fourar_lenormand_gas(s, MU_G, MU_W),
            ] {
                assert!(k.kr.is_finite() && k.dkr_ds == 0.0, "S = {s}: {k:?}");
            }
        }
    }
}
