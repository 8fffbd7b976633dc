//! A results folder as one Markdown page, `report.md`: a line to take in at a glance, where
//! the results come from (the provenance), the case matrix with each case's status, the
//! headline columns of the summary, the checks with their status and the figures, so that
//! the folder reads as a page wherever Markdown is rendered. The page is built from what
//! the caller has read ([`crate::workflow`] reads the folder); it reads no file itself.

use polars::prelude::*;

use super::checks::{CheckResult, CheckStatus};
use super::markdown::{code, link, number, table, text};
use super::table::{cells, Cell};

/// A figure of the page: its caption and its files, relative to the page.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureLink {
    pub caption: String,
    pub png: String,
    pub svg: Option<String>,
}

/// Figures shown under one heading.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureSection {
    pub heading: String,
    pub figures: Vec<FigureLink>,
}

/// Everything the page shows.
pub struct Page<'a> {
    pub title: String,
    /// The study's description, empty if unknown.
    pub description: String,
    /// The provenance's keys and values, in the file's order; empty without one.
    pub provenance: Vec<(String, String)>,
    /// The summary table (`summary.csv`).
    pub summary: &'a DataFrame,
    /// The summary's columns of swept parameters.
    pub parameters: &'a [String],
    /// The summary's headline columns, shown where present and not all empty.
    pub headline: &'a [&'a str],
    /// Cases of the study without a row in the summary.
    pub missing: &'a [String],
    /// The checks' results (`checks.csv`), if the folder has them.
    pub checks: Option<&'a [CheckResult]>,
    pub figures: &'a [FigureSection],
}

/// The widest a results table gets (columns, the case id included); the rest is in
/// `summary.csv`.
const MAX_COLUMNS: usize = 10;

/// The longest failure message shown in the case matrix (characters).
const MAX_MESSAGE: usize = 160;

impl Page<'_> {
    /// The page's Markdown; an error when a table lacks a column the page needs.
    pub fn render(&self) -> PolarsResult<String> {
        let summary = Summary::read(self.summary)?;
        let mut md = format!("# {}\n\n", text(&self.title));
        if !self.description.is_empty() {
            md += &format!("{}\n\n", text(&self.description));
        }
        md += &self.at_a_glance(&summary, self.checks);
        md += &self.provenance_section();
        md += &self.cases_section(&summary)?;
        md += &self.results_section(&summary)?;
        md += &checks_section(self.checks);
        md += &self.figures_section();
        Ok(md)
    }

    fn at_a_glance(&self, summary: &Summary, checks: Option<&[CheckResult]>) -> String {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for s in &summary.status {
            match counts.iter_mut().find(|(k, _)| k == s) {
                Some((_, n)) => *n += 1,
                None => counts.push((s.clone(), 1)),
            }
        }
        let mut parts = vec![format!(
            "{} case{}{}",
            summary.case.len(),
            plural(summary.case.len()),
            counts
                .iter()
                .map(|(s, n)| format!(", {n} {}", text(s)))
                .collect::<String>()
        )];
        if !self.missing.is_empty() {
            parts.push(format!("{} without a result", self.missing.len()));
        }
        parts.push(match checks {
            Some(r) => check_counts(r),
            None => "no checks.csv".into(),
        });
        let n: usize = self.figures.iter().map(|s| s.figures.len()).sum();
        parts.push(format!("{n} figure{}", plural(n)));
        format!("**{}**\n\n", parts.join(" · "))
    }

    fn provenance_section(&self) -> String {
        let mut md = String::from("## Provenance\n\n");
        if self.provenance.is_empty() {
            return md + "No provenance.yaml in the folder.\n\n";
        }
        for (k, v) in &self.provenance {
            md += &format!("- {}: {}\n", text(k), code(v));
        }
        md + "\n"
    }

    /// The case matrix: each case's id, label, swept parameters and status (with the
    /// message of a case that did not finish well), then the study's cases without a result.
    fn cases_section(&self, s: &Summary) -> PolarsResult<String> {
        let label = s.text_column("label")?;
        let message = s.text_column("message")?;
        let has_label = label.iter().any(|l| !l.is_empty());
        let has_message = message.iter().any(|m| !m.is_empty());
        let params: Vec<Vec<Cell>> = self
            .parameters
            .iter()
            .map(|p| cells(self.summary.column(p)?))
            .collect::<PolarsResult<_>>()?;
        let mut headers = vec!["case".to_string()];
        if has_label {
            headers.push("label".into());
        }
        headers.extend(self.parameters.iter().map(|p| text(p)));
        headers.push("status".into());
        if has_message {
            headers.push("message".into());
        }
        let mut rows = Vec::new();
        for i in 0..s.case.len() {
            let mut row = vec![code(&s.case[i])];
            if has_label {
                row.push(text(&label[i]));
            }
            row.extend(params.iter().map(|c| show(&c[i])));
            row.push(status_word(&s.status[i]));
            if has_message {
                row.push(text(&shortened(&message[i], MAX_MESSAGE)));
            }
            rows.push(row);
        }
        for id in self.missing {
            let mut row = vec![code(id)];
            row.resize(headers.len(), String::new());
            row[headers.len() - 1 - usize::from(has_message)] = "*no result*".into();
            rows.push(row);
        }
        Ok(format!("## Cases\n\n{}\n", table(&headers, &rows)))
    }

    /// The headline columns that the summary has and that hold a value, capped at
    /// [`MAX_COLUMNS`].
    fn results_section(&self, s: &Summary) -> PolarsResult<String> {
        let mut shown: Vec<(&str, Vec<Cell>)> = Vec::new();
        for &name in self.headline {
            let Ok(column) = self.summary.column(name) else {
                continue;
            };
            let c = cells(column)?;
            if c.iter().any(|v| !matches!(v, Cell::Null)) {
                shown.push((name, c));
            }
        }
        let mut md = String::from("## Results\n\n");
        if shown.is_empty() {
            return Ok(md + "No headline column holds a value; every column is in [summary.csv](summary.csv).\n\n");
        }
        let cut = shown.len().saturating_sub(MAX_COLUMNS - 1);
        shown.truncate(MAX_COLUMNS - 1);
        let mut headers = vec!["case".to_string()];
        headers.extend(shown.iter().map(|(n, _)| text(n)));
        let rows: Vec<Vec<String>> = (0..s.case.len())
            .map(|i| {
                std::iter::once(code(&s.case[i]))
                    .chain(shown.iter().map(|(_, c)| show(&c[i])))
                    .collect()
            })
            .collect();
        md += &table(&headers, &rows);
        let more = if cut > 0 {
            format!(" ({cut} more headline column{} left out here)", plural(cut))
        } else {
            String::new()
        };
        md += &format!(
            "\nEvery column{more} is in [summary.csv](summary.csv) ({} columns).\n\n",
            self.summary.width()
        );
        Ok(md)
    }

    fn figures_section(&self) -> String {
        let mut md = String::from("## Figures\n\n");
        if self.figures.is_empty() {
            return md + "No figures in plots/.\n";
        }
        for section in self.figures {
            md += &format!("### {}\n\n", text(&section.heading));
            for f in &section.figures {
                let svg = f
                    .svg
                    .as_ref()
                    .map_or(String::new(), |s| format!(" ([SVG]({}))", link(s)));
                md += &format!(
                    "**{}**{svg}\n\n![{}]({})\n\n",
                    text(&f.caption),
                    text(&f.caption),
                    link(&f.png)
                );
            }
        }
        md
    }
}

