//! Files people open: ParaView fields and CSV tables, all written atomically.

pub mod atomic;
pub mod fields;
pub mod read;
pub mod read_vtu;
pub mod vtu;

use std::io;
use std::path::Path;

/// Writes rows as CSV (header first) atomically: built in memory, then [`atomic::write_atomic`].
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(r)?;
    }
    let bytes = w.into_inner().map_err(|e| io::Error::other(e.to_string()))?;
    atomic::write_atomic(path, &bytes)
}
