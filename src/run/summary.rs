//! The summary table: one row per case with its swept parameters, status and metrics
//! (peaks of the injection pressure, fracture length and orientation, …), kept per case
//! in `result.yaml` and gathered into `summary.csv` with polars.

use super::{param_cell, MetricsConfig};
use crate::case::cut::CutMetrics;
use crate::case::{orientation, CaseOutcome, FractureShape, InventoryOutcome, Sample, Status, CRACKED};
use crate::report::peaks::{first_two, peaks, Peak};
use crate::study::sweep::ExpandedCase;
use crate::units::Dimension;
use polars::prelude::*;
use serde::{Deserialize, Serialize};

/// A summary cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cell {
    Num(f64),
    Text(String),
    Empty,
}

/// One case's summary row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRow {
    pub case: String,
    pub label: String,
    /// Swept parameters, named `<last key>_<unit>` (e.g. `sigma_v_mpa`).
    pub params: Vec<(String, Cell)>,
    /// `ok` or `failed`.
    pub status: String,
    pub message: String,
    pub metrics: Vec<(String, Cell)>,
}

/// Default least prominence of a pressure peak, Pa.
pub const DEFAULT_PROMINENCE: f64 = 0.05e6;

/// Summary column of a swept parameter.
pub fn param_name(path: &str, unit: Option<&str>) -> String {
    let last = crate::study::sweep::column_key(path);
    match unit {
        None => last,
        Some(u) => {
            let u: String = u
                .to_lowercase()
                .replace('/', "_per_")
                .chars()
                .filter(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            format!("{last}_{u}")
        }
    }
}

use crate::case::time_label;

fn opt(v: Option<f64>) -> Cell {
    v.filter(|x| x.is_finite()).map_or(Cell::Empty, Cell::Num)
}

/// Builds a case's row from its outcome. A case that replaces a whole section (a
/// mapping such as `mesh` or `boundaries`) has no column for it: the label names the case.
pub fn row(case: &ExpandedCase, o: &CaseOutcome, metrics: &MetricsConfig) -> CaseRow {
    // Keys that share a column hold the same value (the sweep checks it): one column.
    let mut params: Vec<(String, Cell)> = Vec::new();
    for (path, v) in case.parameters.iter().filter(|(_, v)| !v.is_mapping()) {
        let (cell, unit) = param_cell(v);
        let name = param_name(path, unit.as_deref());
        if !params.iter().any(|(n, _)| *n == name) {
            params.push((name, cell));
        }
    }
    let prominence = metrics
        .prominence
        .as_ref()
        .and_then(|q| q.finite_si(Dimension::Pressure).ok())
        .unwrap_or(DEFAULT_PROMINENCE);
    let t: Vec<f64> = o.samples.iter().map(|s| s.t).collect();
    let p: Vec<f64> = o.samples.iter().map(|s| s.p_inj).collect();
    // The injection pressure's prominent peaks, none if a sample is not finite.
    let water_peaks = if p.iter().all(|v| v.is_finite()) {
        peaks(&t, &p, prominence)
    } else {
        Vec::new()
    };
    let (p1, p2) = (water_peaks.first(), water_peaks.get(1));
    let mut m: Vec<(String, Cell)> = vec![
        ("peak1_mpa".into(), opt(p1.map(|k| k.value / 1e6))),
        ("peak1_time_s".into(), opt(p1.map(|k| k.t))),
        ("peak2_mpa".into(), opt(p2.map(|k| k.value / 1e6))),
        ("peak2_time_s".into(), opt(p2.map(|k| k.t))),
        (
            "excess1_mpa".into(),
            opt(p1.map(|k| (k.value - o.pw0 - o.least_stress) / 1e6)),
        ),
    ];
    // The zone's mean gas pressure over the samples that have it (two-phase runs).
    let (tg, pg): (Vec<f64>, Vec<f64>) = o.samples.iter().filter_map(|s| s.pg_inj.map(|p| (s.t, p))).unzip();
    if o.two_phase {
        // Its peaks (Sect. 6.2: the zone's failure, then the propagation peak).
        let (g1, g2) = if !pg.is_empty() && pg.iter().all(|v| v.is_finite()) {
            first_two(&tg, &pg, prominence)
        } else {
            (None, None)
        };
        m.extend([
            ("pg_peak1_mpa".into(), opt(g1.as_ref().map(|k| k.value / 1e6))),
            ("pg_peak1_time_s".into(), opt(g1.as_ref().map(|k| k.t))),
            ("pg_peak2_mpa".into(), opt(g2.as_ref().map(|k| k.value / 1e6))),
            ("pg_peak2_time_s".into(), opt(g2.as_ref().map(|k| k.t))),
            ("pg_inj_mpa_end".into(), opt(pg.last().map(|p| p / 1e6))),
        ]);
    }
    let fail = failure(&o.samples);
    let prop = fail.and_then(|f| propagation_peak(&water_peaks, f.t));
    m.extend([
        ("p_fail_mpa".into(), opt(fail.map(|s| s.p_inj / 1e6))),
        ("p_fail_time_s".into(), opt(fail.map(|s| s.t))),
        (
            "excess_fail_mpa".into(),
            opt(fail.map(|s| (s.p_inj - o.pw0 - o.least_stress) / 1e6)),
        ),
        ("p_prop_mpa".into(), opt(prop.map(|k| k.value / 1e6))),
        ("p_prop_time_s".into(), opt(prop.map(|k| k.t))),
        ("p_inj_mpa_end".into(), opt(o.samples.last().map(|s| s.p_inj / 1e6))),
        (
            "fracture_length_mm".into(),
            opt(o.samples.last().map(|s| s.fracture_length * 1e3)),
        ),
    ]);
    let times: Vec<f64> = metrics
        .times
        .iter()
        .filter_map(|q| q.finite_si(Dimension::Time).ok())
        .collect();
    // The sample at each requested time (the steps land on them; a case run without the
    // landings gives the last sample before), none if the case stopped before it.
    let at = |time: f64| -> Option<&crate::case::Sample> {
        if o.samples.last().is_none_or(|s| s.t < time * (1.0 - 1e-9)) {
            return None;
        }
        o.samples.iter().rev().find(|s| s.t <= time * (1.0 + 1e-9))
    };
    for &tq in &times {
        let label = time_label(tq);
        let s = at(tq);
        m.push((
            format!("fracture_length_mm_at_{label}"),
            opt(s.map(|s| s.fracture_length * 1e3)),
        ));
        m.push((format!("p_inj_mpa_at_{label}"), opt(s.map(|s| s.p_inj / 1e6))));
        if o.two_phase {
            m.push((
                format!("pg_inj_mpa_at_{label}"),
                opt(s.and_then(|s| s.pg_inj).map(|p| p / 1e6)),
            ));
        }
    }
    m.push(("fracture_angle_deg".into(), opt(o.fracture.map(|f| f.angle_deg))));
    m.push((
        "orientation".into(),
        Cell::Text(orientation(o.fracture.as_ref()).into()),
    ));
    m.push(("boundary_reached_s".into(), opt(o.boundary_reached)));
    m.push(("band_width_mm".into(), opt(o.fracture.map(|f| f.band_width * 1e3))));
    for (k, name) in o.monitor_names.iter().enumerate() {
        for &tq in &times {
            let s = at(tq);
            m.push((
                format!("{name}_pw_mpa_at_{}", time_label(tq)),
                opt(s.map(|s| s.monitors[k].pw / 1e6)),
            ));
            m.push((
                format!("{name}_uy_mm_at_{}", time_label(tq)),
                opt(s.map(|s| s.monitors[k].uy * 1e3)),
            ));
            m.push((
                format!("{name}_d_at_{}", time_label(tq)),
                opt(s.map(|s| s.monitors[k].d)),
            ));
            if o.two_phase {
                let gas = s.and_then(|s| s.monitors[k].gas);
                m.push((
                    format!("{name}_pg_mpa_at_{}", time_label(tq)),
                    opt(gas.map(|g| g.pg / 1e6)),
                ));
                m.push((format!("{name}_sw_at_{}", time_label(tq)), opt(gas.map(|g| g.s_w))));
            }
            m.push((
                format!("{name}_sv_mpa_at_{}", time_label(tq)),
                opt(s.and_then(|s| s.monitors[k].sigma_v).map(|v| v / 1e6)),
            ));
        }
    }
    for (name, cut) in &o.cuts {
        m.extend(cut.columns(name).into_iter().map(|(c, v)| (c, opt(v))));
    }
    m.push(("mass_error_max_water".into(), opt(o.mass_error_max_water)));
    if o.two_phase {
        m.push(("mass_error_max_gas".into(), opt(o.mass_error_max_gas)));
        for (fluid, inv) in [("water", o.inventory_water), ("gas", o.inventory_gas)] {
            m.push((
                format!("mass_inventory_error_max_{fluid}"),
                opt(inv.map(|i| i.max_relative_error)),
            ));
            m.push((format!("mass_inventory_gap_{fluid}_kg_per_m"), opt(inv.map(|i| i.gap))));
        }
        m.push(("pg_min_mpa".into(), opt(o.pg_min.map(|p| p / 1e6))));
        m.push(("pg_max_mpa".into(), opt(o.pg_max.map(|p| p / 1e6))));
        let pg_inj_max = pg.iter().copied().reduce(f64::max);
        m.push(("pg_inj_max_mpa".into(), opt(pg_inj_max.map(|p| p / 1e6))));
        let pi_inj_max = o.samples.iter().filter_map(|s| s.pi_inj).reduce(f64::max);
        m.push(("pi_inj_max_mpa".into(), opt(pi_inj_max.map(|p| p / 1e6))));
    }
    m.push(("steps".into(), Cell::Num(o.steps as f64)));
    m.push(("rejected_steps".into(), Cell::Num(o.rejected_steps as f64)));
    // Monolithic runs only (a staggered run's summary keeps its columns).
    let tm = &o.timings;
    if tm.monolithic_iterations + tm.fallback_steps > 0 {
        m.push(("fallback_steps".into(), Cell::Num(tm.fallback_steps as f64)));
        m.push(("coupled_newton".into(), Cell::Num(tm.monolithic_iterations as f64)));
        let lu = tm.monolithic_solver.n_numeric + tm.hm_solver.n_numeric + tm.pf_solver.n_numeric;
        m.push(("factorisations".into(), Cell::Num(lu as f64)));
    }
    m.push(("wall_s".into(), Cell::Num(o.wall_s)));
    let (status, message) = match &o.status {
        Status::Ok => ("ok".to_string(), String::new()),
        Status::Failed(msg) => ("failed".to_string(), msg.clone()),
        Status::Interrupted => (
            "interrupted".to_string(),
            format!("stopped at t = {} s", o.samples.last().map_or(0.0, |s| s.t)),
        ),
    };
    CaseRow {
        case: case.id.clone(),
        label: case.label.clone().unwrap_or_default(),
        params,
        status,
        message,
        metrics: m,
    }
}

/// The sample of highest injection pressure up to the first one whose largest phase field
/// reaches [`CRACKED`]: the pressure at which the injection zone fails. The paper calls it the
/// first peak (Sect. 6.1.1); when the dilation of the failed zone does not outpace the
/// injection, the pressure keeps rising past it and the failure is a shoulder, not a peak.
/// None when no sample reaches it.
pub fn failure(samples: &[Sample]) -> Option<&Sample> {
    let end = samples.iter().position(|s| s.max_d >= CRACKED)?;
    samples[..=end].iter().max_by(|a, b| a.p_inj.total_cmp(&b.p_inj))
}

/// The propagation peak (Sect. 6.1.1's second peak): the highest of the prominent `peaks`
/// after the injection zone's [`failure`] at `fail_t`. Unlike `peak1`/`peak2` it does not
/// depend on whether the failure shows as a peak or as a shoulder.
fn propagation_peak(peaks: &[Peak], fail_t: f64) -> Option<&Peak> {
    peaks
        .iter()
        .filter(|k| k.t > fail_t)
        .max_by(|a, b| a.value.total_cmp(&b.value))
}

/// Rebuilds a stored row from the case's time series (`monitor_names`, `samples`) with the
/// current metric definitions, so that a metric read from the time series (peaks, failure,
/// values at the metric times) needs no rerun. The values read from the fields (fracture
/// angle and band width, boundary reached), the status and the counts are the stored ones.
pub fn refresh(
    case: &ExpandedCase,
    stored: &CaseRow,
    monitor_names: Vec<String>,
    samples: Vec<Sample>,
    pw0: f64,
    least_stress: f64,
    metrics: &MetricsConfig,
) -> CaseRow {
    let num = |key: &str| {
        stored
            .metrics
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, c)| match c {
                Cell::Num(x) => Some(*x),
                _ => None,
            })
    };
    let inventory = |fluid: &str| {
        Some(InventoryOutcome {
            max_relative_error: num(&format!("mass_inventory_error_max_{fluid}"))?,
            gap: num(&format!("mass_inventory_gap_{fluid}_kg_per_m"))?,
        })
    };
    let fracture = num("fracture_angle_deg").map(|angle_deg| FractureShape {
        length: f64::NAN,
        angle_deg,
        band_width: num("band_width_mm").map_or(f64::NAN, |w| w * 1e-3),
        area: f64::NAN,
    });
    let outcome = CaseOutcome {
        status: if stored.status == "ok" {
            Status::Ok
        } else {
            Status::Failed(stored.message.clone())
        },
        samples,
        monitor_names,
        fracture,
        boundary_reached: num("boundary_reached_s"),
        pw0,
        least_stress,
        steps: num("steps").unwrap_or(0.0) as usize,
        rejected_steps: num("rejected_steps").unwrap_or(0.0) as usize,
        wall_s: num("wall_s").unwrap_or(f64::NAN),
        mass_error_max_water: num("mass_error_max_water"),
        mass_error_max_gas: num("mass_error_max_gas"),
        inventory_water: inventory("water"),
        inventory_gas: inventory("gas"),
        pg_min: num("pg_min_mpa").map(|p| p * 1e6),
        pg_max: num("pg_max_mpa").map(|p| p * 1e6),
        two_phase: stored.metrics.iter().any(|(k, _)| k == "mass_error_max_gas"),
        cuts: stored
            .metrics
            .iter()
            .filter_map(|(k, _)| k.strip_suffix("_crack_mm"))
            .map(|n| (n.to_string(), CutMetrics::from_columns(n, num)))
            .collect(),
        timings: Default::default(),
    };
    row(case, &outcome, metrics)
}

