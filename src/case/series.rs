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
    /// Mean gas pressure over the injection zones (two-phase runs), Pa.
    pub pg_inj: Option<f64>,
    /// Mean pore pressure π = p_g − S_w p_c the solid carries over the injection zones
    /// (two-phase runs; `None` when read from a series written without it), Pa.
    pub pi_inj: Option<f64>,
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
    /// Gas pressure, Pa, and water saturation (two-phase runs).
    pub gas: Option<GasValue>,
    /// Total vertical stress, compression positive like `initial.sigma_v` (the mean over
    /// the elements at the node), Pa; `None` when read from a series written without it.
    pub sigma_v: Option<f64>,
}

/// The two-phase values at a monitor point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasValue {
    pub pg: f64,
    pub s_w: f64,
}

/// A time as it appears in column and file names: `2000s`, `12p5s`.
pub fn time_label(t: f64) -> String {
    format!("{}s", format!("{t}").replace('.', "p"))
}

/// The leading columns of `timeseries.csv`; each monitor adds `<name>_pw_mpa`,
/// `<name>_uy_mm`, `<name>_d` and `<name>_sv_mpa`. A two-phase run adds `pg_inj_mpa` after
/// these four, then `pi_inj_mpa`, and `<name>_pg_mpa`, `<name>_sw` to each monitor before
/// `<name>_sv_mpa`. Series written before `pi_inj_mpa` and `<name>_sv_mpa` existed are
/// read without them.
pub const SERIES_COLUMNS: [&str; 4] = ["t_s", "p_inj_mpa", "max_d", "fracture_length_mm"];
const PG_INJ: &str = "pg_inj_mpa";
const PI_INJ: &str = "pi_inj_mpa";

/// The columns of a monitor.
fn monitor_columns(m: &str, two_phase: bool, stress: bool) -> Vec<String> {
    let mut c = vec![format!("{m}_pw_mpa"), format!("{m}_uy_mm"), format!("{m}_d")];
    if two_phase {
        c.extend([format!("{m}_pg_mpa"), format!("{m}_sw")]);
    }
    if stress {
        c.push(format!("{m}_sv_mpa"));
    }
    c
}

/// The columns of `timeseries.csv` for the given monitors.
pub fn series_columns(monitor_names: &[String], two_phase: bool) -> Vec<String> {
    let mut header: Vec<String> = SERIES_COLUMNS.iter().map(|c| c.to_string()).collect();
    if two_phase {
        header.extend([PG_INJ.into(), PI_INJ.into()]);
    }
    for m in monitor_names {
        header.extend(monitor_columns(m, two_phase, true));
    }
    header
}

/// Reads a `timeseries.csv` as written by a run: the monitor names and the samples, in SI
/// units. An error names the file and what is wrong with it.
pub fn read_timeseries(path: &Path) -> Result<(Vec<String>, Vec<Sample>), ReadError> {
    let (header, records) = read_table(path)?;
    let two_phase = header.get(SERIES_COLUMNS.len()).is_some_and(|c| c == PG_INJ);
    let with_pi = two_phase && header.get(SERIES_COLUMNS.len() + 1).is_some_and(|c| c == PI_INJ);
    let n = SERIES_COLUMNS.len() + usize::from(two_phase) + usize::from(with_pi);
    let stress = header.iter().any(|c| c.ends_with("_sv_mpa"));
    let per = if two_phase { 5 } else { 3 } + usize::from(stress);
    if header.len() < n || header[..4] != SERIES_COLUMNS || !(header.len() - n).is_multiple_of(per) {
        return Err(ReadError::content(
            path,
            format!("unexpected header {}", header.join(",")),
        ));
    }
    let mut names = Vec::new();
    for cols in header[n..].chunks(per) {
        let name = cols[0]
            .strip_suffix("_pw_mpa")
            .filter(|m| monitor_columns(m, two_phase, stress) == cols)
            .ok_or_else(|| ReadError::content(path, format!("unexpected monitor columns {}", cols.join(","))))?;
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
            pg_inj: two_phase.then(|| v[4] * 1e6),
            pi_inj: with_pi.then(|| v[5] * 1e6),
            max_d: v[2],
            fracture_length: v[3] * 1e-3,
            monitors: v[n..]
                .chunks(per)
                .map(|m| MonitorValue {
                    pw: m[0] * 1e6,
                    uy: m[1] * 1e-3,
                    d: m[2],
                    gas: two_phase.then(|| GasValue {
                        pg: m[3] * 1e6,
                        s_w: m[4],
                    }),
                    sigma_v: stress.then(|| m[per - 1] * 1e6),
                })
                .collect(),
        });
    }
    Ok((names, samples))
}

