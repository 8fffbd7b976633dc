//! Water retention of the two-phase model: the van Genuchten curve (Eq. 58) with no
//! residual saturation, so S_w = S_e, as a function of the capillary pressure
//! p_c = pg − pw, and its blending between the matrix and the fracture through Z(d)
//! (Eqs. 54–55). Each law returns S_w and dS_w/dp_c for the consistent Newton tangent of
//! the (pw, pg) equations; the phase field is frozen in that Newton loop, so no derivative
//! with respect to d (or Z) is returned.

use super::hydraulics::blend;

/// van Genuchten shape parameter m of the matrix and the fracture (MODEL.md, from
/// Tamayo-Mas et al. 2018); n = 1/(1 − m).
pub const VG_M: f64 = 0.45;
/// Entry value P_e of the intact matrix, Pa (MODEL.md: 18 MPa).
pub const PE_MATRIX: f64 = 18e6;
/// Entry value of the injection zone, Pa (MODEL.md: 10 Pa, so that the zone holds gas).
pub const PE_INJECTION: f64 = 10.0;
/// Entry value of a developed fracture, Pa (MODEL.md: 5 Pa).
pub const PE_FRACTURE: f64 = 5.0;

/// Water saturation and its derivative with respect to the capillary pressure, 1/Pa.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation {
    pub s_w: f64,
    pub ds_dpc: f64,
}

/// How a point between matrix and fracture gets its retention curve **[choice]**.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RetentionBlend {
    /// One curve with the blended entry value Z P_f + (1 − Z) P_p (MODEL.md default).
    #[default]
    EntryValue,
    /// Both curves of Eq. 58 evaluated and their saturations blended,
    /// S_w = Z S_f + (1 − Z) S_p.
    Saturation,
}

/// Eq. 58 with S_w = S_e: S_w = [1 + (p_c/P_e)^n]^(−m), n = 1/(1 − m), 0 < m < 1, and
/// dS_w/dp_c = −(m n/P_e) (p_c/P_e)^(n−1) [1 + (p_c/P_e)^n]^(−m−1).
///
/// For p_c ≤ 0 (water pressure at or above the gas pressure) the pores are full of water:
/// S_w = 1 and dS_w/dp_c = 0.
///
/// The tangent is continuous at p_c = 0. With x = p_c/P_e → 0⁺ the curve behaves as
/// S_w ≈ 1 − m x^n and its slope as −(m n/P_e) x^(n−1); since n > 1 for every m in (0, 1)
/// (n = 20/11 for m = 0.45), the slope goes to zero and meets the zero slope of the
/// saturated branch, so a Newton step that crosses full saturation sees no jump in the
/// storage tangent. The second derivative grows like x^(n−2), unbounded for n < 2, so the
/// tangent is continuous but steep-sided right at p_c = 0.
///
/// For large p_c, S_w ≈ x^(−mn) = x^(−m/(1−m)) → 0; the slope is written with
/// x^(n−1) rather than x^n/p_c, so it stays finite (and tends to zero) where x^n overflows.
pub fn van_genuchten(pc: f64, pe: f64, m: f64) -> Saturation {
    if pc <= 0.0 {
        return Saturation { s_w: 1.0, ds_dpc: 0.0 };
    }
    let n = 1.0 / (1.0 - m);
    let x = pc / pe;
    let base = 1.0 + x.powf(n);
    let s_w = base.powf(-m);
    Saturation {
        s_w,
        ds_dpc: -m * n / pe * x.powf(n - 1.0) * s_w / base,
    }
}

/// Eq. 54 applied to the entry value: P_e = Z P_f + (1 − Z) P_p, with Z = Z(d) of
/// [`super::hydraulics::transition`]. Defaults: P_p = [`PE_MATRIX`] (or [`PE_INJECTION`]
/// in the injection zone), P_f = [`PE_FRACTURE`].
pub fn entry_value_blended(pe_matrix: f64, pe_fracture: f64, z: f64) -> f64 {
    blend(z, pe_fracture, pe_matrix)
}

