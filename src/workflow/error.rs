//! The workflow's error: what went wrong, with the file it concerns and the underlying
//! error as its source, so that the caller can print the whole chain.

pub use crate::chain::Chain;
use crate::run::plots::FigureError;
use crate::run::StudyError;
use crate::study::validate::CaseErrors;
use polars::prelude::PolarsError;
use std::path::PathBuf;

/// Bad input or failed I/O in a workflow, or a run stopped by Ctrl-C (a failed check or
/// case is `Ok(false)`, not this).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file or folder that could not be read, written or created.
    #[error("{path}")]
    Io { path: PathBuf, source: std::io::Error },
    /// A study that does not load or run.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A case file that is not valid YAML for a case.
    #[error("{path}")]
    Yaml { path: PathBuf, source: serde_yaml::Error },
    /// A case file with values that cannot be used.
    #[error("{path}")]
    Case { path: PathBuf, source: CaseErrors },
    /// A file the workflow needs that the folder does not have.
    #[error("{}: no such file ({needed})", path.display())]
    Missing { path: PathBuf, needed: &'static str },
    /// A table that could not be read or built.
    #[error("{path}")]
    Polars { path: PathBuf, source: PolarsError },
    /// The figures could not be drawn.
    #[error("figures")]
    Plot(#[from] FigureError),
    /// A benchmarked case that could not be loaded or did not finish.
    #[error("bench: {0}")]
    Bench(String),
    /// The run was stopped by a signal; the summary holds what finished.
    #[error(
        "interrupted: {} case(s) unfinished ({}); `--resume --out {}` runs them",
        unfinished.len(),
        unfinished.join(", "),
        out.display()
    )]
    Interrupted { out: PathBuf, unfinished: Vec<String> },
}

/// Result of a workflow.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// The process exit code: 130 for an interrupted run, else 2 (bad input or I/O).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Interrupted { .. } => crate::run::interrupt::EXIT_INTERRUPTED,
            _ => 2,
        }
    }

    /// The error and its causes on one line: `outer: cause: cause`.
    pub fn chain(&self) -> Chain<'_> {
        Chain(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_names_the_file_then_the_cause() {
        let e = Error::Io {
            path: "out/summary.csv".into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        };
        assert_eq!(e.chain().to_string(), "out/summary.csv: gone");
        let e = Error::from(StudyError::Read {
            file: "s.yaml".into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        });
        assert_eq!(e.chain().to_string(), "s.yaml: cannot read: gone");
    }
}
