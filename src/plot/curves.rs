//! Line plots: time series of all cases overlaid and profiles along a cut line, each curve
//! with an optional dashed reference level. A profile whose few extreme values dwarf the
//! rest (the volumetric strain in a fracture's own elements, a hundred times the
//! matrix's) gets a second panel zoomed on the rest, with the points beyond it marked.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    check_size, fmt_tick, font_px, non_degenerate, register_fonts, render_png, render_svg, write_pair, PlotError, FONT,
    PALETTE,
};

/// One case's curve: `y(t)` with an optional level drawn as a dashed horizontal line in the
/// curve's colour (e.g. pw0 + σ0 (+ σ_cr) in MPa). For profiles `t` holds the distance (mm).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curve {
    pub label: String,
    pub t: Vec<f64>,
    pub y: Vec<f64>,
    pub reference: Option<f64>,
    /// The palette entry (so that curves of one case share a colour); by default the
    /// curve's position.
    pub colour: Option<usize>,
    /// 0 draws a solid line, 1 long dashes, 2 and more ever shorter ones (e.g. one per
    /// output time of a profile).
    pub dash: u8,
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
    let fs = font_px(size.0, size.1);
    let panel = Panel {
        caption: title,
        caption_px: 1.25 * fs,
        x_label,
        y_label,
        bounds: curve_bounds(curves)?,
        clip: false,
        band: None,
        legend: true,
        fs,
    };
    let (png, ()) = render_png(size, |root| draw_single(root, curves, &panel))?;
    let svg = render_svg(size, |root| draw_single(root, curves, &panel))?;
    write_pair(stem, &png, &svg)
}

/// A profile along a cut line (x = the distance along it in mm, held in `Curve::t`), all
/// cases overlaid, drawn as [`time_series`]. When a few extreme values dwarf the rest
/// ([`zoom_range`]), the figure is a third taller and has two panels: the full range above,
/// with the zoomed range shaded, and below the zoom, where the points beyond it sit on its
/// edge, marked ▲ (above) or ▼ (below), and a note gives their count and extreme value.
pub fn profile(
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
    let Some(zoom) = zoom_range(curves) else {
        return time_series(stem, title, x_label, y_label, curves, size);
    };
    // The font of the figure as drawn unsplit, for both panels.
    let fs = font_px(size.0, size.1);
    let size = (size.0, size.1 + size.1 / 3);
    let [x0, x1, ..] = bounds;
    let pad = 0.05 * (zoom.1 - zoom.0);
    let full = Panel {
        caption: title,
        caption_px: 1.25 * fs,
        x_label: "",
        y_label,
        bounds,
        clip: false,
        band: Some(zoom),
        legend: false,
        fs,
    };
    let note = off_scale_note(curves, zoom);
    let zoomed = Panel {
        caption: &note,
        caption_px: fs,
        x_label,
        y_label,
        bounds: [x0, x1, zoom.0 - pad, zoom.1 + pad],
        clip: true,
        band: None,
        legend: true,
        fs,
    };
    let (png, ()) = render_png(size, |root| draw_split(root, curves, &full, &zoomed))?;
    let svg = render_svg(size, |root| draw_split(root, curves, &full, &zoomed))?;
    write_pair(stem, &png, &svg)
}

/// One panel filling the figure.
fn draw_single<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    curves: &[Curve],
    panel: &Panel,
) -> Result<(), PlotError> {
    let y_area = y_label_area(root, &[panel.bounds], panel.fs)?;
    draw_curves(root, curves, panel, y_area)
}

/// The full-range panel on the upper two fifths, the zoomed one below.
fn draw_split<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    curves: &[Curve],
    full: &Panel,
    zoomed: &Panel,
) -> Result<(), PlotError> {
    let (_, h) = root.dim_in_pixel();
    // One label area for both, so that their x axes line up.
    let y_area = y_label_area(root, &[full.bounds, zoomed.bounds], full.fs)?;
    let (upper, lower) = root.split_vertically(h * 2 / 5);
    draw_curves(&upper, curves, full, y_area)?;
    draw_curves(&lower, curves, zoomed, y_area)
}

/// How many times the full y range must exceed the zoomed one for a profile to get a
/// zoomed panel.
const ZOOM_RATIO: f64 = 8.0;