/// The summary DataFrame: `case`, `label`, parameters, `status`, metrics, `message`.
/// A column is numeric when every row's cell is a number or empty.
pub fn frame(rows: &[CaseRow]) -> PolarsResult<DataFrame> {
    let mut names: Vec<String> = vec!["case".into(), "label".into()];
    let push = |n: &String, names: &mut Vec<String>| {
        if !names.contains(n) {
            names.push(n.clone());
        }
    };
    for r in rows {
        for (n, _) in &r.params {
            push(n, &mut names);
        }
    }
    push(&"status".into(), &mut names);
    for r in rows {
        for (n, _) in &r.metrics {
            push(n, &mut names);
        }
    }
    push(&"message".into(), &mut names);
    let cell = |r: &CaseRow, n: &str| -> Cell {
        match n {
            "case" => Cell::Text(r.case.clone()),
            "label" => Cell::Text(r.label.clone()),
            "status" => Cell::Text(r.status.clone()),
            "message" => Cell::Text(r.message.clone()),
            _ => r
                .params
                .iter()
                .chain(&r.metrics)
                .find(|(k, _)| k == n)
                .map_or(Cell::Empty, |(_, c)| c.clone()),
        }
    };
    let mut cols = Vec::with_capacity(names.len());
    for n in &names {
        let cells: Vec<Cell> = rows.iter().map(|r| cell(r, n)).collect();
        let numeric = !matches!(n.as_str(), "case" | "label" | "status" | "message")
            && cells.iter().all(|c| matches!(c, Cell::Num(_) | Cell::Empty));
        let col = if numeric {
            let v: Vec<Option<f64>> = cells
                .iter()
                .map(|c| if let Cell::Num(x) = c { Some(*x) } else { None })
                .collect();
            Column::new(n.as_str().into(), v)
        } else {
            let v: Vec<Option<String>> = cells
                .iter()
                .map(|c| match c {
                    Cell::Text(s) => Some(s.clone()),
                    Cell::Num(x) => Some(format!("{x}")),
                    Cell::Empty => None,
                })
                .collect();
            Column::new(n.as_str().into(), v)
        };
        cols.push(col);
    }
    DataFrame::new(cols)
}

