//! A study's figures: the injection pressure of every case against time with its
//! reference line pw0 + σ0 (+ σ_cr), every monitor's pressure, and the final phase field
//! of every case side by side (mirrored about the symmetry axis).

use crate::plot::{field_maps_labelled, time_series, Curve, FieldMap, PlotError};
use crate::study::build::build;
use crate::study::schema::CaseConfig;
use std::path::Path;

/// Reads numeric columns of a CSV written by this program into (header, columns).
fn read_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); header.len()];
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{}: {e}", path.display()))?;
        for (c, v) in cols.iter_mut().zip(rec.iter()) {
            c.push(v.parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    Ok((header, cols))
}

/// Reference pressure of a case: pw0 + least σ0, plus σ_cr for the Rankine criterion, MPa.
fn reference(config: &CaseConfig) -> Option<f64> {
    let (sim, setup) = build(config).ok()?;
    let cr = match sim.pf.setup.criterion {
        crate::model::phase_field::Criterion::Rankine { sigma_cr, .. } if sigma_cr.is_finite() => sigma_cr,
        _ => 0.0,
    };
    Some((setup.pw0 + setup.least_stress + cr) / 1e6)
}

/// Writes `plots/` under `out` for the given cases (id, config); cases without results
/// are skipped.
pub fn study_plots(out: &Path, cases: &[(String, CaseConfig)]) -> Result<Vec<String>, String> {
    let dir = out.join("plots");
    let err = |e: PlotError| e.to_string();
    let mut written = Vec::new();
    let mut pressure = Vec::new();
    let mut monitors: Vec<(String, Vec<Curve>)> = Vec::new();
    for (id, config) in cases {
        let ts = out.join(id).join("timeseries.csv");
        if !ts.exists() {
            continue;
        }
        let (header, cols) = read_columns(&ts)?;
        let col = |name: &str| header.iter().position(|h| h == name).map(|i| cols[i].clone());
        let t = col("t_s").unwrap_or_default();
        if let Some(p) = col("p_inj_mpa").filter(|p| p.iter().any(|v| v.is_finite())) {
            pressure.push(Curve {
                label: id.clone(),
                t: t.clone(),
                y: p,
                reference: reference(config),
            });
        }
        for (i, h) in header.iter().enumerate() {
            if let Some(name) = h.strip_suffix("_pw_mpa") {
                let entry = match monitors.iter_mut().find(|m| m.0 == name) {
                    Some(e) => e,
                    None => {
                        monitors.push((name.to_string(), Vec::new()));
                        monitors.last_mut().unwrap()
                    }
                };
                entry.1.push(Curve {
                    label: id.clone(),
                    t: t.clone(),
                    y: cols[i].clone(),
                    reference: None,
                });
            }
        }
    }
    if !pressure.is_empty() {
        let stem = dir.join("pressure");
        time_series(
            &stem,
            "Injection-zone pressure (dashed: pw0 + σ0 [+ σ_cr])",
            "t (s)",
            "p_inj (MPa)",
            &pressure,
            (1000, 650),
        )
        .map_err(err)?;
        written.push(stem.display().to_string());
    }
    for (name, curves) in &monitors {
        let stem = dir.join(format!("monitor_{name}_pw"));
        time_series(
            &stem,
            &format!("Water pressure at {name}"),
            "t (s)",
            "pw (MPa)",
            curves,
            (1000, 650),
        )
        .map_err(err)?;
        written.push(stem.display().to_string());
    }
    // Final phase field of every case, side by side.
    let mut meshes = Vec::new();
    for (id, config) in cases {
        let fs = out.join(id).join("final_state.csv");
        if !fs.exists() {
            continue;
        }
        let Ok((sim, _)) = build(config) else { continue };
        let (header, cols) = read_columns(&fs)?;
        let (Some(it), Some(id_col)) = (
            header.iter().position(|h| h == "t_s"),
            header.iter().position(|h| h == "d"),
        ) else {
            continue;
        };
        let mesh = sim.hm.setup.mesh.clone();
        if cols[id_col].len() != mesh.n_nodes() {
            return Err(format!(
                "{}: {} nodes, the case's mesh has {}",
                fs.display(),
                cols[id_col].len(),
                mesh.n_nodes()
            ));
        }
        let t = cols[it].first().copied().unwrap_or(f64::NAN);
        meshes.push((format!("{id}, t = {t:.0} s"), mesh, cols[id_col].clone()));
    }
    // Nothing to show when no case has any damage.
    if meshes.iter().any(|m| m.2.iter().any(|&d| d > 0.0)) {
        let maps: Vec<FieldMap> = meshes
            .iter()
            .map(|(title, mesh, d)| FieldMap {
                title: title.clone(),
                nodes: mesh.nodes(),
                cells: mesh.elems(),
                values: d,
                range: (0.0, 1.0),
            })
            .collect();
        let stem = dir.join("phase_field_end");
        let width = (420 * maps.len() as u32).clamp(600, 2400);
        field_maps_labelled(&stem, &maps, "phase field d", true, None, (width, 520)).map_err(err)?;
        written.push(stem.display().to_string());
    }
    Ok(written)
}