/// The y range of the values away from a few extremes, if there are such extremes: the
/// 2nd to 98th percentile of the finite values, widened by a quarter of its span on each
/// side (within the data), when the full range is more than [`ZOOM_RATIO`] times wider.
/// None for fewer than 20 points, or when the percentiles coincide (the extremes are then
/// all there is to see).
fn zoom_range(curves: &[Curve]) -> Option<(f64, f64)> {
    let mut v: Vec<f64> = curves
        .iter()
        .flat_map(|c| c.t.iter().zip(&c.y))
        .filter(|(t, y)| t.is_finite() && y.is_finite())
        .map(|(_, &y)| y)
        .collect();
    if v.len() < 20 {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    let (lo, hi) = (q(0.02), q(0.98));
    let span = hi - lo;
    if span <= 0.0 {
        return None;
    }
    let (min, max) = (v[0], v[v.len() - 1]);
    let zoom = ((lo - 0.25 * span).max(min), (hi + 0.25 * span).min(max));
    (max - min > ZOOM_RATIO * (zoom.1 - zoom.0)).then_some(zoom)
}

/// The zoomed panel's caption: the points beyond it on each side, with the extreme value
/// and where it lies (x in mm, as profiles have it).
fn off_scale_note(curves: &[Curve], zoom: (f64, f64)) -> String {
    let points = || {
        curves
            .iter()
            .flat_map(|c| c.t.iter().copied().zip(c.y.iter().copied()))
            .filter(|(t, y)| t.is_finite() && y.is_finite())
    };
    let side = |above: bool| {
        let beyond = |&(_, y): &(f64, f64)| if above { y > zoom.1 } else { y < zoom.0 };
        let n = points().filter(beyond).count();
        let extreme = if above {
            points().filter(beyond).max_by(|a, b| a.1.total_cmp(&b.1))
        } else {
            points().filter(beyond).min_by(|a, b| a.1.total_cmp(&b.1))
        };
        extreme.map(|(t, y)| {
            let (mark, word, extreme) = if above {
                ('▲', "above", "max")
            } else {
                ('▼', "below", "min")
            };
            format!(
                "{mark} {n} point{} {word} ({extreme} {} at {} mm)",
                if n == 1 { "" } else { "s" },
                fmt_tick(y, y.abs() / 10.0),
                fmt_tick(t, t.abs()),
            )
        })
    };
    let beyond: Vec<String> = [side(true), side(false)].into_iter().flatten().collect();
    format!("zoomed; off scale: {}", beyond.join(", "))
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

/// One chart of a figure.
struct Panel<'a> {
    caption: &'a str,
    caption_px: f64,
    /// Empty: tick labels only (a panel above another one).
    x_label: &'a str,
    y_label: &'a str,
    /// `[x0, x1, y0, y1]`.
    bounds: [f64; 4],
    /// Points beyond the y range are drawn on its edge and marked ▲ or ▼.
    clip: bool,
    /// A y range shaded across the panel (where the zoomed panel looks).
    band: Option<(f64, f64)>,
    legend: bool,
    /// Base font size (px) of the figure.
    fs: f64,
}

/// Width (px) left of a panel for its y tick labels (as wide as the widest of them over
/// every panel of `bounds`) and its axis description.
fn y_label_area<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    bounds: &[[f64; 4]],
    fs: f64,
) -> Result<i32, PlotError> {
    let style: TextStyle = (FONT, fs).into();
    let mut widest = 0;
    for b in bounds {
        let span = b[3] - b[2];
        for f in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let (w, _) = root.estimate_text_size(&fmt_tick(b[2] + f * span, span), &style)?;
            widest = widest.max(w);
        }
    }
    Ok((widest as f64 + 2.4 * fs).max(4.2 * fs).round() as i32)
}