/// The summary's headline metrics, which `run` prints and `report.md` shows: the water
/// pressure's peaks, the gas pressure's (two-phase runs), the fracture's length and
/// orientation, and the effort.
pub const HEADLINE: [&str; 9] = [
    "peak1_mpa",
    "peak2_mpa",
    "pg_peak1_mpa",
    "pg_peak2_mpa",
    "fracture_length_mm",
    "orientation",
    "steps",
    "rejected_steps",
    "wall_s",
];

/// The swept parameters' columns of a summary table: those between `label` and `status`
/// (the order [`frame`] writes); none if either is missing.
pub fn parameter_columns(df: &DataFrame) -> Vec<String> {
    let names = df.get_column_names_str();
    let at = |n: &str| names.iter().position(|c| *c == n);
    match (at("label"), at("status")) {
        (Some(l), Some(s)) if l < s => names[l + 1..s].iter().map(|c| c.to_string()).collect(),
        _ => Vec::new(),
    }
}

/// A short text table of the summary: case, parameters, status and the [`HEADLINE`]
/// metrics (the gas-pressure peaks only when a case has them).
pub fn brief(rows: &[CaseRow]) -> String {
    let has_gas = rows.iter().any(|r| r.metrics.iter().any(|(k, _)| k == "pg_peak1_mpa"));
    let mut headers: Vec<String> = vec!["case".into()];
    for r in rows {
        for (n, _) in &r.params {
            if !headers.contains(n) {
                headers.push(n.clone());
            }
        }
    }
    headers.push("status".into());
    headers.extend(
        HEADLINE
            .iter()
            .filter(|h| has_gas || !h.starts_with("pg_"))
            .map(|s| s.to_string()),
    );
    let show = |c: Option<&Cell>| match c {
        Some(Cell::Num(x)) if *x == 0.0 || (1e-3..1e6).contains(&x.abs()) => format!("{x:.4}"),
        Some(Cell::Num(x)) => format!("{x:.4e}"),
        Some(Cell::Text(s)) => s.clone(),
        _ => String::new(),
    };
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            headers
                .iter()
                .map(|h| match h.as_str() {
                    "case" => r.case.clone(),
                    "status" => r.status.clone(),
                    _ => show(r.params.iter().chain(&r.metrics).find(|(k, _)| k == h).map(|(_, c)| c)),
                })
                .collect()
        })
        .collect();
    let h: Vec<&str> = headers.iter().map(|s| s.as_str()).collect();
    crate::report::table::text_table(&h, &body)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, p_mpa: f64, max_d: f64) -> Sample {
        Sample {
            t,
            p_inj: p_mpa * 1e6,
            pg_inj: None,
            pi_inj: None,
            max_d,
            fracture_length: 0.0,
            monitors: vec![],
        }
    }

    /// The zone cracks at t = 2 (6.6 MPa) while the pressure rises on to 6.9 MPa at t = 3.
    fn shoulder() -> Vec<Sample> {
        vec![
            sample(0.0, 1.0, 0.0),
            sample(1.0, 6.0, 0.3),
            sample(2.0, 6.6, 0.92),
            sample(3.0, 6.9, 0.99),
            sample(4.0, 6.7, 0.99),
        ]
    }

    #[test]
    fn failure_is_the_highest_pressure_until_the_zone_cracks() {
        // A first peak (4.8 at t = 2) before the crack at t = 4: the peak.
        let peak = [
            sample(0.0, 1.0, 0.0),
            sample(1.0, 4.0, 0.1),
            sample(2.0, 4.8, 0.5),
            sample(3.0, 4.5, 0.8),
            sample(4.0, 4.4, 0.95),
            sample(5.0, 6.0, 0.99),
        ];
        assert_eq!(failure(&peak).map(|s| s.t), Some(2.0));
        // A shoulder: the pressure keeps rising past the crack; the failure is the sample
        // that cracks, not the later maximum.
        let shoulder = shoulder();
        assert_eq!(failure(&shoulder).map(|s| s.t), Some(2.0));
        assert!(failure(&shoulder[..2]).is_none());
    }

    #[test]
    fn propagation_peak_is_the_highest_peak_after_the_failure() {
        let at = |s: &[Sample]| {
            let t: Vec<f64> = s.iter().map(|s| s.t).collect();
            let p: Vec<f64> = s.iter().map(|s| s.p_inj).collect();
            let all = peaks(&t, &p, 0.05e6);
            let fail_t = failure(s)?.t;
            propagation_peak(&all, fail_t).map(|k| (k.t, k.value / 1e6))
        };
        // The failure is a peak (4.8 at t = 2): the propagation peak is the highest later
        // one (4.7 at t = 6, not the first, 4.6 at t = 4), though lower than the failure.
        let peak = [
            sample(0.0, 1.0, 0.0),
            sample(1.0, 4.0, 0.1),
            sample(2.0, 4.8, 0.95),
            sample(3.0, 4.5, 0.99),
            sample(4.0, 4.6, 0.99),
            sample(5.0, 4.5, 0.99),
            sample(6.0, 4.7, 0.99),
            sample(7.0, 4.2, 0.99),
        ];
        assert_eq!(at(&peak), Some((6.0, 4.7)));
        // A shoulder: the first prominent peak is already the propagation peak.
        let shoulder = shoulder();
        assert_eq!(at(&shoulder), Some((3.0, 6.9)));
        // No failure, or no peak after it: none.
        assert_eq!(at(&shoulder[..2]), None);
        assert_eq!(at(&peak[..4]), None);
    }

    /// A two-phase row takes the gas pressure's first two prominent peaks and its last
    /// value; the water pressure's peaks stay in `peak1_mpa`.
    #[test]
    fn two_phase_rows_report_the_gas_pressure_peaks() {
        let gas = [(0.0, 1.05), (1.0, 7.2), (2.0, 6.8), (3.0, 8.3), (4.0, 7.7), (5.0, 7.9)];
        let samples: Vec<Sample> = gas
            .iter()
            .map(|&(t, pg)| Sample {
                pg_inj: Some(pg * 1e6),
                ..sample(t, 1.0 + t, 0.0)
            })
            .collect();
        let outcome = CaseOutcome {
            status: Status::Ok,
            samples,
            two_phase: true,
            ..CaseOutcome::failed_setup(String::new(), 0.0)
        };
        let case = ExpandedCase {
            id: "c".into(),
            label: None,
            parameters: vec![],
            config: serde_yaml::Value::Null,
        };
        let r = row(&case, &outcome, &MetricsConfig::default());
        let get = |k: &str| match r.metrics.iter().find(|(n, _)| n == k) {
            Some((_, Cell::Num(v))) => *v,
            other => panic!("{k}: {other:?}"),
        };
        assert_eq!((get("pg_peak1_mpa"), get("pg_peak1_time_s")), (7.2, 1.0));
        assert_eq!((get("pg_peak2_mpa"), get("pg_peak2_time_s")), (8.3, 3.0));
        assert_eq!(get("pg_inj_mpa_end"), 7.9);
    }

    #[test]
    fn the_brief_table_shows_gas_peaks_only_for_two_phase_cases() {
        let row = |gas: bool| CaseRow {
            case: "c".into(),
            label: String::new(),
            params: vec![],
            status: "ok".into(),
            message: String::new(),
            metrics: [("peak1_mpa", 3.4)]
                .into_iter()
                .chain(gas.then_some(("pg_peak1_mpa", 7.418)))
                .map(|(k, v)| (k.to_string(), Cell::Num(v)))
                .collect(),
        };
        let water = brief(&[row(false)]);
        assert!(
            water.contains("peak1_mpa") && !water.contains("pg_peak1_mpa"),
            "{water}"
        );
        let gas = brief(&[row(false), row(true)]);
        assert!(
            gas.contains("pg_peak1_mpa") && gas.contains("pg_peak2_mpa") && gas.contains("7.4180"),
            "{gas}"
        );
    }

    #[test]
    fn parameter_columns_lie_between_label_and_status() {
        let r = CaseRow {
            case: "c".into(),
            label: String::new(),
            params: vec![("sigma_v_mpa".into(), Cell::Num(3.0)), ("zeta".into(), Cell::Num(1.0))],
            status: "ok".into(),
            message: String::new(),
            metrics: vec![("peak1_mpa".into(), Cell::Num(3.4))],
        };
        assert_eq!(parameter_columns(&frame(&[r]).unwrap()), ["sigma_v_mpa", "zeta"]);
        assert!(parameter_columns(&df!("case" => ["c"]).unwrap()).is_empty());
    }

    #[test]
    fn parameter_columns_carry_the_unit() {
        assert_eq!(param_name("initial.sigma_v", Some("MPa")), "sigma_v_mpa");
        assert_eq!(
            param_name("boundaries.right.mechanical.stiffness", Some("GPa/m")),
            "stiffness_gpa_per_m"
        );
        assert_eq!(param_name("fracture.zeta", None), "zeta");
        assert_eq!(param_name("mesh.y[1].length", Some("mm")), "y1_length_mm");
        assert_eq!(time_label(2000.0), "2000s");
        assert_eq!(time_label(0.5), "0p5s");
    }
}