/// The checks, one row per result, then each known deviation with its reason.
fn checks_section(results: Option<&[CheckResult]>) -> String {
    let mut md = String::from("## Checks\n\n");
    let Some(results) = results else {
        return md + "No checks.csv in the folder.\n\n";
    };
    if results.is_empty() {
        return md + "No checks declared.\n\n";
    }
    md += &format!("{}.\n\n", check_counts(results));
    let headers = ["#", "check", "cases", "value", "expected", "status"].map(String::from);
    let rows: Vec<Vec<String>> = results
        .iter()
        .enumerate()
        .map(|(i, r)| {
            vec![
                (i + 1).to_string(),
                text(&r.check),
                text(&r.cases),
                code(&r.value),
                code(&r.expected),
                match r.status {
                    CheckStatus::Pass => "pass".into(),
                    CheckStatus::Fail => "**FAIL**".into(),
                    CheckStatus::Deviation => "deviation".into(),
                },
            ]
        })
        .collect();
    md += &table(&headers, &rows);
    md += "\n";
    let mut marks: Vec<(&str, &str)> = Vec::new();
    for r in results.iter().filter(|r| r.status == CheckStatus::Deviation) {
        let why = r.known_deviation.as_deref().unwrap_or_default();
        if !marks.contains(&(r.check.as_str(), why)) {
            marks.push((&r.check, why));
        }
    }
    if !marks.is_empty() {
        md += "Known deviations (not counted as failures):\n\n";
        for (check, why) in marks {
            md += &format!("- **{}**: {}\n", text(check), text(why));
        }
        md += "\n";
    }
    md
}

fn check_counts(r: &[CheckResult]) -> String {
    let count = |s| r.iter().filter(|x| x.status == s).count();
    let deviations = count(CheckStatus::Deviation);
    format!(
        "checks: {} passed, {deviations} known deviation{}, {} failed",
        count(CheckStatus::Pass),
        plural(deviations),
        count(CheckStatus::Fail)
    )
}

/// The summary's `case` and `status` columns, which every page needs.
struct Summary<'a> {
    df: &'a DataFrame,
    case: Vec<String>,
    status: Vec<String>,
}

impl<'a> Summary<'a> {
    fn read(df: &'a DataFrame) -> PolarsResult<Self> {
        let case = super::table::strings(df.column("case")?)?;
        let status = match df.column("status") {
            Ok(c) => super::table::strings(c)?,
            Err(_) => vec!["ok".into(); case.len()],
        };
        Ok(Summary { df, case, status })
    }

    /// A text column, empty strings if the summary has none.
    fn text_column(&self, name: &str) -> PolarsResult<Vec<String>> {
        match self.df.column(name) {
            Ok(c) => super::table::strings(c),
            Err(_) => Ok(vec![String::new(); self.case.len()]),
        }
    }
}

