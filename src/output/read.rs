//! Reading back the CSV files this program writes (time series, profiles, nodal states),
//! with errors that name the file.

use std::path::{Path, PathBuf};

/// A file written by a run that cannot be read back.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{}", path.display())]
    Csv { path: PathBuf, source: csv::Error },
    /// Readable, but not what this program writes there.
    #[error("{}: {message}", path.display())]
    Content { path: PathBuf, message: String },
}

impl ReadError {
    pub fn csv(path: &Path) -> impl Fn(csv::Error) -> ReadError + '_ {
        |source| ReadError::Csv {
            path: path.to_path_buf(),
            source,
        }
    }

    pub fn content(path: &Path, message: impl Into<String>) -> ReadError {
        ReadError::Content {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

/// A CSV file's header and records.
pub fn read_table(path: &Path) -> Result<(Vec<String>, Vec<csv::StringRecord>), ReadError> {
    let mut r = csv::Reader::from_path(path).map_err(ReadError::csv(path))?;
    let header = r
        .headers()
        .map_err(ReadError::csv(path))?
        .iter()
        .map(str::to_string)
        .collect();
    let records = r
        .records()
        .collect::<Result<Vec<_>, _>>()
        .map_err(ReadError::csv(path))?;
    Ok((header, records))
}
