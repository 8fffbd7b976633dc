//! A study's workflows: `run` (the cases, then the summary, checks, figures and the page
//! `report.md`), `collect` (the same from the per-case results in a folder, after sharded
//! runs), `check`, `plot` and `list`. These hold the one call each of [`runner::run_planned`] and
//! [`runner::collect_rows`].
//!
//! The folder's study copy (with its profile and provenance) always describes its
//! summary: `run` replaces it right after writing the summary (a sharded run, which
//! writes none, first removes a summary of another study), and writes it at the start
//! only into a folder without one, so that `collect` works after a killed first run.

use super::report::write_report;
use super::{create_dir, load_copy, load_study, read_table, write_table, Error, Result, StudyCopy};
use crate::report::checks;
use crate::run::{self as runner, summary, LoadedStudy, RunOptions};
use crate::say;
use polars::prelude::DataFrame;
use std::collections::HashMap;
use std::path::Path;

/// Runs the selected cases of the study at `path` into `opts.out` (default
/// `results/<study>[-<profile>]`), keeping a copy of the study there; unless sharded,
/// then writes the summary, evaluates the checks, draws the figures and writes report.md. A run stopped by
/// `opts.stop` writes the summary of what finished and returns [`Error::Interrupted`].
pub fn run_study(path: &Path, profile: Option<&str>, opts: RunOptions) -> Result<bool> {
    let study = load_study(path, profile)?;
    let copy = StudyCopy::read(path, profile)?;
    let out = opts.out.clone().unwrap_or_else(|| study.default_out());
    create_dir(&out)?;
    let sharded = opts.shard.is_some();
    if sharded && !copy.is_in(&out) {
        for stale in ["summary.csv", "checks.csv"] {
            remove_file(&out.join(stale))?;
        }
        copy.save(&out)?;
    } else if !out.join(super::STUDY_COPY).exists() {
        copy.save(&out)?;
    }
    let n = study.selected(&opts).len();
    say!(
        "{}: {} of {} cases, {} jobs, results in {}",
        study.file,
        n,
        study.cases.len(),
        opts.jobs,
        out.display()
    );
    let plan = runner::plan(&study, &opts, &out);
    if opts.resume {
        for id in &plan.changed {
            say!("case {id}: changed since its result (its case.yaml differs from the study); running it again");
        }
        let ids: Vec<&str> = plan.todo.iter().map(|&i| study.cases[i].expanded.id.as_str()).collect();
        say!(
            "resume: {} finished, running {}: {}",
            n - ids.len(),
            ids.len(),
            if ids.is_empty() { "none".into() } else { ids.join(", ") }
        );
    }
    let opts = RunOptions {
        out: Some(out.clone()),
        ..opts
    };
    runner::run_planned(&study, &opts, &plan)?;
    if sharded {
        say!(
            "shard done; merge the shards with `bentofrac collect {}`",
            out.display()
        );
        return Ok(true);
    }
    let (rows, df) = write_summary(&study, &out)?;
    copy.save(&out)?;
    if opts.stop.is_set() {
        let unfinished: Vec<String> = plan
            .todo
            .iter()
            .map(|&i| study.cases[i].expanded.id.clone())
            .filter(|id| !rows.iter().any(|r| r.case == *id && r.status != "interrupted"))
            .collect();
        if !unfinished.is_empty() {
            say!("{}", summary::brief(&rows));
            return Err(Error::Interrupted { out, unfinished });
        }
    }
    conclude(&study, &out, &rows, &df)
}

/// Removes `path` if it exists.
fn remove_file(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(super::io_err(path, e)),
        _ => Ok(()),
    }
}

/// Writes summary.csv from every current case result in `out`; returns its rows and table.
fn write_summary(study: &LoadedStudy, out: &Path) -> Result<(Vec<summary::CaseRow>, DataFrame)> {
    let rows = runner::collect_rows(study, out);
    let path = out.join("summary.csv");
    let mut df = summary::frame(&rows).map_err(|source| Error::Polars {
        path: path.clone(),
        source,
    })?;
    write_table(&mut df, &path)?;
    Ok((rows, df))
}

