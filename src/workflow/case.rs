//! `run-case`: one case file (such as a case's case.yaml) run into a folder, with its
//! progress on stderr. This holds the one call each of [`validate`] and [`case::run`].

use super::{create_dir, io_err, Error, Result};
use crate::case::{self, Status};
use crate::say;
use crate::study::{schema::CaseConfig, validate::validate};
use std::path::Path;

/// Reads and checks the case file at `path`, runs it into `out` single-threaded; true
/// when it reaches its end time.
pub fn run_case(path: &Path, out: &Path) -> Result<bool> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let config: CaseConfig = serde_yaml::from_str(&text).map_err(|source| Error::Yaml {
        path: path.to_path_buf(),
        source,
    })?;
    let spec = validate(&config).map_err(|source| Error::Case {
        path: path.to_path_buf(),
        source,
    })?;
    create_dir(out)?;
    faer::set_global_parallelism(faer::Par::Seq);
    let o = case::run(
        &spec,
        out,
        &[],
        |p| {
            eprint!("\rt = {:.4e} / {:.4e} s, dt {:.2e} s   ", p.t, p.end, p.dt);
        },
        &|| false,
    );
    eprintln!();
    match o.status {
        Status::Ok => {
            say!(
                "{}: {} steps ({} rejected) in {:.1} s; results in {}",
                path.display(),
                o.steps,
                o.rejected_steps,
                o.wall_s,
                out.display()
            );
            Ok(true)
        }
        Status::Failed(m) => {
            say!("{}: FAILED: {m}", path.display());
            Ok(false)
        }
        Status::Interrupted => {
            say!("{}: interrupted", path.display());
            Ok(false)
        }
    }
}