/// The retention of a point with transition value Z = Z(d), by the selected blend:
/// [`RetentionBlend::EntryValue`] evaluates [`van_genuchten`] once with
/// [`entry_value_blended`]; [`RetentionBlend::Saturation`] evaluates it with P_p and with
/// P_f and blends S_w and dS_w/dp_c alike (Z does not depend on p_c).
pub fn retention(blend_by: RetentionBlend, pc: f64, pe_matrix: f64, pe_fracture: f64, m: f64, z: f64) -> Saturation {
    match blend_by {
        RetentionBlend::EntryValue => van_genuchten(pc, entry_value_blended(pe_matrix, pe_fracture, z), m),
        RetentionBlend::Saturation => {
            let p = van_genuchten(pc, pe_matrix, m);
            let f = van_genuchten(pc, pe_fracture, m);
            Saturation {
                s_w: blend(z, f.s_w, p.s_w),
                ds_dpc: blend(z, f.ds_dpc, p.ds_dpc),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn van_genuchten_matches_hand_computed_values() {
        // m = 0.45, n = 1/0.55 = 20/11, m n = 9/11; values from python3 (mpmath, 30 digits).
        let pe = PE_MATRIX;
        // p_c = P_e: x = 1, S = 2^−0.45 = 0.73204284797281...;
        // dS/dp_c = −(9/11) 2^−1.45 / 18e6 = −(9/11)(0.36602142398640...)/18e6.
        let s = van_genuchten(pe, pe, VG_M);
        assert!(rel(s.s_w, 0.732_042_847_972_812_7) < 1e-12, "{}", s.s_w);
        assert!(rel(s.ds_dpc, -1.663_733_745_392_756e-8) < 1e-12, "{}", s.ds_dpc);
        // p_c = 0.1 P_e: x^n = 0.1^(20/11) = 0.015199110829529...,
        // S = 1.0151991...^−0.45 = 0.99323484...; dS/dp_c = −(9/11)·0.1^(9/11)·S/1.0152/18e6.
        let s = van_genuchten(0.1 * pe, pe, VG_M);
        assert!(rel(s.s_w, 0.993_234_844_695_252_2) < 1e-12, "{}", s.s_w);
        assert!(rel(s.ds_dpc, -6.759_214_353_857_67e-9) < 1e-12, "{}", s.ds_dpc);
        // p_c = 10 P_e: x^n = 10^(20/11) = 65.793322465756..., S = 66.7933...^−0.45
        // = 0.15096...; dS/dp_c = −(9/11)·10^(9/11)·S/66.7933/18e6.
        let s = van_genuchten(10.0 * pe, pe, VG_M);
        assert!(rel(s.s_w, 0.150_962_864_842_734_96) < 1e-12, "{}", s.s_w);
        assert!(rel(s.ds_dpc, -6.759_214_353_857_67e-10) < 1e-12, "{}", s.ds_dpc);
        // The fracture curve at the initial p_c = 0.05 MPa: x = 1e4,
        // x^n = 10^(80/11) = 1.8738174e7, S = (1 + 1.8738174e7)^−0.45 = 5.3367e-4.
        let s = van_genuchten(0.05e6, PE_FRACTURE, VG_M);
        assert!(rel(s.s_w, 5.336_699_103_044_7e-4) < 1e-12, "{}", s.s_w);
        assert!(rel(s.ds_dpc, -8.732_779_884_394_586e-9) < 1e-12, "{}", s.ds_dpc);
    }

    #[test]
    fn van_genuchten_limits_and_monotonic_decrease() {
        assert_eq!(
            van_genuchten(0.0, PE_MATRIX, VG_M),
            Saturation { s_w: 1.0, ds_dpc: 0.0 }
        );
        assert_eq!(
            van_genuchten(-3e5, PE_MATRIX, VG_M),
            Saturation { s_w: 1.0, ds_dpc: 0.0 }
        );
        // Near p_c = 0⁺: S ≈ 1 − m x^n and the slope vanishes, so the tangent is continuous.
        let x = 1e-6_f64;
        let n = 1.0 / (1.0 - VG_M);
        let s = van_genuchten(x * PE_MATRIX, PE_MATRIX, VG_M);
        assert!(rel(1.0 - s.s_w, VG_M * x.powf(n)) < 1e-4);
        assert!(rel(s.ds_dpc, -VG_M * n * x.powf(n - 1.0) / PE_MATRIX) < 1e-9);
        assert!(s.ds_dpc < 0.0 && s.ds_dpc.abs() * PE_MATRIX < 1e-4);
        // p_c → ∞: S → 0, slope → 0, nothing non-finite even where x^n overflows.
        for pc in [1e12, 1e30, 1e200, f64::MAX] {
            let s = van_genuchten(pc, PE_FRACTURE, VG_M);
            assert!(s.s_w.is_finite() && s.ds_dpc.is_finite() && s.s_w < 1e-4 && s.ds_dpc <= 0.0);
        }
        // Strictly decreasing over twelve decades of p_c.
        let mut last = 1.0;
        for k in 0..=120 {
            let pc = PE_MATRIX * 10f64.powf(-6.0 + 0.1 * k as f64);
            let s = van_genuchten(pc, PE_MATRIX, VG_M);
            assert!(s.s_w < last && s.ds_dpc < 0.0, "p_c {pc}");
            last = s.s_w;
        }
    }

    #[test]
    fn van_genuchten_derivative_matches_central_differences() {
        for pe in [PE_MATRIX, PE_FRACTURE] {
            // Down to x = 3e-4 (1 − S ≈ 1.8e-7), below which the difference of two
            // saturations has too few digits left; closer to p_c = 0 the slope is checked
            // against its asymptotic form in the test of the limits.
            for x in [3e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 3.0, 10.0, 1e3, 1e6] {
                let pc = x * pe;
                let h = 1e-4 * pc;
                let fd = (van_genuchten(pc + h, pe, VG_M).s_w - van_genuchten(pc - h, pe, VG_M).s_w) / (2.0 * h);
                let ds = van_genuchten(pc, pe, VG_M).ds_dpc;
                // Near S = 1 the difference of two saturations loses digits to rounding.
                let tol = 1e-6 * ds.abs() + 1e-16 / h;
                assert!(tol < 1e-5 * ds.abs(), "P_e {pe}, x {x}: the check would be vacuous");
                assert!((fd - ds).abs() < tol, "P_e {pe}, x {x}: {fd} vs {ds}");
            }
        }
    }

    #[test]
    fn entry_value_and_saturation_blends() {
        // Z = 0: the matrix; Z = 1: the fracture; Z = 0.25: 0.25·5 + 0.75·18e6 Pa.
        assert_eq!(entry_value_blended(PE_MATRIX, PE_FRACTURE, 0.0), PE_MATRIX);
        assert_eq!(entry_value_blended(PE_MATRIX, PE_FRACTURE, 1.0), PE_FRACTURE);
        assert_eq!(entry_value_blended(PE_MATRIX, PE_FRACTURE, 0.25), 13_500_001.25);
        let pc = 0.05e6;
        for z in [0.0, 0.3, 1.0] {
            let e = retention(RetentionBlend::EntryValue, pc, PE_MATRIX, PE_FRACTURE, VG_M, z);
            let pe = entry_value_blended(PE_MATRIX, PE_FRACTURE, z);
            assert_eq!(e, van_genuchten(pc, pe, VG_M));
            let s = retention(RetentionBlend::Saturation, pc, PE_MATRIX, PE_FRACTURE, VG_M, z);
            let (p, f) = (van_genuchten(pc, PE_MATRIX, VG_M), van_genuchten(pc, PE_FRACTURE, VG_M));
            assert!((s.s_w - (z * f.s_w + (1.0 - z) * p.s_w)).abs() < 1e-15);
            assert!((s.ds_dpc - (z * f.ds_dpc + (1.0 - z) * p.ds_dpc)).abs() < 1e-15 * p.ds_dpc.abs());
        }
        // The two blends differ between the ends: at Z = 0.3 the blended entry value
        // (≈ 12.6 MPa) keeps the point nearly saturated, the blended saturation does not.
        let e = retention(RetentionBlend::EntryValue, pc, PE_MATRIX, PE_FRACTURE, VG_M, 0.3);
        let s = retention(RetentionBlend::Saturation, pc, PE_MATRIX, PE_FRACTURE, VG_M, 0.3);
        assert!(e.s_w > 0.99 && s.s_w < 0.71);
        assert_eq!(RetentionBlend::default(), RetentionBlend::EntryValue);
        // Both derivatives against central differences.
        for blend_by in [RetentionBlend::EntryValue, RetentionBlend::Saturation] {
            for pc in [1.0, 1e3, 0.05e6, 5e6] {
                let f = |p: f64| retention(blend_by, p, PE_MATRIX, PE_FRACTURE, VG_M, 0.3);
                let h = 1e-6 * pc;
                let fd = (f(pc + h).s_w - f(pc - h).s_w) / (2.0 * h);
                let ds = f(pc).ds_dpc;
                assert!(
                    (fd - ds).abs() < 1e-6 * ds.abs() + 1e-16 / h,
                    "{blend_by:?} {pc}: {fd} vs {ds}"
                );
            }
        }
    }
}
