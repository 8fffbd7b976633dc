//! Line plots: time series of all cases overlaid and profiles along a cut line, each curve
//! with an optional dashed reference level.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    check_size, fmt_tick, font_px, non_degenerate, register_fonts, render_png, render_svg, write_pair, PlotError, FONT,
    PALETTE,
};

/// One case's curve: `y(t)` with an optional level drawn as a dashed horizontal line in the
/// curve's colour (e.g. pw0 + σ0 (+ σ_cr) in MPa). For profiles `t` holds the distance (mm).
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub label: String,
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    pub reference: Option<f64>,
}

/// Injection pressure against time, all cases overlaid, one legend entry per case
/// (Figs. 7a, 8a, 10 of the paper). Non-finite points break a curve instead of being drawn.
pub fn time_series(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    size: (u32, u32),
) -> Result<(), PlotError> {
    register_fonts()?;
    check_size(size)?;
    let bounds = curve_bounds(curves)?;
    let (png, ()) = render_png(size, |root| draw_curves(root, title, x_label, y_label, curves, bounds))?;
    let svg = render_svg(size, |root| draw_curves(root, title, x_label, y_label, curves, bounds))?;
    write_pair(stem, &png, &svg)
}

/// A profile along a cut line (x = distance along the cut in mm, held in `Curve::t`), all
/// cases overlaid; the same drawing as [`time_series`] with the x axis labelled accordingly.
pub fn profile(stem: &Path, title: &str, y_label: &str, curves: &[Curve], size: (u32, u32)) -> Result<(), PlotError> {
    time_series(stem, title, "distance along the cut (mm)", y_label, curves, size)
}

/// Finite data bounds `[x0, x1, y0, y1]` over all curves and reference levels.
fn curve_bounds(curves: &[Curve]) -> Result<[f64; 4], PlotError> {
    let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for c in curves {
        if c.t.len() != c.y.len() {
            return Err(PlotError::Input(format!(
                "curve '{}' has {} times but {} values",
                c.label,
                c.t.len(),
                c.y.len()
            )));
        }
        for (&t, &y) in c.t.iter().zip(&c.y) {
            if t.is_finite() && y.is_finite() {
                b = [b[0].min(t), b[1].max(t), b[2].min(y), b[3].max(y)];
            }
        }
    }
    if !b[0].is_finite() {
        return Err(PlotError::Input("no curve has a finite point".into()));
    }
    for r in curves.iter().filter_map(|c| c.reference).filter(|r| r.is_finite()) {
        b[2] = b[2].min(r);
        b[3] = b[3].max(r);
    }
    let (x0, x1) = non_degenerate(b[0], b[1]);
    let (y0, y1) = non_degenerate(b[2], b[3]);
    let pad = 0.05 * (y1 - y0);
    Ok([x0, x1, y0 - pad, y1 + pad])
}

/// The legend corner whose quarter of the plot holds the fewest data points.
fn emptiest_corner(curves: &[Curve], b: [f64; 4]) -> SeriesLabelPosition {
    let mut count = [0usize; 4]; // UL, UR, LL, LR
    for c in curves {
        for (&t, &y) in c.t.iter().zip(&c.y) {
            if !(t.is_finite() && y.is_finite()) {
                continue;
            }
            let u = (t - b[0]) / (b[1] - b[0]);
            let v = (y - b[2]) / (b[3] - b[2]);
            let right = u > 0.5;
            let upper = v > 0.5;
            count[usize::from(!upper) * 2 + usize::from(right)] += 1;
        }
        if let Some(r) = c.reference.filter(|r| r.is_finite()) {
            let upper = (r - b[2]) / (b[3] - b[2]) > 0.5;
            let k = usize::from(!upper) * 2;
            count[k] += 10;
            count[k + 1] += 10;
        }
    }
    let best = (0..4).min_by_key(|&k| count[k]).unwrap_or(1);
    [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ][best]
        .clone()
}

