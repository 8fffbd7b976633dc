//! `run-case`: one case file (such as a case's case.yaml) run into a folder, with its
//! progress on stderr. This holds the one call each of [`validate`] and [`case::run`].

use super::{create_dir, io_err, Error, Result};
use crate::case::{self, Status};
use crate::run::StopFlag;
use crate::say;
use crate::study::{schema::CaseConfig, validate::validate};
use std::path::Path;

/// Reads and checks the case file at `path`, runs it into `out` single-threaded (with
/// `resume`, from the checkpoint in `out` if it has one of this case file); true when it
/// reaches its end time. `stop` ends it between steps (Ctrl-C, SIGTERM), with a checkpoint.
pub fn run_case(path: &Path, out: &Path, resume: bool, stop: &StopFlag) -> Result<bool> {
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
    // The fingerprint of the case as the runner writes its case.yaml, so that a case's
    // checkpoint serves both.
    let yaml = serde_yaml::to_string(&config).map_err(|source| Error::Yaml {
        path: path.to_path_buf(),
        source,
    })?;
    let checkpoints = case::Checkpointing::new(out, case::checkpoint::fingerprint(&yaml), resume);
    if let Some(line) = checkpoints
        .describe()
        .filter(|_| spec.outputs.checkpoint_every.is_some())
    {
        say!("{}: {line}", path.display());
    }
    let o = case::run(
        &spec,
        out,
        &[],
        Some(checkpoints),
        |p| {
            eprint!("\rt = {:.4e} / {:.4e} s, dt {:.2e} s   ", p.t, p.end, p.dt);
        },
        &|| stop.is_set(),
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
            say!(
                "{}: interrupted at t = {:.6e} s",
                path.display(),
                o.samples.last().map_or(0.0, |s| s.t)
            );
            Err(Error::Interrupted {
                out: out.to_path_buf(),
                unfinished: vec![path.display().to_string()],
            })
        }
    }
}
