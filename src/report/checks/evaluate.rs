//! Evaluation of each check kind against the summary table: the x-y trends (slope,
//! monotonic), the per-case kinds (bounds, equals) and the comparison of two cases' time
//! series (ordering); then a check's `known_deviation` mark.

use std::collections::HashMap;

use polars::prelude::*;

use super::definition::{Check, CheckError, CheckResult, CheckStatus, Direction, Scalar};
use super::expr::parse_expr;
use super::selection::{cell_matches, numeric_column, select, unknown_column, Selection, Summary};
use crate::report::table::fmt_num;

/// What every kind's evaluation reads besides its own keys: the check's name, the summary,
/// the cases the check selects and the cases' time series.
struct Context<'a> {
    name: &'a str,
    s: &'a Summary<'a>,
    sel: Selection,
    series: &'a HashMap<String, DataFrame>,
}

impl Context<'_> {
    /// A contradictory or missing parameter of the check.
    fn invalid(&self, message: String) -> CheckError {
        CheckError::Invalid {
            check: self.name.into(),
            message,
        }
    }

    /// An unmarked result of the check.
    fn result(&self, cases: String, value: String, expected: String, pass: bool) -> CheckResult {
        CheckResult::new(self.name.into(), cases, value, expected, pass)
    }
}

/// Trailing note naming excluded failed cases and other skipped rows.
fn note(s: &Summary, failed: &[usize], skipped: Option<(&str, &[usize])>) -> String {
    let mut parts = Vec::new();
    if !failed.is_empty() {
        parts.push(format!("excluded failed: {}", s.ids(failed)));
    }
    if let Some((why, rows)) = skipped.filter(|(_, r)| !r.is_empty()) {
        parts.push(format!("skipped, {why}: {}", s.ids(rows)));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join("; "))
    }
}

fn too_few(cx: &Context, used: &[usize], need: usize, expected: String, note: String) -> CheckResult {
    let n = used.len();
    let what = if n == 1 { "case" } else { "cases" };
    let value = format!("only {n} usable {what}, needs at least {need}{note}");
    CheckResult {
        unmeasured: true,
        ..cx.result(cx.s.ids(used), value, expected, false)
    }
}

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let v: Vec<f64> = v.into_iter().collect();
    const MAX: usize = 8;
    if v.len() <= MAX {
        v.iter().map(|&x| fmt_num(x)).collect::<Vec<_>>().join(", ")
    } else {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{} values in [{}, {}]", v.len(), fmt_num(lo), fmt_num(hi))
    }
}

/// The results of one check: its kind's evaluation, then its `known_deviation` mark.
pub(super) fn evaluate_one(
    check: &Check,
    s: &Summary,
    series: &HashMap<String, DataFrame>,
) -> Result<Vec<CheckResult>, CheckError> {
    let cx = Context {
        name: check.name(),
        s,
        sel: select(s, check)?,
        series,
    };
    let results = match check {
        Check::Slope {
            x,
            y,
            expected,
            tolerance,
            ..
        } => vec![evaluate_slope(&cx, (x, y), *expected, *tolerance)?],
        Check::Monotonic { x, y, direction, .. } => vec![evaluate_monotonic(&cx, (x, y), *direction)?],
        Check::Bounds { expr, min, max, .. } => evaluate_bounds(&cx, expr, *min, *max)?,
        Check::Equals { column, value, .. } => evaluate_equals(&cx, column, value)?,
        Check::Ordering {
            series,
            higher,
            lower,
            from,
            to,
            tolerance,
            monotone,
            ..
        } => vec![evaluate_ordering(
            &cx,
            series,
            (higher, lower),
            (*from, *to),
            *tolerance,
            *monotone,
        )?],
    };
    Ok(apply_mark(check.known_deviation(), results))
}

/// A marked check's results: if any measured result fails, the failing ones are known
/// deviations (the others stay passes); if none fails, the deviation is gone and every result
/// fails, asking for the mark to be removed. A result that measured nothing (too few usable
/// cases) stays a failure, and while there is one the mark is not called gone. Unmarked
/// results are returned as they are.
fn apply_mark(mark: Option<&str>, mut results: Vec<CheckResult>) -> Vec<CheckResult> {
    let Some(mark) = mark else {
        return results;
    };
    let deviates = results.iter().any(|r| r.status == CheckStatus::Fail && !r.unmeasured);
    let unmeasured = results.iter().any(|r| r.unmeasured);
    for r in &mut results {
        r.known_deviation = Some(mark.to_string());
        if r.unmeasured {
            continue;
        }
        if deviates {
            if r.status == CheckStatus::Fail {
                r.status = CheckStatus::Deviation;
            }
        } else if !unmeasured {
            r.status = CheckStatus::Fail;
            r.value += "; passes: the known deviation is gone, remove the check's known_deviation mark";
        }
    }
    results
}

