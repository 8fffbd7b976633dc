//! CSV input/output of summary tables and small helpers shared by the report modules
//! (cell extraction from polars columns, number formatting, plain-text tables).

use std::io;
use std::path::Path;

use polars::prelude::*;

use crate::output::atomic::write_atomic;

/// Reads a CSV file with a header row. The schema is inferred from *all* rows, so a column whose first
/// values look like integers but later holds floats (or is empty for the first cases) is typed correctly.
pub fn read_csv(path: &Path) -> PolarsResult<DataFrame> {
    CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(None)
        .try_into_reader_with_file_path(Some(path.to_path_buf()))?
        .finish()
}

/// Writes `df` as CSV (with header) atomically: the table is built in memory and written with
/// [`write_atomic`], so readers never see a half-written table and a crash leaves the previous
/// file intact.
pub fn write_csv_atomic(df: &mut DataFrame, path: &Path) -> io::Result<()> {
    let mut bytes = Vec::new();
    CsvWriter::new(&mut bytes)
        .include_header(true)
        .finish(df)
        .map_err(io::Error::other)?;
    write_atomic(path, &bytes)
}

/// One table cell, reduced to what the report modules compare: null, number or text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cell {
    Null,
    Num(f64),
    Str(String),
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cell::Null => write!(f, "null"),
            Cell::Num(x) => write!(f, "{x}"),
            Cell::Str(s) => write!(f, "{s}"),
        }
    }
}

/// Cells of a column: integer and float columns become numbers, everything else (strings, booleans, ...)
/// its string form.
pub(crate) fn cells(col: &Column) -> PolarsResult<Vec<Cell>> {
    if col.dtype().is_primitive_numeric() {
        let c = col.cast(&DataType::Float64)?;
        Ok(c.f64()?.into_iter().map(|v| v.map_or(Cell::Null, Cell::Num)).collect())
    } else {
        let c = col.cast(&DataType::String)?;
        Ok(c.str()?
            .into_iter()
            .map(|v| v.map_or(Cell::Null, |s| Cell::Str(s.to_string())))
            .collect())
    }
}

/// String values of a column (any type cast to string; nulls become empty strings).
pub(crate) fn strings(col: &Column) -> PolarsResult<Vec<String>> {
    let c = col.cast(&DataType::String)?;
    Ok(c.str()?.into_iter().map(|v| v.unwrap_or("").to_string()).collect())
}

/// Compact human formatting of a number: up to 6 significant decimals, scientific for very large/small.
pub(crate) fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.4e}")
    }
}

/// Left-aligned plain-text table with a dashed rule under the header. Widths count characters,
/// so symbols such as `±` or `≥` do not break the alignment.
pub fn text_table(headers: &[&str], rows: &[Vec<String>]) -> String {
    let mut width: Vec<usize> = headers.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        let mut s = String::new();
        for (i, (c, w)) in cells.iter().zip(&width).enumerate() {
            if i > 0 {
                s.push_str("  ");
            }
            s.push_str(c);
            if i + 1 < width.len() {
                s.extend(std::iter::repeat_n(' ', w - c.chars().count()));
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(headers.to_vec());
    out += &line(
        width
            .iter()
            .map(|&w| "-".repeat(w))
            .collect::<Vec<_>>()
            .iter()
            .map(|s| s.as_str())
            .collect(),
    );
    for r in rows {
        out += &line(r.iter().map(|s| s.as_str()).collect());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;
    use std::path::PathBuf;

    fn tmp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("report-table-{tag}-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn csv_roundtrip_is_atomic_and_typed() {
        let dir = tmp_dir("roundtrip");
        let path = dir.join("summary.csv");
        let mut df = df!(
            "case" => ["a", "b"],
            "sigma0_mpa" => [1.0, 2.5],
            "peak1_mpa" => [Some(2.1), None],
            "status" => ["ok", "failed"],
        )
        .unwrap();
        write_csv_atomic(&mut df, &path).unwrap();
        // overwrite: the rename must replace the existing file
        write_csv_atomic(&mut df, &path).unwrap();
        let back = read_csv(&path).unwrap();
        assert!(back.equals_missing(&df), "{back}");
        let leftovers: Vec<_> = fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(leftovers, vec![std::ffi::OsString::from("summary.csv")]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn write_into_missing_folder_fails_cleanly() {
        let dir = tmp_dir("missing");
        let path = dir.join("no/such/folder/x.csv");
        let mut df = df!("case" => ["a"]).unwrap();
        assert!(write_csv_atomic(&mut df, &path).is_err());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn infers_float_from_all_rows() {
        let dir = tmp_dir("infer");
        let path = dir.join("s.csv");
        let mut body = String::from("case,x\n");
        for i in 0..150 {
            body += &format!("c{i},{i}\n");
        }
        body += "last,0.5\n";
        fs::write(&path, body).unwrap();
        let df = read_csv(&path).unwrap();
        assert_eq!(df.column("x").unwrap().dtype(), &DataType::Float64);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn table_and_number_formatting() {
        let t = text_table(
            &["a", "bb"],
            &[vec!["x±1".into(), "y".into()], vec!["long".into(), "z".into()]],
        );
        assert_eq!(t, "a     bb\n----  --\nx±1   y\nlong  z\n");
        assert_eq!(fmt_num(1.0), "1");
        assert_eq!(fmt_num(0.15), "0.15");
        assert_eq!(fmt_num(-2.5e-7), "-2.5000e-7");
        assert_eq!(fmt_num(f64::NAN), "NaN");
    }
}
