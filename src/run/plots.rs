//! A study's figures: the injection pressure (and in two-phase runs the gas pressure) of
//! every case against time with its reference line pw0 + σ0 (+ σ_cr), every monitor
//! quantity, the phase field, water pressure (and gas pressure and saturation) of every
//! case side by side (mirrored about the symmetry axis) at each `outputs.fields_at` time
//! and at the end, and the cut-line profiles. Each is named by its [`Figure`], which
//! report.md reads back.

use super::figure::{
    At, FieldQuantity, Figure, MonitorQuantity, FIELD_QUANTITIES, MONITOR_QUANTITIES, PROFILE_QUANTITIES,
};
use super::StudyCase;
use crate::mesh::Mesh;
use crate::mesh::MeshError;
use crate::output::read::{read_table, ReadError};
use crate::output::read_vtu::{read_pvd, read_vtu_array};
use crate::plot::{field_maps_labelled, fitted_size, profile, time_series, Curve, FieldMap, PlotError};
use std::path::Path;

/// A figure that cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error(transparent)]
    Read(#[from] ReadError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("case {case}")]
    Mesh { case: String, source: MeshError },
}

/// Reads numeric columns of a CSV written by this program into (header, columns).
fn read_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), ReadError> {
    let (header, records) = read_table(path)?;
    let mut cols = vec![Vec::new(); header.len()];
    for rec in &records {
        for (c, v) in cols.iter_mut().zip(rec.iter()) {
            c.push(v.parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    Ok((header, cols))
}

/// Writes `plots/` under `out` for the given cases; cases without results are skipped.
pub fn study_plots(out: &Path, cases: &[StudyCase]) -> Result<Vec<String>, FigureError> {
    let dir = out.join("plots");
    let mut written = Vec::new();
    let mut pressure = Vec::new();
    let mut gas = Vec::new();
    // (monitor, quantity) → curves, in the order first seen.
    let mut monitors: Vec<((String, &'static MonitorQuantity), Vec<Curve>)> = Vec::new();
    for case in cases {
        let id = &case.expanded.id;
        let ts = out.join(id).join("timeseries.csv");
        if !ts.exists() {
            continue;
        }
        let (header, cols) = read_columns(&ts)?;
        let col = |name: &str| header.iter().position(|h| h == name).map(|i| cols[i].clone());
        let t = col("t_s").unwrap_or_default();
        let names = monitor_names(case);
        let curve = |y: Vec<f64>, reference: Option<f64>| Curve {
            label: id.clone(),
            t: t.clone(),
            y,
            reference,
            ..Default::default()
        };
        if let Some(p) = col("p_inj_mpa").filter(|p| p.iter().any(|v| v.is_finite())) {
            pressure.push(curve(p, Some(case.spec.reference_pressure() / 1e6)));
        }
        if let Some(p) = col("pg_inj_mpa").filter(|p| p.iter().any(|v| v.is_finite())) {
            gas.push(curve(
                p,
                Some((case.spec.pw0() + case.spec.initial.least_stress()) / 1e6),
            ));
        }
        for (i, h) in header.iter().enumerate() {
            let Some((name, q)) = MONITOR_QUANTITIES
                .iter()
                .find_map(|q| h.strip_suffix(q.suffix).map(|n| (n.to_string(), q)))
            else {
                continue;
            };
            if !names.contains(&name) {
                continue;
            }
            let key = (name, q);
            let entry = match monitors.iter_mut().position(|m| m.0 == key) {
                Some(k) => &mut monitors[k],
                None => {
                    monitors.push((key, Vec::new()));
                    monitors.last_mut().unwrap()
                }
            };
            entry.1.push(curve(cols[i].clone(), None));
        }
    }
    for (figure, title, y_label, curves) in [
        (
            Figure::Pressure,
            "Injection-zone pressure (dashed: pw0 + σ0 [+ σ_cr])",
            "p_inj (MPa)",
            &pressure,
        ),
        (
            Figure::GasPressure,
            "Injection-zone gas pressure (dashed: pw0 + σ0)",
            "pg_inj (MPa)",
            &gas,
        ),
    ] {
        if !curves.is_empty() {
            let stem = dir.join(figure.stem());
            time_series(&stem, title, "t (s)", y_label, curves, (1000, 650))?;
            written.push(stem.display().to_string());
        }
    }
    for ((name, quantity), curves) in &monitors {
        let figure = Figure::Monitor {
            name: name.clone(),
            quantity,
        };
        let stem = dir.join(figure.stem());
        time_series(&stem, &figure.caption(), "t (s)", quantity.axis, curves, (1000, 650))?;
        written.push(stem.display().to_string());
    }
    // Nodal fields at every requested time and at the end, all cases side by side.
    let mut labels: Vec<(f64, String)> = Vec::new();
    for id in cases.iter().map(|c| &c.expanded.id) {
        let Ok(entries) = std::fs::read_dir(out.join(id).join("snapshots")) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            let Some(label) = name.strip_prefix("state_").and_then(|n| n.strip_suffix(".csv")) else {
                continue;
            };
            let t = At::seconds_of(label).unwrap_or(f64::NAN);
            if !labels.iter().any(|l| l.1 == label) {
                labels.push((t, label.to_string()));
            }
        }
    }
    labels.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut sets: Vec<(String, At)> = labels
        .into_iter()
        .map(|(_, l)| (format!("snapshots/state_{l}.csv"), At::Time(l)))
        .collect();
    sets.push(("final_state.csv".into(), At::End));
    let [phase_field, pw, pg, sw] = &FIELD_QUANTITIES;
    for (file, at) in &sets {
        let states = nodal_states(out, cases, file)?;
        if states.is_empty() {
            continue;
        }
        // The phase field only where something is damaged.
        if states.iter().any(|s| s.d.iter().any(|&d| d > 0.0)) {
            let stem = dir.join(field_figure(phase_field, at).stem());
            draw_maps(&stem, &states, |s| &s.d, (0.0, 1.0), phase_field.bar, false)?;
            written.push(stem.display().to_string());
        }
        let maps: [(&FieldQuantity, NodalField); 3] = [(pw, |s| &s.pw_mpa), (pg, |s| &s.pg_mpa), (sw, |s| &s.sw)];
        for (quantity, field) in maps {
            // A field every case has (the gas fields only in two-phase runs).
            if !states.iter().all(|s| field(s).len() == s.d.len()) {
                continue;
            }
            let range = states
                .iter()
                .flat_map(|s| field(s).iter().copied())
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            if range.0 < range.1 {
                let stem = dir.join(field_figure(quantity, at).stem());
                draw_maps(&stem, &states, field, range, quantity.bar, std::ptr::eq(quantity, pg))?;
                written.push(stem.display().to_string());
            }
        }
    }
    // Cut-line profiles: one figure per profile and quantity, a curve per case and time.
    let mut profiles: Vec<(String, [Vec<Curve>; PROFILE_QUANTITIES.len()])> = Vec::new();
    // A colour per case and a dash per output time, so that a case's times read as one family.
    for (colour, id) in cases.iter().map(|c| &c.expanded.id).enumerate() {
        let path = out.join(id).join("profiles.csv");
        if !path.exists() {
            continue;
        }
        let cuts = read_profiles(&path)?;
        for (k, cut) in cuts.iter().enumerate() {
            let dash = cuts[..k]
                .iter()
                .filter(|c| c.name == cut.name)
                .count()
                .min(u8::MAX as usize) as u8;
            let entry = match profiles.iter().position(|p| p.0 == cut.name) {
                Some(k) => &mut profiles[k],
                None => {
                    profiles.push((cut.name.clone(), Default::default()));
                    profiles.last_mut().unwrap()
                }
            };
            let label = format!("{id}, t = {:.0} s", cut.t);
            for (curves, y) in entry.1.iter_mut().zip(&cut.values) {
                if y.iter().any(|v| v.is_finite()) {
                    curves.push(Curve {
                        label: label.clone(),
                        t: cut.s_mm.clone(),
                        y: y.clone(),
                        reference: None,
                        colour: Some(colour),
                        dash,
                    });
                }
            }
        }
    }
    for (name, per_quantity) in &profiles {
        for (quantity, curves) in PROFILE_QUANTITIES.iter().zip(per_quantity) {
            if curves.is_empty() {
                continue;
            }
            let figure = Figure::Profile {
                cut: name.clone(),
                quantity,
            };
            let stem = dir.join(figure.stem());
            let x_label = format!("distance along {name} (mm)");
            profile(&stem, &figure.caption(), &x_label, quantity.axis, curves, (1000, 650))?;
            written.push(stem.display().to_string());
        }
    }
    Ok(written)
}

/// The map figure of `quantity` at `at`.
fn field_figure(quantity: &'static FieldQuantity, at: &At) -> Figure {
    Figure::Field {
        quantity,
        at: at.clone(),
    }
}

/// The monitor names of a case as its spec gives them.
fn monitor_names(case: &StudyCase) -> Vec<String> {
    case.spec.outputs.monitors.iter().map(|m| m.0.clone()).collect()
}

/// One nodal field of a [`NodalState`].
type NodalField = fn(&NodalState) -> &Vec<f64>;

/// One case's nodal state from a `final_state.csv`-style file.
struct NodalState {
    title: String,
    mirror: bool,
    mesh: Mesh,
    d: Vec<f64>,
    pw_mpa: Vec<f64>,
    /// Gas pressure and saturation (empty unless two-phase).
    pg_mpa: Vec<f64>,
    sw: Vec<f64>,
    /// The gas's Darcy flux per cell (m/s) from the case's VTU at the same time (empty
    /// unless two-phase and written there).
    gas_flux: Vec<[f64; 2]>,
}

/// The cell array `gas_flux` of the VTU the case wrote at time `t`, if its `fields.pvd`
/// lists one at that time (fields are written at the same times as the nodal states).
fn gas_flux_at(case_dir: &Path, t: f64) -> Result<Vec<[f64; 2]>, ReadError> {
    let pvd = case_dir.join("fields").join("fields.pvd");
    if !pvd.exists() {
        return Ok(Vec::new());
    }
    let Some((_, vtu)) = read_pvd(&pvd)?
        .into_iter()
        .find(|(tv, _)| (tv - t).abs() <= 1e-9 * t.abs().max(1.0))
    else {
        return Ok(Vec::new());
    };
    let (comps, v) = read_vtu_array(&vtu, "gas_flux")?;
    if comps < 2 {
        return Err(ReadError::content(&vtu, format!("gas_flux has {comps} components")));
    }
    Ok(v.chunks_exact(comps).map(|c| [c[0], c[1]]).collect())
}

/// The nodal states in `<case>/<file>` of every case that has one.
fn nodal_states(out: &Path, cases: &[StudyCase], file: &str) -> Result<Vec<NodalState>, FigureError> {
    let mut states = Vec::new();
    for case in cases {
        let id = &case.expanded.id;
        let path = out.join(id).join(file);
        if !path.exists() {
            continue;
        }
        let mesh = case.spec.build_mesh().map_err(|source| FigureError::Mesh {
            case: id.clone(),
            source,
        })?;
        let (header, cols) = read_columns(&path)?;
        let col = |name: &str| header.iter().position(|h| h == name);
        let (Some(it), Some(id_col), Some(ip)) = (col("t_s"), col("d"), col("pw_pa")) else {
            return Err(ReadError::content(&path, "needs columns t_s, d and pw_pa").into());
        };
        if cols[id_col].len() != mesh.n_nodes() {
            let message = format!("{} nodes, the case's mesh has {}", cols[id_col].len(), mesh.n_nodes());
            return Err(ReadError::content(&path, message).into());
        }
        let t = cols[it].first().copied().unwrap_or(f64::NAN);
        let pg_mpa: Vec<f64> = col("pg_pa").map_or(Vec::new(), |i| cols[i].iter().map(|p| p / 1e6).collect());
        let gas_flux = if pg_mpa.is_empty() {
            Vec::new()
        } else {
            gas_flux_at(&out.join(id), t)?
        };
        if !gas_flux.is_empty() && gas_flux.len() != mesh.n_elems() {
            let message = format!(
                "gas_flux at t = {t} s has {} cells, the mesh {}",
                gas_flux.len(),
                mesh.n_elems()
            );
            return Err(ReadError::content(&out.join(id).join("fields"), message).into());
        }
        states.push(NodalState {
            title: format!("{id}, t = {t:.0} s"),
            mirror: case.spec.outputs.mirror,
            mesh,
            d: cols[id_col].clone(),
            pw_mpa: cols[ip].iter().map(|p| p / 1e6).collect(),
            pg_mpa,
            sw: col("sw").map_or(Vec::new(), |i| cols[i].clone()),
            gas_flux,
        });
    }
    Ok(states)
}

/// One field of every state side by side, mirrored about the symmetry axis unless every
/// case asks for the half domain (`outputs.mirror: false`); with `flux`, the gas flux as
/// arrows over it where a state has one.
fn draw_maps(
    stem: &Path,
    states: &[NodalState],
    field: impl Fn(&NodalState) -> &Vec<f64>,
    range: (f64, f64),
    bar_label: &str,
    flux: bool,
) -> Result<(), PlotError> {
    let maps: Vec<FieldMap> = states
        .iter()
        .map(|s| FieldMap {
            title: s.title.clone(),
            nodes: s.mesh.nodes(),
            cells: s.mesh.elems(),
            values: field(s),
            range,
            arrows: if flux { &s.gas_flux } else { &[] },
        })
        .collect();
    let arrows = maps.iter().any(|m| !m.arrows.is_empty());
    let label = format!("{bar_label}; arrows: gas flux");
    let bar_label = if arrows { &label } else { bar_label };
    let mirror = states.iter().any(|s| s.mirror);
    let size = fitted_size(&maps, mirror, None);
    field_maps_labelled(stem, &maps, bar_label, mirror, None, size)
}

/// One cut line at one time, from a `profiles.csv`: the [`PROFILE_QUANTITIES`] along it
/// (NaN where a column is empty or absent).
struct ProfileCut {
    name: String,
    t: f64,
    s_mm: Vec<f64>,
    values: [Vec<f64>; PROFILE_QUANTITIES.len()],
}

/// The rows of a `profiles.csv` grouped per profile and time.
fn read_profiles(path: &Path) -> Result<Vec<ProfileCut>, ReadError> {
    let (header, records) = read_table(path)?;
    let find = |name: &str| header.iter().position(|h| h == name);
    let col = |name: &str| find(name).ok_or_else(|| ReadError::content(path, format!("no column {name}")));
    let (ip, it, is) = (col("profile")?, col("t_s")?, col("s_mm")?);
    let iq = PROFILE_QUANTITIES.each_ref().map(|q| find(q.column));
    let mut out: Vec<ProfileCut> = Vec::new();
    for rec in &records {
        let num = |i: Option<usize>| {
            i.and_then(|i| rec.get(i))
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        };
        let (name, t) = (rec.get(ip).unwrap_or_default().to_string(), num(Some(it)));
        let k = match out.iter().position(|c| c.name == name && c.t == t) {
            Some(k) => k,
            None => {
                out.push(ProfileCut {
                    name,
                    t,
                    s_mm: Vec::new(),
                    values: Default::default(),
                });
                out.len() - 1
            }
        };
        out[k].s_mm.push(num(Some(is)));
        for (v, i) in out[k].values.iter_mut().zip(iq) {
            v.push(num(i));
        }
    }
    Ok(out)
}