/// Sorted by `x`, every consecutive slope Δy/Δx lies in `expected ± tolerance`.
fn evaluate_slope(
    cx: &Context,
    (x, y): (&str, &str),
    expected: f64,
    tolerance: f64,
) -> Result<CheckResult, CheckError> {
    if tolerance.is_nan() || tolerance < 0.0 || !expected.is_finite() {
        return Err(cx.invalid(format!(
            "needs finite expected and tolerance >= 0, got {expected} ± {tolerance}"
        )));
    }
    let exp = format!("slope d{y}/d{x} = {} ± {}", fmt_num(expected), fmt_num(tolerance));
    let slack = 1e-12 * (1.0 + expected.abs());
    trend(
        cx,
        (x, y),
        XRange::Finite,
        exp,
        |pts| {
            let k = pts
                .windows(2)
                .filter(|w| w[1].0 != w[0].0)
                .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0));
            format!("slopes {}", list(k))
        },
        |(x0, y0), (x1, y1)| {
            let k = (y1 - y0) / (x1 - x0);
            let within = (k - expected).abs() <= tolerance + slack;
            (!within).then(|| format!("slope {}", fmt_num(k)))
        },
    )
}

/// Sorted by `x`, `y` strictly increases or decreases.
fn evaluate_monotonic(cx: &Context, (x, y): (&str, &str), direction: Direction) -> Result<CheckResult, CheckError> {
    let word = match direction {
        Direction::Increasing => "increasing",
        Direction::Decreasing => "decreasing",
    };
    let exp = format!("{y} strictly {word} in {x}");
    trend(
        cx,
        (x, y),
        XRange::Extended,
        exp,
        |pts| format!("{y}: {}", list(pts.iter().map(|p| p.1))),
        |(_, y0), (_, y1)| {
            let ok = match direction {
                Direction::Increasing => y1 > y0,
                Direction::Decreasing => y1 < y0,
            };
            (!ok).then(|| format!("not {word} ({} → {})", fmt_num(y0), fmt_num(y1)))
        },
    )
}

/// Per usable case, the expression `expr` lies in `[min, max]`; a case missing one of its
/// columns fails.
fn evaluate_bounds(
    cx: &Context,
    expr: &str,
    min: Option<f64>,
    max: Option<f64>,
) -> Result<Vec<CheckResult>, CheckError> {
    let (s, sel) = (cx.s, &cx.sel);
    let exp = match (min, max) {
        (Some(a), Some(b)) if a > b => {
            return Err(cx.invalid(format!("min {} > max {}", fmt_num(a), fmt_num(b))));
        }
        (Some(a), Some(b)) => format!("{expr} in [{}, {}]", fmt_num(a), fmt_num(b)),
        (Some(a), None) => format!("{expr} ≥ {}", fmt_num(a)),
        (None, Some(b)) => format!("{expr} ≤ {}", fmt_num(b)),
        (None, None) => return Err(cx.invalid("bounds check needs min and/or max".into())),
    };
    let e = parse_expr(expr).map_err(|message| CheckError::Expr {
        check: cx.name.into(),
        expr: expr.into(),
        message,
    })?;
    let mut cols: Vec<(&str, Vec<Option<f64>>)> = Vec::new();
    for c in e.columns() {
        if !cols.iter().any(|(n, _)| *n == c) {
            cols.push((c, s.numeric(cx.name, c)?));
        }
    }
    if sel.usable.is_empty() {
        return Ok(vec![too_few(cx, &[], 1, exp, note(s, &sel.failed, None))]);
    }
    let value_of = |c: &str, i: usize| cols.iter().find(|(n, _)| *n == c).and_then(|(_, v)| v[i]);
    Ok(sel
        .usable
        .iter()
        .map(|&i| {
            let (value, pass) = match e.eval(&|c| value_of(c, i)) {
                Some(v) => (fmt_num(v), min.is_none_or(|a| v >= a) && max.is_none_or(|b| v <= b)),
                None => {
                    let missing: Vec<&str> = cols.iter().filter(|(_, v)| v[i].is_none()).map(|(n, _)| *n).collect();
                    (format!("missing {}", missing.join(", ")), false)
                }
            };
            cx.result(s.case[i].clone(), value, exp.clone(), pass)
        })
        .collect())
}

/// Per usable case, `column` equals `value`.
fn evaluate_equals(cx: &Context, column: &str, value: &Scalar) -> Result<Vec<CheckResult>, CheckError> {
    let (s, sel) = (cx.s, &cx.sel);
    let exp = format!("{column} = {value}");
    let cs = s.cells(cx.name, column)?;
    if sel.usable.is_empty() {
        return Ok(vec![too_few(cx, &[], 1, exp, note(s, &sel.failed, None))]);
    }
    Ok(sel
        .usable
        .iter()
        .map(|&i| {
            cx.result(
                s.case[i].clone(),
                cs[i].to_string(),
                exp.clone(),
                cell_matches(&cs[i], value),
            )
        })
        .collect())
}