fn show(c: &Cell) -> String {
    match c {
        Cell::Null => String::new(),
        Cell::Num(x) => number(*x),
        Cell::Str(s) => text(s),
    }
}

/// A case's status, stressed unless `ok`.
fn status_word(s: &str) -> String {
    if s == "ok" {
        "ok".into()
    } else {
        format!("**{}**", text(s))
    }
}

fn shortened(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        s.chars().take(max - 1).collect::<String>() + "…"
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary() -> DataFrame {
        df!(
            "case" => ["k=0", "k=480", "bad"],
            "label" => ["", "", ""],
            "stiffness_gpa_per_m" => [0.0, 480.0, 60.0],
            "status" => ["ok", "ok", "failed"],
            "peak1_mpa" => [Some(7.41812345), Some(8.3), None],
            "pg_peak1_mpa" => [None::<f64>, None, None],
            "orientation" => ["horizontal", "vertical", ""],
            "wall_s" => [51.797996582, 3.2, 0.1],
            "message" => ["", "", "Newton | diverged"],
        )
        .unwrap()
    }

    fn page<'a>(summary: &'a DataFrame, checks: Option<&'a [CheckResult]>, figures: &'a [FigureSection]) -> Page<'a> {
        static PARAMS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
        Page {
            title: "gas_boundary_stiffness (profile ci)".into(),
            description: "Sect. 6.2.2".into(),
            provenance: vec![("commit".into(), "c3746d4".into()), ("profile".into(), "ci".into())],
            summary,
            parameters: PARAMS.get_or_init(|| vec!["stiffness_gpa_per_m".into()]),
            headline: &["peak1_mpa", "pg_peak1_mpa", "orientation", "wall_s", "no_such"],
            missing: &[],
            checks,
            figures,
        }
    }

    #[test]
    fn the_page_shows_cases_headline_columns_and_checks() {
        let df = summary();
        let checks = [
            CheckResult::new(
                "peak | rises".into(),
                "k=0, k=480".into(),
                "0.9".into(),
                "≥ 1".into(),
                false,
            ),
            CheckResult::new("balance".into(), "k=0".into(), "1e-9".into(), "≤ 1e-6".into(), true),
        ];
        let md = page(&df, Some(&checks), &[]).render().unwrap();
        assert!(
            md.starts_with("# gas_boundary_stiffness (profile ci)\n\nSect. 6.2.2\n\n"),
            "{md}"
        );
        assert!(
            md.contains("**3 cases, 2 ok, 1 failed · checks: 1 passed, 0 known deviations, 1 failed · 0 figures**"),
            "{md}"
        );
        assert!(md.contains("| `k=480` | 480 | ok |"), "{md}");
        assert!(md.contains("| `bad` | 60 | **failed** | Newton \\| diverged |"), "{md}");
        // pg_peak1_mpa is empty everywhere and no_such absent: neither is shown.
        assert!(md.contains("| case | peak1_mpa | orientation | wall_s |\n"), "{md}");
        assert!(md.contains("| `k=0` | 7.418 | horizontal | 51.8 |"), "{md}");
        assert!(
            md.contains("| 1 | peak \\| rises | k=0, k=480 | `0.9` | `≥ 1` | **FAIL** |"),
            "{md}"
        );
        assert!(
            md.contains("## Provenance\n\n- commit: `c3746d4`\n- profile: `ci`\n\n"),
            "{md}"
        );
    }

    #[test]
    fn missing_cases_and_known_deviations_are_listed() {
        let df = summary();
        let mut results = vec![CheckResult::new(
            "a".into(),
            "k=0".into(),
            "1".into(),
            "2".into(),
            false,
        )];
        results[0].status = CheckStatus::Deviation;
        results[0].known_deviation = Some("the paper's 2 is not reproduced".into());
        let missing = ["k=inf".to_string()];
        let figures = [FigureSection {
            heading: "Injection pressure".into(),
            figures: vec![FigureLink {
                caption: "Injection-zone pressure against time".into(),
                png: "plots/pressure.png".into(),
                svg: Some("plots/pressure.svg".into()),
            }],
        }];
        let md = Page {
            missing: &missing,
            ..page(&df, Some(&results), &figures)
        }
        .render()
        .unwrap();
        assert!(md.contains("| `k=inf` |  | *no result* |  |"), "{md}");
        assert!(md.contains("1 without a result"), "{md}");
        assert!(md.contains("- **a**: the paper's 2 is not reproduced"), "{md}");
        assert!(md.contains("| deviation |"), "{md}");
        assert!(
            md.contains(
                "### Injection pressure\n\n**Injection-zone pressure against time** ([SVG](plots/pressure.svg))\n\n\
             ![Injection-zone pressure against time](plots/pressure.png)\n"
            ),
            "{md}"
        );
    }

    #[test]
    fn a_summary_without_a_case_column_is_an_error() {
        let df = df!("x" => [1.0]).unwrap();
        assert!(page(&df, None, &[]).render().is_err());
    }
}