/// Writes `timeseries.csv` (atomically).
pub fn write_timeseries(monitor_names: &[String], samples: &[Sample], path: &Path) -> std::io::Result<()> {
    let two_phase = samples.first().is_some_and(|s| s.pg_inj.is_some());
    let header = series_columns(monitor_names, two_phase);
    let rows: Vec<Vec<String>> = samples
        .iter()
        .map(|s| {
            let mut r = vec![
                format!("{}", s.t),
                format!("{}", s.p_inj / 1e6),
                format!("{}", s.max_d),
                format!("{}", s.fracture_length * 1e3),
            ];
            if two_phase {
                r.push(format!("{}", s.pg_inj.unwrap_or(f64::NAN) / 1e6));
                r.push(format!("{}", s.pi_inj.unwrap_or(f64::NAN) / 1e6));
            }
            for m in &s.monitors {
                r.push(format!("{}", m.pw / 1e6));
                r.push(format!("{}", m.uy * 1e3));
                r.push(format!("{}", m.d));
                if two_phase {
                    let g = m.gas.unwrap_or(GasValue {
                        pg: f64::NAN,
                        s_w: f64::NAN,
                    });
                    r.push(format!("{}", g.pg / 1e6));
                    r.push(format!("{}", g.s_w));
                }
                r.push(format!("{}", m.sigma_v.unwrap_or(f64::NAN) / 1e6));
            }
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(path, &h, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("bentofrac-series-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("timeseries.csv")
    }

    /// What a run writes reads back the same (values in binary-exact decimal here).
    #[test]
    fn two_phase_series_round_trips() {
        let s = Sample {
            t: 2.5,
            p_inj: 1.5e6,
            pg_inj: Some(8.25e6),
            pi_inj: Some(8.0e6),
            max_d: 0.5,
            fracture_length: 0.00375,
            monitors: vec![MonitorValue {
                pw: 1.25e6,
                uy: 0.0005,
                d: 0.0,
                gas: Some(GasValue { pg: 1.5e6, s_w: 0.75 }),
                sigma_v: Some(6.75e6),
            }],
        };
        let path = scratch("round");
        write_timeseries(&["A".into()], std::slice::from_ref(&s), &path).unwrap();
        let (names, back) = read_timeseries(&path).unwrap();
        assert_eq!(names, ["A"]);
        assert_eq!(back, [s]);
    }

    /// A two-phase series written before `pi_inj_mpa` and `<m>_sv_mpa` existed still reads.
    #[test]
    fn series_without_pore_pressure_and_stress_read() {
        let path = scratch("old");
        let text = "t_s,p_inj_mpa,max_d,fracture_length_mm,pg_inj_mpa,A_pw_mpa,A_uy_mm,A_d,A_pg_mpa,A_sw\n\
                    0,1,0,0,1.05,1,0,0,1.05,0.5\n";
        std::fs::write(&path, text).unwrap();
        let (names, back) = read_timeseries(&path).unwrap();
        assert_eq!(names, ["A"]);
        assert_eq!((back[0].pg_inj, back[0].pi_inj), (Some(1.05e6), None));
        let m = back[0].monitors[0];
        assert_eq!((m.gas.map(|g| g.s_w), m.sigma_v), (Some(0.5), None));
    }
}