/// The time series `col` of case `higher` is at least that of case `lower` (minus
/// `tolerance`) at every compared time within the window `(from, to)`: `lower` interpolated
/// linearly onto `higher`'s times, or with `monotone` each case against the other's
/// bracketing samples.
fn evaluate_ordering(
    cx: &Context,
    col: &str,
    (higher, lower): (&str, &str),
    (from, to): (Option<f64>, Option<f64>),
    tolerance: f64,
    monotone: bool,
) -> Result<CheckResult, CheckError> {
    let s = cx.s;
    if tolerance.is_nan() || tolerance < 0.0 {
        return Err(cx.invalid(format!("tolerance must be >= 0, got {tolerance}")));
    }
    let (lo, hi) = (from.unwrap_or(f64::NEG_INFINITY), to.unwrap_or(f64::INFINITY));
    if lo > hi {
        return Err(cx.invalid(format!("from {} > to {}", fmt_num(lo), fmt_num(hi))));
    }
    let window = match (from, to) {
        (None, None) => String::new(),
        _ => format!(" for t in [{}, {}]", fmt_num(lo), fmt_num(hi)),
    };
    let tol = if tolerance > 0.0 {
        format!(" - {}", fmt_num(tolerance))
    } else {
        String::new()
    };
    let exp = format!("{col}({higher}) ≥ {col}({lower}){tol}{window}");
    let (ih, il) = (one_case(cx, higher)?, one_case(cx, lower)?);
    let fail = |value: String| cx.result(s.ids(&[ih, il]), value, exp.clone(), false);
    let bad: Vec<usize> = [ih, il].into_iter().filter(|&i| !s.ok[i]).collect();
    if !bad.is_empty() {
        return Ok(fail(format!("no usable pair: case {} failed", s.ids(&bad))));
    }
    let mut curves = Vec::new();
    for i in [ih, il] {
        let Some(df) = cx.series.get(&s.case[i]) else {
            return Ok(fail(format!("no time series for case {}", s.case[i])));
        };
        curves.push(time_series(cx.name, &s.case[i], df, col)?);
    }
    let (ch, cl) = (&curves[0], &curves[1]);
    if monotone {
        for (i, c) in [ih, il].into_iter().zip([ch, cl]) {
            if let Some(t) = first_decrease(c) {
                return Ok(fail(format!(
                    "{col} of case {} decreases at t = {}: not monotone",
                    s.case[i],
                    fmt_num(t)
                )));
            }
        }
    }
    let pairs = compared_samples(ch, cl, (lo, hi), monotone);
    let n = pairs.len();
    let mut worst: Option<(f64, f64)> = None; // (higher - lower, t)
    let mut first_violation = None;
    for &(t, yh, yl) in &pairs {
        let d = yh - yl;
        if worst.is_none_or(|w| d < w.0) {
            worst = Some((d, t));
        }
        if d < -tolerance && first_violation.is_none() {
            first_violation = Some(t);
        }
    }
    let Some((d, t)) = worst.filter(|_| n >= 2) else {
        return Ok(fail(format!("only {n} common times{window}, needs at least 2")));
    };
    let mut value = format!("min difference {} at t = {} over {n} times", fmt_num(d), fmt_num(t));
    if let Some(t0) = first_violation {
        value += &format!("; violated from t = {}", fmt_num(t0));
    }
    Ok(cx.result(s.ids(&[ih, il]), value, exp, first_violation.is_none()))
}

/// The one selected case (failed ones included) whose id or label is `r`.
fn one_case(cx: &Context, r: &str) -> Result<usize, CheckError> {
    let mut selected = [cx.sel.usable.clone(), cx.sel.failed.clone()].concat();
    selected.sort_unstable();
    let hits = cx.s.matching(r, &selected);
    match hits.len() {
        0 => Err(CheckError::UnknownCase {
            check: cx.name.into(),
            case: r.into(),
        }),
        1 => Ok(hits[0]),
        _ => Err(CheckError::AmbiguousCase {
            check: cx.name.into(),
            case: r.into(),
            matches: hits.iter().map(|&i| cx.s.case[i].clone()).collect(),
        }),
    }
}

