//! A case's time series: one sample per accepted step (the injection pressure, the
//! largest phase field, the fracture length, the monitors), and `timeseries.csv`, which a
//! run writes and `collect` reads back.

use crate::output::read::{read_table, ReadError};
use crate::output::write_csv;
use std::path::Path;

/// One sample of the time series.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// Mean water pressure over the injection zones, Pa.
    pub p_inj: f64,
    pub max_d: f64,
    pub fracture_length: f64,
    /// Monitor values in the order of the case's monitors.
    pub monitors: Vec<MonitorValue>,
}

/// Nodal values at a monitor point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorValue {
    /// Water pressure, Pa.
    pub pw: f64,
    /// Vertical displacement, m.
    pub uy: f64,
    pub d: f64,
}

/// A time as it appears in column and file names: `2000s`, `12p5s`.
pub fn time_label(t: f64) -> String {
    format!("{}s", format!("{t}").replace('.', "p"))
}

/// The leading columns of `timeseries.csv`; each monitor adds `<name>_pw_mpa`,
/// `<name>_uy_mm` and `<name>_d`.
pub const SERIES_COLUMNS: [&str; 4] = ["t_s", "p_inj_mpa", "max_d", "fracture_length_mm"];

/// The columns of `timeseries.csv` for the given monitors.
pub fn series_columns(monitor_names: &[String]) -> Vec<String> {
    let mut header: Vec<String> = SERIES_COLUMNS.iter().map(|c| c.to_string()).collect();
    for m in monitor_names {
        header.push(format!("{m}_pw_mpa"));
        header.push(format!("{m}_uy_mm"));
        header.push(format!("{m}_d"));
    }
    header
}

/// Reads a `timeseries.csv` as written by a run: the monitor names and the samples, in SI
/// units. An error names the file and what is wrong with it.
pub fn read_timeseries(path: &Path) -> Result<(Vec<String>, Vec<Sample>), ReadError> {
    let (header, records) = read_table(path)?;
    let n = SERIES_COLUMNS.len();
    if header.len() < n || header[..n] != SERIES_COLUMNS || !(header.len() - n).is_multiple_of(3) {
        return Err(ReadError::content(
            path,
            format!("unexpected header {}", header.join(",")),
        ));
    }
    let mut names = Vec::new();
    for triple in header[n..].chunks(3) {
        let name = triple[0]
            .strip_suffix("_pw_mpa")
            .filter(|m| triple[1] == format!("{m}_uy_mm") && triple[2] == format!("{m}_d"))
            .ok_or_else(|| ReadError::content(path, format!("unexpected monitor columns {}", triple.join(","))))?;
        names.push(name.to_string());
    }
    let mut samples = Vec::new();
    for (i, record) in records.iter().enumerate() {
        let v = record
            .iter()
            .map(|x| x.parse::<f64>())
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| ReadError::content(path, format!("row {}: {e}", i + 2)))?;
        if v.len() != header.len() {
            let message = format!("row {}: {} values for {} columns", i + 2, v.len(), header.len());
            return Err(ReadError::content(path, message));
        }
        samples.push(Sample {
            t: v[0],
            p_inj: v[1] * 1e6,
            max_d: v[2],
            fracture_length: v[3] * 1e-3,
            monitors: v[n..]
                .chunks(3)
                .map(|m| MonitorValue {
                    pw: m[0] * 1e6,
                    uy: m[1] * 1e-3,
                    d: m[2],
                })
                .collect(),
        });
    }
    Ok((names, samples))
}

/// Writes `timeseries.csv` (atomically).
pub fn write_timeseries(monitor_names: &[String], samples: &[Sample], path: &Path) -> std::io::Result<()> {
    let header = series_columns(monitor_names);
    let rows: Vec<Vec<String>> = samples
        .iter()
        .map(|s| {
            let mut r = vec![
                format!("{}", s.t),
                format!("{}", s.p_inj / 1e6),
                format!("{}", s.max_d),
                format!("{}", s.fracture_length * 1e3),
            ];
            for m in &s.monitors {
                r.push(format!("{}", m.pw / 1e6));
                r.push(format!("{}", m.uy * 1e3));
                r.push(format!("{}", m.d));
            }
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(path, &h, &rows)
}