/// Writes summary.csv from every current case result in `out`, prints it, evaluates the
/// checks, draws the figures and writes report.md; true when every case has a good result
/// and no check fails.
pub fn summarise_and_check(study: &LoadedStudy, out: &Path) -> Result<bool> {
    let (rows, df) = write_summary(study, out)?;
    conclude(study, out, &rows, &df)
}

/// Prints the summary `rows`, evaluates the checks on `df`, draws the figures, then writes
/// report.md from all three; true when every case has a good result and no check fails.
fn conclude(study: &LoadedStudy, out: &Path, rows: &[summary::CaseRow], df: &DataFrame) -> Result<bool> {
    let missing: Vec<&str> = study
        .cases
        .iter()
        .map(|c| c.expanded.id.as_str())
        .filter(|id| !rows.iter().any(|r| r.case == *id))
        .collect();
    say!("{}", summary::brief(rows));
    let failed: Vec<&summary::CaseRow> = rows.iter().filter(|r| r.status != "ok").collect();
    for r in &failed {
        say!("case {} {}: {}", r.case, r.status.to_uppercase(), r.message);
    }
    if !missing.is_empty() {
        say!("no result yet for: {}", missing.join(", "));
    }
    let ok_checks = run_checks(study, out, df)?;
    plot(study, out)?;
    write_report(out, Some(study))?;
    Ok(ok_checks && failed.is_empty() && missing.is_empty())
}

/// Evaluates the study's checks on the summary `df` and the cases' time series in `out`,
/// prints them and writes checks.csv; true when none fails (known deviations do not), or
/// none are declared.
pub fn run_checks(study: &LoadedStudy, out: &Path, df: &DataFrame) -> Result<bool> {
    for why in &study.skipped_checks {
        say!("skipped in this profile: {why}");
    }
    if study.checks.is_empty() {
        say!("no checks declared");
        return Ok(true);
    }
    let mut series = HashMap::new();
    for id in study.cases.iter().map(|c| &c.expanded.id) {
        let p = out.join(id).join("timeseries.csv");
        if p.exists() {
            series.insert(id.clone(), read_table(&p)?);
        }
    }
    let results = runner::evaluate_checks(study, df, &series)?;
    say!("{}", checks::print_table(&results));
    let mut table = checks::results_frame(&results);
    write_table(&mut table, &out.join("checks.csv"))?;
    Ok(results.iter().all(|r| r.status != checks::CheckStatus::Fail))
}

/// Draws the study's figures into `out/plots/` and names them.
pub fn plot(study: &LoadedStudy, out: &Path) -> Result<()> {
    let written = runner::plots::study_plots(out, &study.cases)?;
    say!(
        "figures: {}",
        if written.is_empty() {
            "none".into()
        } else {
            written.join(", ")
        }
    );
    Ok(())
}

/// `plot`: (re)draws the figures of the results folder `dir`.
pub fn plot_dir(dir: &Path) -> Result<bool> {
    plot(&load_copy(dir)?, dir)?;
    Ok(true)
}

/// `check`: re-evaluates the checks of the results folder `dir` on its summary.csv.
pub fn check_dir(dir: &Path) -> Result<bool> {
    let study = load_copy(dir)?;
    let df = read_table(&dir.join("summary.csv"))?;
    run_checks(&study, dir, &df)
}

/// `collect`: merges the per-case results in `dir` (of sharded runs) as `run` does at its end.
pub fn collect(dir: &Path) -> Result<bool> {
    let study = load_copy(dir)?;
    summarise_and_check(&study, dir)
}

/// `list`: prints the study's expanded case matrix and each case's parameters.
pub fn list(path: &Path, profile: Option<&str>) -> Result<bool> {
    let study = load_study(path, profile)?;
    say!(
        "{}: {} cases{}",
        study.file,
        study.cases.len(),
        profile.map(|p| format!(" (profile {p})")).unwrap_or_default()
    );
    for c in study.cases.iter().map(|c| &c.expanded) {
        let params: Vec<String> = c
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} = {}", runner::show_value(v)))
            .collect();
        say!("  {:<32} {}", c.id, params.join(", "));
    }
    Ok(true)
}