/// `(t, higher, lower)` at the times an ordering compares within `[lo, hi]`: `higher`'s
/// times with `lower` interpolated, or with `monotone` both cases' times, each against the
/// other's bracketing samples (the last at or before for `lower`, the first at or after for
/// `higher`), sorted and without repeated times.
fn compared_samples(
    ch: &[(f64, f64)],
    cl: &[(f64, f64)],
    (lo, hi): (f64, f64),
    monotone: bool,
) -> Vec<(f64, f64, f64)> {
    let mut pairs = Vec::new();
    let in_window = |t: f64| t >= lo && t <= hi;
    if monotone {
        for &(t, yh) in ch.iter().filter(|p| in_window(p.0)) {
            if let Some((yl, _)) = bracket(cl, t) {
                pairs.push((t, yh, yl));
            }
        }
        for &(t, yl) in cl.iter().filter(|p| in_window(p.0)) {
            if let Some((_, yh)) = bracket(ch, t) {
                pairs.push((t, yh, yl));
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        pairs.dedup_by(|a, b| a.0 == b.0);
    } else {
        for &(t, yh) in ch.iter().filter(|p| in_window(p.0)) {
            if let Some(yl) = interp(cl, t) {
                pairs.push((t, yh, yl));
            }
        }
    }
    pairs
}

/// Which values of `x` a trend orders its rows by.
#[derive(Clone, Copy)]
enum XRange {
    /// Finite only: a slope needs Δx.
    Finite,
    /// ±∞ too, ordered last (first): an ordering needs no Δx, so the constant-volume case of
    /// a spring-stiffness sweep (`inf`) takes part in the trend with k_n.
    Extended,
}

/// Shared evaluation of the x-y trend kinds. Usable rows are sorted by `x`; rows without a usable `x`
/// (missing, NaN, or infinite under [`XRange::Finite`]) are not part of the sweep (skipped, named in
/// the note); rows with `x` but no finite `y` fail the check (a metric that could not be extracted
/// must not be hidden). `step` judges each consecutive pair `(x0, y0) → (x1, y1)` (with `x1 > x0`;
/// equal `x` always fails) and returns a violation message.
fn trend(
    cx: &Context,
    (x, y): (&str, &str),
    range: XRange,
    expected: String,
    describe: impl Fn(&[(f64, f64, usize)]) -> String,
    step: impl Fn((f64, f64), (f64, f64)) -> Option<String>,
) -> Result<CheckResult, CheckError> {
    let s = cx.s;
    let (xs, ys) = (s.numeric(cx.name, x)?, s.numeric(cx.name, y)?);
    let finite = |v: Option<f64>| v.filter(|v| v.is_finite());
    let usable_x = |v: Option<f64>| match range {
        XRange::Finite => finite(v),
        XRange::Extended => v.filter(|v| !v.is_nan()),
    };
    let (mut pts, mut no_x, mut no_y) = (Vec::new(), Vec::new(), Vec::new());
    for &i in &cx.sel.usable {
        match (usable_x(xs[i]), finite(ys[i])) {
            (None, _) => no_x.push(i),
            (Some(_), None) => no_y.push(i),
            (Some(a), Some(b)) => pts.push((a, b, i)),
        }
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let why = format!("no {x}");
    let note = note(s, &cx.sel.failed, Some((&why, &no_x)));
    let mut used: Vec<usize> = pts.iter().map(|p| p.2).collect();
    used.extend(&no_y);
    if used.len() < 2 {
        return Ok(too_few(cx, &used, 2, expected, note));
    }
    let mut violation = (!no_y.is_empty()).then(|| format!("no {y} for {}", s.ids(&no_y)));
    for w in pts.windows(2) {
        let ((x0, y0, i0), (x1, y1, i1)) = (w[0], w[1]);
        let pair = format!("{} → {}", s.case[i0], s.case[i1]);
        if x1 == x0 {
            violation.get_or_insert(format!("{pair} have equal {x} = {}", fmt_num(x0)));
        } else if let Some(m) = step((x0, y0), (x1, y1)) {
            violation.get_or_insert(format!("{m} at {pair}"));
        }
    }
    let mut value = describe(&pts);
    if let Some(v) = &violation {
        value += &format!("; violated: {v}");
    }
    let pass = violation.is_none();
    Ok(cx.result(s.ids(&used), value + &note, expected, pass))
}

/// (t, value) samples of `col` in a case's time series, finite ones only, sorted by time.
fn time_series(check: &str, case: &str, df: &DataFrame, col: &str) -> Result<Vec<(f64, f64)>, CheckError> {
    let table = format!("the time series of case '{case}'");
    let get = |c: &str| df.column(c).map_err(|_| unknown_column(check, c, &table, df));
    let t = numeric_column(check, "t_s", get("t_s")?)?;
    let v = numeric_column(check, col, get(col)?)?;
    let mut out: Vec<(f64, f64)> = t
        .into_iter()
        .zip(v)
        .filter_map(|(t, v)| Some((t?, v?)))
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

/// Values of a time-sorted curve at its last sample at or before `t` and its first at or
/// after `t` (equal at a sample); `None` outside its time range.
fn bracket(c: &[(f64, f64)], t: f64) -> Option<(f64, f64)> {
    let k = c.partition_point(|p| p.0 < t);
    if k < c.len() && c[k].0 == t {
        return Some((c[k].1, c[k].1));
    }
    if k == 0 || k == c.len() {
        return None;
    }
    Some((c[k - 1].1, c[k].1))
}

/// First time at which a time-sorted curve falls, by more than round-off (1e-12 of its
/// largest magnitude), below its preceding sample.
fn first_decrease(c: &[(f64, f64)]) -> Option<f64> {
    let scale = c.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    c.windows(2).find(|w| w[1].1 < w[0].1 - 1e-12 * scale).map(|w| w[1].0)
}

/// Linear interpolation in a time-sorted curve; `None` outside its time range (no extrapolation).
fn interp(c: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = c.partition_point(|p| p.0 < t);
    if k < c.len() && c[k].0 == t {
        return Some(c[k].1);
    }
    if k == 0 || k == c.len() {
        return None;
    }
    let ((t0, y0), (t1, y1)) = (c[k - 1], c[k]);
    Some(y0 + (y1 - y0) * (t - t0) / (t1 - t0))
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use polars::prelude::*;

    use super::super::fixtures::{config, good_summary, one, run, series};
    use super::super::{evaluate, print_table};
    use super::*;

    fn with(col: &str, v: [f64; 7]) -> DataFrame {
        let mut df = good_summary();
        df.replace(col, Series::new(col.into(), v)).unwrap();
        df
    }

    fn all_pass(r: &[CheckResult]) -> bool {
        r.iter().all(|x| x.passed())
    }

    #[test]
    fn example_passes_on_consistent_summary() {
        let r = run(&config(), &good_summary(), &series(0.0));
        assert!(all_pass(&r), "{}", print_table(&r));
        // bounds and equals report per case; failed case "bad" is excluded everywhere
        assert_eq!(r.len(), 10);
        assert_eq!(r.iter().filter(|x| x.check.starts_with("first peak")).count(), 6);
        assert!(r.iter().all(|x| !x.cases.contains("bad")));
        assert!(r[0].value.contains("excluded failed: bad"), "{}", r[0].value);
        assert_eq!(r[0].cases, "s1, s2, s3, 7-5, k480, k0");
        assert_eq!(r[0].value, "slopes 0.95, 1.15, 1, 1.1, 1.1 (excluded failed: bad)");
    }

    #[test]
    fn slope_fails_when_one_step_is_off() {
        let c = &config()[..1];
        let df = with("peak1_mpa", [2.5, 3.45, 3.9, 5.6, 6.7, 7.8, 99.0]);
        let r = run(c, &df, &HashMap::new());
        assert!(!r[0].passed());
        assert!(r[0].value.contains("slope 0.45 at s2 → s3"), "{}", r[0].value);
        // duplicate x: slope undefined -> fail
        let df = with("sigma0_mpa", [1.0, 2.0, 2.0, 4.0, 5.0, 6.0, 4.5]);
        let r = run(c, &df, &HashMap::new());
        assert!(
            !r[0].passed() && r[0].value.contains("equal sigma0_mpa"),
            "{}",
            r[0].value
        );
    }

    #[test]
    fn monotonic_passes_and_fails() {
        let c = &config()[1..2];
        let df = good_summary();
        assert!(all_pass(&run(c, &df, &HashMap::new())));
        let inc = one("{ name: up, kind: monotonic, x: sigma0_mpa, y: fracture_length_mm, direction: increasing }");
        let r = run(&[inc], &df, &HashMap::new());
        assert!(
            !r[0].passed() && r[0].value.contains("not increasing (30 → 20) at s1 → s2"),
            "{}",
            r[0].value
        );
        // strict: a flat step violates
        let flat = with("fracture_length_mm", [30.0, 20.0, 20.0, 8.0, 5.0, 3.0, 50.0]);
        assert!(!run(c, &flat, &HashMap::new())[0].passed());
        // rows are sorted by x, not taken in table order
        let shuffled = df!(
            "case" => ["b", "a", "c"], "status" => ["ok"; 3],
            "x" => [2.0, 1.0, 3.0], "y" => [5.0, 6.0, 4.0],
        )
        .unwrap();
        let dec = one("{ name: d, kind: monotonic, x: x, y: y, direction: decreasing }");
        let r = run(std::slice::from_ref(&dec), &shuffled, &HashMap::new());
        assert!(r[0].passed() && r[0].cases == "a, b, c", "{r:?}");
        // an infinite x (a summary's `inf`) orders last and takes part: here it breaks the trend
        let sweep = |y_inf: f64| {
            df!(
                "case" => ["k0", "kinf", "k60"], "status" => ["ok"; 3],
                "x" => ["0", "inf", "60"], "y" => [5.0, y_inf, 4.0],
            )
            .unwrap()
        };
        let r = run(std::slice::from_ref(&dec), &sweep(3.0), &HashMap::new());
        assert!(r[0].passed() && r[0].cases == "k0, k60, kinf", "{r:?}");
        let r = run(&[dec], &sweep(4.5), &HashMap::new());
        assert!(
            !r[0].passed() && r[0].value.contains("not decreasing (4 → 4.5) at k60 → kinf"),
            "{r:?}"
        );
        // a slope has no Δx to infinity: that row is skipped and named
        let slope = one("{ name: s, kind: slope, x: x, y: y, expected: -0.0166666, tolerance: 0.001 }");
        let r = run(&[slope], &sweep(3.0), &HashMap::new());
        assert!(r[0].passed() && r[0].value.contains("skipped, no x: kinf"), "{r:?}");
    }

    #[test]
    fn bounds_passes_and_fails_per_case() {
        let c = &config()[2..3];
        let df = with("peak1_mpa", [1.9, 3.45, 5.2, 5.6, 6.7, 7.8, 99.0]);
        let r = run(c, &df, &HashMap::new());
        let pass: Vec<(&str, bool)> = r.iter().map(|x| (x.cases.as_str(), x.passed())).collect();
        let ok = |c| (c, true);
        assert_eq!(
            pass,
            vec![("s1", false), ok("s2"), ("s3", false), ok("7-5"), ok("k480"), ok("k0")]
        );
        assert_eq!(r[0].value, "-0.1");
        assert_eq!(r[0].expected, "peak1_mpa - (1 + sigma0_mpa) in [0, 1]");
        // only min given; a case without value is a failing row, not silently dropped
        let df = df!("case" => ["a", "b"], "p" => [Some(1.0), None], "q" => [1.0, 1.0]).unwrap();
        let b = one("{ name: b, kind: bounds, expr: p * q, min: 0 }");
        let r = run(&[b], &df, &HashMap::new());
        assert_eq!(r.len(), 2);
        assert!(r[0].passed() && !r[1].passed() && r[1].value == "missing p", "{r:?}");
        assert_eq!(r[0].expected, "p * q ≥ 0");
    }

    #[test]
    fn a_marked_check_deviates_while_it_fails_and_fails_once_it_passes() {
        use CheckStatus::{Deviation, Fail, Pass};
        let why = "s1 and s3 lie 0.1 and 0.2 MPa outside";
        let marked = one(&format!(
            "{{ name: b, kind: bounds, expr: peak1_mpa - (1 + sigma0_mpa), min: 0, max: 1, known_deviation: {why} }}"
        ));
        let status = |r: &[CheckResult]| r.iter().map(|x| x.status).collect::<Vec<_>>();
        // s1 and s3 outside [0, 1]: those rows are deviations, the others still pass.
        let off = with("peak1_mpa", [1.9, 3.45, 5.2, 5.6, 6.7, 7.8, 99.0]);
        let r = run(std::slice::from_ref(&marked), &off, &HashMap::new());
        assert_eq!(status(&r), [Deviation, Pass, Deviation, Pass, Pass, Pass]);
        assert!(r.iter().all(|x| x.known_deviation.as_deref() == Some(why)), "{r:?}");
        assert_eq!(r[0].value, "-0.1");
        // Every row passes: the deviation is gone, so every row fails until the mark goes.
        let r = run(&[marked], &good_summary(), &HashMap::new());
        assert_eq!(status(&r), [Fail; 6]);
        assert_eq!(
            r[0].value,
            "0.5; passes: the known deviation is gone, remove the check's known_deviation mark"
        );
        // Unmarked, the same rows are plain failures and passes.
        let r = run(&config()[2..3], &off, &HashMap::new());
        assert_eq!(status(&r), [Fail, Pass, Fail, Pass, Pass, Pass]);
        assert!(r.iter().all(|x| x.known_deviation.is_none()));
    }

    /// A marked check that measured nothing (its selection has no usable case) fails as an
    /// unmarked one would: neither a deviation nor a mark called gone.
    #[test]
    fn a_marked_check_without_usable_cases_still_fails() {
        let marked =
            one("{ name: b, kind: bounds, expr: peak1_mpa, min: 0, where: { sigma0_mpa: 99 }, known_deviation: why }");
        let r = run(&[marked], &good_summary(), &HashMap::new());
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].status, CheckStatus::Fail, "{r:?}");
        assert!(r[0].value.starts_with("only 0 usable cases"), "{}", r[0].value);
    }

    #[test]
    fn equals_passes_and_fails() {
        let c = &config()[3..4];
        assert!(all_pass(&run(c, &good_summary(), &HashMap::new())));
        let all = one("{ name: e, kind: equals, column: orientation, value: horizontal, where: { sigma0_mpa: 2 } }");
        let r = run(&[all], &good_summary(), &HashMap::new());
        assert_eq!((r.len(), r[0].cases.as_str(), r[0].passed()), (1, "s2", true));
        let wrong = one("{ name: e, kind: equals, column: orientation, value: vertical, cases: [s1] }");
        let r = run(&[wrong], &good_summary(), &HashMap::new());
        assert!(!r[0].passed() && r[0].value == "horizontal");
        // numeric equality against a numeric column
        let num = one("{ name: n, kind: equals, column: sigma0_mpa, value: 3, cases: [s3] }");
        assert!(run(&[num], &good_summary(), &HashMap::new())[0].passed());
    }

    #[test]
    fn ordering_passes_and_fails() {
        let c = &config()[4..5];
        let r = run(c, &good_summary(), &series(0.0));
        assert!(r[0].passed(), "{r:?}");
        assert_eq!(r[0].cases, "k480, k0");
        assert!(r[0].value.contains("over 16 times"), "{}", r[0].value); // 5000..=20000 step 1000
                                                                         // lower curve lifted above the higher one
        let r = run(c, &good_summary(), &series(0.6));
        assert!(
            !r[0].passed() && r[0].value.contains("violated from t = 5000"),
            "{}",
            r[0].value
        );
        // window outside the common range -> vacuous -> fail
        let late = one("{ name: o, kind: ordering, series: pw_A_mpa, higher: k480, lower: k0, from: 40000 }");
        let r = run(&[late], &good_summary(), &series(0.0));
        assert!(
            !r[0].passed() && r[0].value.contains("only 0 common times"),
            "{}",
            r[0].value
        );
        // missing time series -> fail
        let r = run(c, &good_summary(), &HashMap::new());
        assert!(!r[0].passed() && r[0].value.contains("no time series for case k480"));
        // unknown series column -> error naming the columns
        let bad = one("{ name: o, kind: ordering, series: pw_B_mpa, higher: k480, lower: k0 }");
        let e = evaluate(&[bad], &good_summary(), &series(0.0)).unwrap_err().to_string();
        assert!(e.contains("'pw_B_mpa'") && e.contains("t_s, pw_A_mpa"), "{e}");
    }

    /// The (5,7) ζ onsets: higher (ζ = 1) is still 0 at 188 and 198 s and 0.33 at 205 s;
    /// lower (ζ = 0.1) is sampled at 163 s (0) and 213 s (0.016).
    fn onsets(lower: &[(f64, f64)]) -> HashMap<String, DataFrame> {
        let (th, yh) = ([150.0, 188.0, 198.0, 205.0, 300.0], [0.0, 0.0, 0.0, 0.33, 0.9]);
        let (tl, yl): (Vec<f64>, Vec<f64>) = lower.iter().copied().unzip();
        HashMap::from([
            ("k480".to_string(), df!("t_s" => th, "max_d" => yh).unwrap()),
            ("k0".to_string(), df!("t_s" => tl, "max_d" => yl).unwrap()),
        ])
    }

    #[test]
    fn a_monotone_ordering_fails_only_where_the_samples_prove_it() {
        let linear = one("{ name: o, kind: ordering, series: max_d, higher: k480, lower: k0 }");
        let monotone = one("{ name: o, kind: ordering, series: max_d, higher: k480, lower: k0, monotone: true }");
        let outcome = |check: &Check, lower: &[(f64, f64)]| {
            let r = run(std::slice::from_ref(check), &good_summary(), &onsets(lower));
            (r[0].passed(), r[0].value.clone())
        };
        let fails_with = |check: &Check, lower: &[(f64, f64)], message: &str| {
            let (pass, value) = outcome(check, lower);
            assert!(!pass && value.contains(message), "{value}");
        };
        let zeta = [(163.0, 0.0), (213.0, 0.016), (300.0, 0.5)];
        fails_with(&linear, &zeta, "violated from t = 188");
        let (pass, value) = outcome(&monotone, &zeta);
        assert!(pass, "{value}");
        // 0.2 sampled at 190 s proves the lower case ahead at 198 s (and at 190 s itself).
        fails_with(
            &monotone,
            &[(163.0, 0.0), (190.0, 0.2), (300.0, 0.5)],
            "violated from t = 190",
        );
        fails_with(
            &monotone,
            &[(163.0, 0.0), (213.0, 0.016), (300.0, 0.01)],
            "decreases at t = 300",
        );
    }

    #[test]
    fn interpolation_is_linear_without_extrapolation() {
        let c = [(0.0, 0.0), (2.0, 4.0), (3.0, 4.0)];
        assert_eq!(interp(&c, 1.0), Some(2.0));
        assert_eq!(interp(&c, 2.0), Some(4.0));
        assert_eq!(interp(&c, 3.0), Some(4.0));
        assert_eq!(interp(&c, 3.5), None);
        assert_eq!(interp(&c, -0.1), None);
    }

    #[test]
    fn trends_never_pass_vacuously() {
        let df = good_summary();
        let none: HashMap<String, DataFrame> = HashMap::new();
        // one usable case left: s3 ok, "bad" failed
        let slope =
            one("{ name: s, kind: slope, x: sigma0_mpa, y: peak1_mpa, expected: 1, tolerance: 1, cases: [s3, bad] }");
        let r = run(&[slope], &df, &none);
        assert!(!r[0].passed(), "{r:?}");
        assert!(
            r[0].value.contains("only 1 usable case, needs at least 2"),
            "{}",
            r[0].value
        );
        assert!(r[0].value.contains("excluded failed: bad"), "{}", r[0].value);
        // where matches nothing
        let mono = one(
            "{ name: m, kind: monotonic, x: sigma0_mpa, y: peak1_mpa, direction: increasing, where: { orientation: diagonal } }",
        );
        let r = run(&[mono], &df, &none);
        assert!(!r[0].passed() && r[0].value.contains("only 0 usable cases"), "{r:?}");
        // a row without x is not part of the sweep: it does not count (and is named)
        let gaps = df!(
            "case" => ["a", "b", "c"],
            "x" => [Some(1.0), Some(2.0), None],
            "y" => [Some(1.0), None, Some(5.0)],
        )
        .unwrap();
        let mono = one("{ name: m, kind: monotonic, x: x, y: y, direction: increasing, cases: [a, c] }");
        let r = run(&[mono], &gaps, &none);
        assert!(!r[0].passed() && r[0].value.contains("only 1 usable case"), "{r:?}");
        assert!(r[0].value.contains("skipped, no x: c"), "{r:?}");
        // a row with x but without y (metric not extracted) fails the trend
        let mono = one("{ name: m, kind: monotonic, x: x, y: y, direction: increasing }");
        let r = run(&[mono], &gaps, &none);
        assert!(!r[0].passed() && r[0].value.contains("violated: no y for b"), "{r:?}");
        let bounds = one("{ name: b, kind: bounds, expr: peak1_mpa, max: 100, cases: [bad] }");
        let r = run(&[bounds], &df, &none);
        assert_eq!(r.len(), 1);
        assert!(
            !r[0].passed() && r[0].cases == "-" && r[0].value.contains("needs at least 1"),
            "{r:?}"
        );
        let eq = one("{ name: e, kind: equals, column: orientation, value: x, where: { status: failed } }");
        assert!(!run(&[eq], &df, &none)[0].passed());
        // ordering with a failed side
        let ord = one("{ name: o, kind: ordering, series: pw_A_mpa, higher: k480, lower: bad }");
        let r = run(&[ord], &df, &series(0.0));
        assert!(!r[0].passed() && r[0].value.contains("case bad failed"), "{r:?}");
    }

    #[test]
    fn config_errors() {
        let df = good_summary();
        let none = HashMap::new();
        let err = |y: &str| evaluate(&[one(y)], &df, &none).unwrap_err();
        let e = err("{ name: b, kind: bounds, expr: peak1_mpa - sigma0, min: 0 }");
        assert_eq!(
            e.to_string(),
            "check 'b': unknown column 'sigma0' in the summary; available columns: case, label, status, \
             sigma0_mpa, peak1_mpa, fracture_length_mm, orientation"
        );
        assert!(
            matches!(err("{ name: s, kind: slope, x: sigma, y: peak1_mpa, expected: 1, tolerance: 0 }"),
            CheckError::UnknownColumn { column, .. } if column == "sigma")
        );
        assert!(
            matches!(err("{ name: e, kind: equals, column: c, value: 1, where: { nope: 1 } }"),
            CheckError::UnknownColumn { column, .. } if column == "nope")
        );
        assert!(
            matches!(err("{ name: e, kind: equals, column: orientation, value: 1, cases: [s9] }"),
            CheckError::UnknownCase { case, .. } if case == "s9")
        );
        assert!(matches!(err("{ name: b, kind: bounds, expr: orientation, min: 0 }"),
            CheckError::NotNumeric { column, .. } if column == "orientation"));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: peak1_mpa }"),
            CheckError::Invalid { .. }
        ));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: peak1_mpa, min: 2, max: 1 }"),
            CheckError::Invalid { .. }
        ));
        assert!(matches!(
            err("{ name: b, kind: bounds, expr: 'peak1_mpa +', min: 0 }"),
            CheckError::Expr { .. }
        ));
        let amb = df!("case" => ["a", "b"], "label" => ["same", "same"], "status" => ["ok", "ok"]).unwrap();
        let o = one("{ name: o, kind: ordering, series: p, higher: same, lower: a }");
        assert!(matches!(
            evaluate(&[o], &amb, &none).unwrap_err(),
            CheckError::AmbiguousCase { .. }
        ));
        let no_case = df!("id" => ["a"]).unwrap();
        assert!(matches!(
            evaluate(&[], &no_case, &none).unwrap_err(),
            CheckError::Summary(_)
        ));
    }
}