fn draw_curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    b: [f64; 4],
) -> Result<(), PlotError> {
    let (w, h) = root.dim_in_pixel();
    let fs = font_px(w, h);
    let line_w = (fs / 8.0).round().max(1.0) as u32;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, fs * 1.25))
        .margin((fs * 0.8) as i32)
        .margin_right((fs * 1.6) as i32)
        .x_label_area_size((fs * 3.0) as i32)
        .y_label_area_size((fs * 4.2) as i32)
        .build_cartesian_2d(b[0]..b[1], b[2]..b[3])?;
    let (xs, ys) = (b[1] - b[0], b[3] - b[2]);
    let xf = move |v: &f64| fmt_tick(*v, xs);
    let yf = move |v: &f64| fmt_tick(*v, ys);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(((w as f64 / (fs * 6.0)) as usize).clamp(3, 12))
        .y_labels(((h as f64 / (fs * 3.0)) as usize).clamp(3, 12))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, fs))
        .axis_desc_style((FONT, fs * 1.05))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;

    for (i, c) in curves.iter().enumerate() {
        let col = PALETTE[i % PALETTE.len()];
        let style = col.stroke_width(line_w);
        if let Some(r) = c.reference.filter(|r| r.is_finite()) {
            let dash = (fs * 0.6) as i32;
            chart.draw_series(DashedLineSeries::new([(b[0], r), (b[1], r)], dash, dash / 2 + 1, style))?;
        }
        // Runs of finite points: a NaN (failed step) breaks the line.
        let mut run: Vec<(f64, f64)> = Vec::new();
        let pts = c.t.iter().zip(&c.y).map(|(&t, &y)| (t, y));
        for p in pts.chain(std::iter::once((f64::NAN, f64::NAN))) {
            if p.0.is_finite() && p.1.is_finite() {
                run.push(p);
            } else if !run.is_empty() {
                if run.len() == 1 {
                    chart.draw_series(std::iter::once(Circle::new(run[0], line_w + 1, col.filled())))?;
                } else {
                    chart.draw_series(LineSeries::new(run.drain(..), style))?;
                }
                run.clear();
            }
        }
        // A zero-length series carries the legend entry (one per case, even an empty one).
        let legend_len = (fs * 1.6) as i32;
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(c.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + legend_len, y)], style));
    }
    if !curves.is_empty() {
        chart
            .configure_series_labels()
            .position(emptiest_corner(curves, b))
            .label_font((FONT, fs * 0.95))
            .margin((fs * 0.8) as i32)
            .legend_area_size((fs * 2.2) as i32)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{check_outputs, curves, out_dir};
    use super::super::with_ext;
    use super::*;

    #[test]
    fn time_series_renders() {
        let stem = out_dir().join("time_series");
        let size = (900, 560);
        time_series(
            &stem,
            "Injection pressure, t = 0 … 490 s",
            "time (s)",
            "p_inj (MPa)",
            &curves(),
            size,
        )
        .unwrap();
        check_outputs(&stem, size);
    }

    #[test]
    fn profile_renders_and_nan_breaks_line() {
        let stem = out_dir().join("profile");
        let mut cs = curves();
        cs[1].y[20] = f64::NAN;
        cs[2].reference = None;
        profile(
            &stem,
            "Pore pressure along y = 0, t = 120 s",
            "p_w (MPa)",
            &cs,
            (700, 450),
        )
        .unwrap();
        check_outputs(&stem, (700, 450));
    }

    #[test]
    fn time_series_rejects_bad_input() {
        let stem = out_dir().join("never_written");
        let mut cs = curves();
        cs[0].y.pop();
        assert!(matches!(
            time_series(&stem, "", "", "", &cs, (400, 300)),
            Err(PlotError::Input(_))
        ));
        let empty = [Curve {
            label: "x".into(),
            t: vec![],
            y: vec![],
            reference: None,
        }];
        assert!(matches!(
            time_series(&stem, "", "", "", &empty, (400, 300)),
            Err(PlotError::Input(_))
        ));
        assert!(!with_ext(&stem, "png").exists());
    }
}
