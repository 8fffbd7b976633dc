//! What a case's state says about its fracture: the sample of the time series, the
//! cracked region's length, orientation and band width, and whether it has reached a
//! drained side. Elements of the source zones (injection, initial damage) never count.

use super::build::Probes;
use super::series::{GasValue, MonitorValue, Sample};
use crate::solver::simulation::Simulation;

/// Phase-field value above which a point counts as fractured (the Z(d) threshold d_cr).
pub const CRACKED: f64 = 0.9;

/// Geometry of the cracked region (d ≥ 0.9 outside injection and initial-damage zones).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FractureShape {
    /// Largest distance from the injection centre on the symmetry axis, m.
    pub length: f64,
    /// Angle of the region's principal axis from x, degrees in [0, 180).
    pub angle_deg: f64,
    /// Cracked area divided by length, m.
    pub band_width: f64,
    pub area: f64,
}

pub(crate) fn elem_mean(nodes: &[usize; 4], v: &[f64]) -> f64 {
    0.25 * nodes.iter().map(|&n| v[n]).sum::<f64>()
}

/// The time-series sample of the current state.
pub fn sample(sim: &Simulation, probes: &Probes) -> Sample {
    let mesh = &sim.hm.setup.mesh;
    let (u, p) = sim.hm.split_state(&sim.state.x);
    let pg = sim.hm.gas_pressure(&sim.state.x);
    let s_w = sim.hm.saturation(&sim.state.x, &sim.state.d);
    // α π per element, for the monitors' total stress and the zone's pore pressure.
    let pore = (pg.is_some() || !probes.monitors.is_empty())
        .then(|| sim.hm.element_pore_pressure(&sim.state.x, &sim.state.d))
        .flatten();
    let zone_pore = pg.as_ref().and(pore.as_ref());
    let stress =
        (!probes.monitors.is_empty()).then(|| sim.hm.element_total_stress(&sim.state.x, &sim.state.d, pore.as_deref()));
    // Total vertical stress at a node: the mean over its elements, compression positive.
    let sigma_v = |n: usize| {
        let stress = stress.as_ref()?;
        let (sum, count) = mesh
            .elems()
            .iter()
            .zip(stress)
            .filter(|(nodes, _)| nodes.contains(&n))
            .fold((0.0, 0), |(s, c), (_, sig)| (s - sig.yy, c + 1));
        (count > 0).then(|| sum / count as f64)
    };
    let (mut pa, mut pga, mut pia, mut area) = (0.0, 0.0, 0.0, 0.0);
    for &e in &probes.injection_elems {
        let a = sim.hm.geometry.elems[e].area();
        pa += a * elem_mean(&mesh.elems()[e], &p);
        if let Some(pg) = &pg {
            pga += a * elem_mean(&mesh.elems()[e], pg);
        }
        if let Some(pore) = zone_pore {
            pia += a * pore[e];
        }
        area += a;
    }
    let zone_mean = |sum: f64| if area > 0.0 { sum / area } else { f64::NAN };
    Sample {
        t: sim.state.t,
        p_inj: zone_mean(pa),
        pg_inj: pg.as_ref().map(|_| zone_mean(pga)),
        pi_inj: zone_pore.map(|_| zone_mean(pia)),
        max_d: sim.state.d.iter().copied().fold(0.0, f64::max),
        fracture_length: fracture_shape(sim, probes).map_or(0.0, |f| f.length),
        monitors: probes
            .monitors
            .iter()
            .map(|&(_, n)| MonitorValue {
                pw: p[n],
                uy: u[n][1],
                d: sim.state.d[n],
                gas: pg
                    .as_ref()
                    .zip(s_w.as_ref())
                    .map(|(pg, s)| GasValue { pg: pg[n], s_w: s[n] }),
                sigma_v: sigma_v(n),
            })
            .collect(),
    }
}

/// Centroids and areas of the cracked elements outside the source zones.
fn cracked(sim: &Simulation, probes: &Probes) -> Vec<([f64; 2], f64)> {
    let mesh = &sim.hm.setup.mesh;
    (0..mesh.n_elems())
        .filter(|e| probes.source_elems.binary_search(e).is_err())
        .filter(|&e| elem_mean(&mesh.elems()[e], &sim.state.d) >= CRACKED)
        .map(|e| (mesh.elem_centroid(e), sim.hm.geometry.elems[e].area()))
        .collect()
}

pub fn fracture_shape(sim: &Simulation, probes: &Probes) -> Option<FractureShape> {
    let cells = cracked(sim, probes);
    if cells.is_empty() {
        return None;
    }
    let mesh = &sim.hm.setup.mesh;
    // Origin: the injection zones' centre height on the symmetry axis (x = 0).
    let oy = if probes.injection_elems.is_empty() {
        0.5 * mesh.height()
    } else {
        probes
            .injection_elems
            .iter()
            .map(|&e| mesh.elem_centroid(e)[1])
            .sum::<f64>()
            / probes.injection_elems.len() as f64
    };
    let area: f64 = cells.iter().map(|c| c.1).sum();
    let length = cells.iter().map(|(c, _)| c[0].hypot(c[1] - oy)).fold(0.0, f64::max);
    // Principal axis of the second moment of the cracked region about the origin: a
    // fracture running from the axis along x reads 0°, one growing up and down 90°.
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for ([x, y], a) in &cells {
        let dy = y - oy;
        sxx += a * x * x;
        syy += a * dy * dy;
        sxy += a * x * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some(FractureShape {
        length,
        angle_deg: angle.to_degrees().rem_euclid(180.0),
        band_width: if length > 0.0 { area / length } else { 0.0 },
        area,
    })
}

/// Whether a cracked element touches the right, top or bottom side.
pub fn touches_outer_side(sim: &Simulation, probes: &Probes) -> bool {
    let mesh = &sim.hm.setup.mesh;
    let (w, h) = (mesh.width(), mesh.height());
    let tol = 1e-9 * w.max(h);
    (0..mesh.n_elems())
        .filter(|e| probes.source_elems.binary_search(e).is_err())
        .any(|e| {
            let nodes = mesh.elems()[e];
            elem_mean(&nodes, &sim.state.d) >= CRACKED
                && nodes.iter().any(|&n| {
                    let [x, y] = mesh.nodes()[n];
                    x >= w - tol || y <= tol || y >= h - tol
                })
        })
}

/// Orientation of a fracture from its principal-axis angle.
pub fn orientation(f: Option<&FractureShape>) -> &'static str {
    match f {
        None => "none",
        Some(f) => {
            let a = f.angle_deg;
            if !(30.0..=150.0).contains(&a) {
                "horizontal"
            } else if (60.0..=120.0).contains(&a) {
                "vertical"
            } else {
                "inclined"
            }
        }
    }
}
