//! The two-phase element against its content and central differences, and the fixtures
//! the coupled tangent's tests share.

use super::*;
use crate::material::elasticity::{Elastic, Sym2};
use crate::material::split::EnergySplit;
use crate::model::kernel::{FracturePermeability, Hydraulics, PoroMaterial};

pub(crate) fn inputs(mat: &PoroMaterial, hydraulics: Hydraulics) -> ElementInput<'_> {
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
pub(crate) fn node_saturations(tp: &TwoPhaseParams, inp: &ElementInput, x: &[f64], d: &[f64; 4]) -> [Saturation; 4] {
    std::array::from_fn(|a| {
        let h = &inp.hydraulics;
        let pc = x[4 * a + OFF_PG] - x[4 * a + OFF_PW];
        pore_saturation(tp, inp.mat.entry_value, pc, transition(d[a], h.theta_t, h.d_cr))
    })
}

/// A skewed element of about 1 mm.
pub(crate) fn skewed_element() -> ElementGeometry {
    ElementGeometry::new(&[[0.0, 0.0], [1.1e-3, 0.1e-3], [1.2e-3, 0.9e-3], [-0.1e-3, 1.0e-3]])
}

/// Clay of 0.3 MPa entry value.
pub(crate) fn clay() -> PoroMaterial {
    PoroMaterial {
        entry_value: 0.3e6,
        ..PoroMaterial::with_water(Elastic::from_young_poisson(307e6, 0.4), 0.044, 3.4e-21)
    }
}

/// A local state (x) and its step's start (xn) for the tangent tests: displacements of
/// 1e-5 m, p_w about 1 MPa and p_g 0.9–1.7 MPa (p_c across the entry value), and a
/// start whose p_c varies from node to node too.
pub(crate) fn tangent_state() -> (Vec<f64>, Vec<f64>) {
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
                xn[i] = 1.05e6 + 0.1e6 * s;
            }
            _ => {
                x[i] = 1e-5 * s;
                xn[i] = 0.5e-5 * s;
            }
        }
    }
    (x, xn)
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
    let g = skewed_element();
    let mat = clay();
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
        let (x, xn) = tangent_state();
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
