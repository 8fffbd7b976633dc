//! `report`: a results folder as the Markdown page `report.md` ([`crate::report::page`]),
//! which `run` and `collect` also write once the summary, the checks and the figures are
//! in. The page is read from the folder's files alone (`summary.csv`, `checks.csv`,
//! `provenance.yaml`, `plots/`), so it can be written for a committed results folder that
//! keeps nothing else; the study, where known, adds its description and the cases that
//! have no result yet.

use super::provenance::PROVENANCE_FILE;
use super::{io_err, load_copy, read_table, write_file, Error, Result, STUDY_COPY};
use crate::report::checks::{results_from_frame, CheckResult};
use crate::report::page::{FigureSection, Page};
use crate::report::table::strings;
use crate::run::{figure, summary, LoadedStudy};
use crate::say;
use std::path::{Path, PathBuf};

/// File name of a results folder's page.
pub const REPORT_FILE: &str = "report.md";

/// `report`: writes `dir/report.md`. The folder's study copy, if it has one that loads, adds
/// the study's description and its cases without a result (one that does not load is
/// named in a warning and left out).
pub fn report_dir(dir: &Path) -> Result<bool> {
    let study = if dir.join(STUDY_COPY).exists() {
        load_copy(dir)
            .inspect_err(|e| {
                eprintln!(
                    "bentofrac: warning: {}: left out of the report: {}",
                    dir.join(STUDY_COPY).display(),
                    e.chain()
                )
            })
            .ok()
    } else {
        None
    };
    write_report(dir, study.as_ref())?;
    Ok(true)
}

/// Writes `dir/report.md` from the folder's files and names it on stdout; `study` is the
/// study the folder holds the results of, if known.
pub fn write_report(dir: &Path, study: Option<&LoadedStudy>) -> Result<()> {
    let summary_path = dir.join("summary.csv");
    if !summary_path.exists() {
        return Err(Error::Missing {
            path: summary_path,
            needed: "the summary that `run` and `collect` write",
        });
    }
    let summary = read_table(&summary_path)?;
    let polars = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Polars { path, source }
    };
    let cases = summary
        .column("case")
        .and_then(strings)
        .map_err(polars(&summary_path))?;
    let checks = read_checks(&dir.join("checks.csv"))?;
    let provenance = provenance_entries(dir)?;
    let figures = figure_sections(dir)?;
    let missing: Vec<String> = study
        .map(|s| {
            s.cases
                .iter()
                .map(|c| c.expanded.id.clone())
                .filter(|id| !cases.contains(id))
                .collect()
        })
        .unwrap_or_default();
    let parameters = summary::parameter_columns(&summary);
    let page = Page {
        title: title(dir, study, &provenance),
        description: study.map(|s| s.description.clone()).unwrap_or_default(),
        provenance,
        summary: &summary,
        parameters: &parameters,
        headline: &summary::HEADLINE,
        missing: &missing,
        checks: checks.as_deref(),
        figures: &figures,
    };
    let md = page.render().map_err(polars(&summary_path))?;
    let path = dir.join(REPORT_FILE);
    write_file(&path, md.as_bytes())?;
    say!("report: {}", path.display());
    Ok(())
}

/// The results of `checks.csv`, none if the folder has no such file.
fn read_checks(path: &Path) -> Result<Option<Vec<CheckResult>>> {
    if !path.exists() {
        return Ok(None);
    }
    let df = read_table(path)?;
    results_from_frame(&df).map(Some).map_err(|source| Error::Polars {
        path: path.to_path_buf(),
        source,
    })
}

/// The page's title: the study's name (else the study file's, else the folder's) and the
/// profile.
fn title(dir: &Path, study: Option<&LoadedStudy>, provenance: &[(String, String)]) -> String {
    let entry = |key: &str| provenance.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
    let name = study.map(|s| s.name.clone()).or_else(|| {
        entry("study")
            .and_then(|f| Path::new(f).file_stem())
            .map(|s| s.to_string_lossy().into_owned())
    });
    let name = name
        .or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| dir.display().to_string());
    let profile = match study {
        Some(s) => s.profile.clone(),
        None => entry("profile").filter(|p| *p != NONE).map(str::to_string),
    };
    match profile {
        Some(p) => format!("{name} (profile {p})"),
        None => name,
    }
}

/// How the page shows a provenance key without a value.
const NONE: &str = "none";

/// Every key of `provenance.yaml` in the file's order, with its value as text; the command
/// line split into the binary and its arguments. Empty without the file.
fn provenance_entries(dir: &Path) -> Result<Vec<(String, String)>> {
    let path = dir.join(PROVENANCE_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_err(&path, e)),
    };
    let map: serde_yaml::Mapping = serde_yaml::from_str(&text).map_err(|source| Error::Yaml { path, source })?;
    let show = |v: &serde_yaml::Value| match v {
        serde_yaml::Value::Null => NONE.to_string(),
        v => crate::run::show_value(v),
    };
    let mut out = Vec::new();
    for (k, v) in &map {
        let key = show(k);
        match (key.as_str(), v.as_sequence()) {
            ("command", Some(words)) => {
                let words: Vec<String> = words.iter().map(|w| shell_word(&show(w))).collect();
                if let Some((binary, args)) = words.split_first() {
                    out.push(("binary".into(), binary.clone()));
                    out.push(("arguments".into(), args.join(" ")));
                }
            }
            (_, Some(items)) => out.push((key, items.iter().map(show).collect::<Vec<_>>().join(", "))),
            _ => out.push((key, show(v))),
        }
    }
    Ok(out)
}

/// A command-line word as a shell would need it: quoted when it holds a space or a quote.
fn shell_word(w: &str) -> String {
    if w.is_empty() || w.contains(|c: char| c.is_whitespace() || "'\"\\$`".contains(c)) {
        format!("'{}'", w.replace('\'', "'\\''"))
    } else {
        w.to_string()
    }
}

/// Every `plots/*.png` of the folder, grouped into the page's sections.
fn figure_sections(dir: &Path) -> Result<Vec<FigureSection>> {
    let plots: PathBuf = dir.join("plots");
    let entries = match std::fs::read_dir(&plots) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_err(&plots, e)),
    };
    let mut stems = Vec::new();
    for e in entries {
        let name = e.map_err(|e| io_err(&plots, e))?.file_name();
        if let Some(stem) = name.to_str().and_then(|n| n.strip_suffix(".png")) {
            stems.push(stem.to_string());
        }
    }
    Ok(figure::sections(&stems, |stem| {
        plots.join(format!("{stem}.svg")).exists()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_words_are_quoted_only_when_needed() {
        assert_eq!(shell_word("--profile"), "--profile");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
        assert_eq!(shell_word(""), "''");
    }
}