/// Draws one panel with `y_area` px left of it for the y axis.
fn draw_curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    curves: &[Curve],
    panel: &Panel,
    y_area: i32,
) -> Result<(), PlotError> {
    let (b, fs) = (panel.bounds, panel.fs);
    let (w, h) = root.dim_in_pixel();
    let line_w = (fs / 8.0).round().max(1.0) as u32;
    let x_area = if panel.x_label.is_empty() { fs * 1.8 } else { fs * 3.0 };
    let mut chart = ChartBuilder::on(root)
        .caption(panel.caption, (FONT, panel.caption_px))
        .margin((fs * 0.8) as i32)
        .margin_right((fs * 1.6) as i32)
        .x_label_area_size(x_area as i32)
        .y_label_area_size(y_area)
        .build_cartesian_2d(b[0]..b[1], b[2]..b[3])?;
    let (xs, ys) = (b[1] - b[0], b[3] - b[2]);
    let xf = move |v: &f64| fmt_tick(*v, xs);
    let yf = move |v: &f64| fmt_tick(*v, ys);
    chart
        .configure_mesh()
        .x_desc(panel.x_label)
        .y_desc(panel.y_label)
        .x_labels(((w as f64 / (fs * 6.0)) as usize).clamp(3, 12))
        .y_labels(((h as f64 / (fs * 3.0)) as usize).clamp(3, 12))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, fs))
        .axis_desc_style((FONT, fs * 1.05))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    if let Some((lo, hi)) = panel.band {
        let shade = RGBColor(255, 200, 120).mix(0.35).filled();
        chart.draw_series(std::iter::once(Rectangle::new([(b[0], lo), (b[1], hi)], shade)))?;
    }
    let (y0, y1) = (b[2], b[3]);
    let marker = (fs * 0.35).round() as i32;

    for (i, c) in curves.iter().enumerate() {
        let col = PALETTE[c.colour.unwrap_or(i) % PALETTE.len()];
        let style = col.stroke_width(line_w);
        // Dash length and gap in pixels (none for a solid line).
        let dash = (c.dash > 0).then(|| {
            let on = (fs * 1.2 / c.dash as f64).max(2.0) as i32;
            (on, (on / 2).max(2))
        });
        if let Some(r) = c.reference.filter(|r| r.is_finite()) {
            let dash = (fs * 0.6) as i32;
            chart.draw_series(DashedLineSeries::new([(b[0], r), (b[1], r)], dash, dash / 2 + 1, style))?;
        }
        // Runs of finite points: a NaN (failed step) breaks the line.
        let mut run: Vec<(f64, f64)> = Vec::new();
        let pts = c.t.iter().zip(&c.y).map(|(&t, &y)| (t, y));
        if panel.clip {
            let beyond = pts.clone().filter(|&(t, y)| t.is_finite() && (y > y1 || y < y0));
            chart.draw_series(beyond.map(|(t, y)| {
                let (edge, tip) = if y > y1 { (y1, -marker) } else { (y0, marker) };
                EmptyElement::at((t, edge))
                    + Polygon::new(vec![(-marker, -tip / 4), (marker, -tip / 4), (0, tip)], col.filled())
            }))?;
        }
        let pts = pts.map(|(t, y)| if panel.clip { (t, y.clamp(y0, y1)) } else { (t, y) });
        for p in pts.chain(std::iter::once((f64::NAN, f64::NAN))) {
            if p.0.is_finite() && p.1.is_finite() {
                run.push(p);
            } else if !run.is_empty() {
                if run.len() == 1 {
                    chart.draw_series(std::iter::once(Circle::new(run[0], line_w + 1, col.filled())))?;
                } else if let Some((on, off)) = dash {
                    chart.draw_series(DashedLineSeries::new(std::mem::take(&mut run), on, off, style))?;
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
            .legend(move |(x, y)| {
                // Two strokes with a gap between them for a dashed curve, touching for a solid one.
                let (a, b) = dash.map_or((legend_len / 2, legend_len / 2), |_| {
                    (legend_len * 2 / 5, legend_len * 3 / 5)
                });
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (a, 0)], style)
                    + PathElement::new(vec![(b, 0), (legend_len, 0)], style)
            });
    }
    if panel.legend && !curves.is_empty() {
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
            "distance along y = 0 (mm)",
            "p_w (MPa)",
            &cs,
            (700, 450),
        )
        .unwrap();
        check_outputs(&stem, (700, 450));
    }

    /// ε_v along a cut: ±1e-3 in the matrix, 0.2 in the fracture's own elements.
    fn strain_profile() -> Curve {
        let s: Vec<f64> = (0..=400).map(|i| i as f64 * 0.125).collect();
        let y = s
            .iter()
            .map(|&x| {
                if (x - 25.0).abs() < 0.2 {
                    0.2
                } else {
                    1e-3 * (x / 5.0).sin()
                }
            })
            .collect();
        Curve {
            label: "ev".into(),
            t: s,
            y,
            reference: None,
            ..Default::default()
        }
    }

    #[test]
    fn a_profile_whose_peak_dwarfs_the_rest_gets_a_zoomed_panel() {
        let curves = [strain_profile()];
        let (lo, hi) = zoom_range(&curves).expect("a zoom");
        assert!(
            (-1.6e-3..-0.9e-3).contains(&lo) && (0.9e-3..1.6e-3).contains(&hi),
            "{lo} … {hi}"
        );
        let note = off_scale_note(&curves, (lo, hi));
        assert_eq!(note, "zoomed; off scale: ▲ 3 points above (max 0.2 at 25.1 mm)");
        let stem = out_dir().join("profile_zoomed");
        profile(
            &stem,
            "Volumetric strain along AB",
            "distance along AB (mm)",
            "ε_v (-)",
            &curves,
            (1000, 650),
        )
        .unwrap();
        check_outputs(&stem, (1000, 866));
        // A profile without such extremes, or whose extremes are all there is, gets none.
        assert_eq!(zoom_range(&super::super::fixtures::curves()), None);
        let mut spike = strain_profile();
        spike.y.iter_mut().for_each(|y| *y = if *y == 0.2 { 1.0 } else { 0.0 });
        assert_eq!(zoom_range(&[spike]), None);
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
            ..Default::default()
        }];
        assert!(matches!(
            time_series(&stem, "", "", "", &empty, (400, 300)),
            Err(PlotError::Input(_))
        ));
        assert!(!with_ext(&stem, "png").exists());
    }
}
