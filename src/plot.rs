//! Figures for parameter studies: time series / profiles of all cases overlaid, and nodal
//! fields drawn on the real Q4 mesh, side by side with a shared colour bar.
//!
//! Every figure is written twice with the same stem, `stem.png` (raster, for a quick look)
//! and `stem.svg` (vector, for the paper). Both are rendered in memory first and then each
//! is written to a temporary file in the target folder and renamed, so a reader never sees
//! a half-written figure and a failed render leaves the old pair untouched. Text is drawn
//! with the DejaVu Sans font bundled in the binary, so no system font is looked up.
//!
//! The functions take plain data only; reading result files is the caller's job.

use std::ffi::OsString;
use std::fmt;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

/// Re-exported so callers of [`colour`] need not name plotters.
pub use plotters::style::RGBColor;

/// Font family name under which the bundled DejaVu Sans is registered.
const FONT: &str = "sans-serif";

/// How finely quads are split into bilinear sub-cells: about one per `sub_px` pixels, at most
/// `budget` polygons per panel. The SVG gets coarser tiles to keep the file small.
#[derive(Clone, Copy)]
struct Detail {
    sub_px: f64,
    budget: usize,
}
const PNG_DETAIL: Detail = Detail {
    sub_px: 4.0,
    budget: 150_000,
};
const SVG_DETAIL: Detail = Detail {
    sub_px: 5.0,
    budget: 25_000,
};

/// Anything that can go wrong while drawing or writing a figure.
#[derive(Debug)]
pub enum PlotError {
    /// Reading or writing a file failed.
    Io { path: PathBuf, source: io::Error },
    /// The bundled font could not be registered.
    Font(String),
    /// A drawing backend failed (plotters' error text).
    Draw(String),
    /// PNG encoding failed.
    Encode(String),
    /// The data cannot be drawn (mismatched lengths, nothing finite, figure too small, ...).
    Input(String),
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
            PlotError::Font(m) => write!(f, "font: {m}"),
            PlotError::Draw(m) => write!(f, "drawing failed: {m}"),
            PlotError::Encode(m) => write!(f, "PNG encoding failed: {m}"),
            PlotError::Input(m) => write!(f, "cannot plot: {m}"),
        }
    }
}

impl std::error::Error for PlotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlotError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// Registers the bundled DejaVu Sans (regular and bold) as `"sans-serif"`, once per process.
///
/// Every plotting function calls it; calling it again is a no-op returning the first outcome.
pub fn register_fonts() -> Result<(), PlotError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "bundled DejaVu Sans regular is not a valid font".to_string())?;
        register_font(FONT, FontStyle::Bold, dejavu::sans::bold())
            .map_err(|_| "bundled DejaVu Sans bold is not a valid font".to_string())
    })
    .clone()
    .map_err(PlotError::Font)
}

// ---------------------------------------------------------------------------------------------
// Colour
// ---------------------------------------------------------------------------------------------

/// Viridis sampled at 0, 0.1, ..., 1 (matplotlib); interpolated linearly in between.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// Colour of `v` on the viridis map over `range` (dark purple at the low end, yellow at the
/// high end; perceptually ordered and monotone in luminance, so it reads in grey print too).
/// Values outside the range are clamped; NaN is drawn mid-grey; an empty range maps to the middle.
pub fn colour(v: f64, range: (f64, f64)) -> RGBColor {
    if v.is_nan() {
        return RGBColor(128, 128, 128);
    }
    let [r, g, b] = colour_f(v, range).map(|c| c.round() as u8);
    RGBColor(r, g, b)
}

/// Unquantised [`colour`] (sRGB channels in 0..=255) of a non-NaN value.
fn colour_f(v: f64, range: (f64, f64)) -> [f64; 3] {
    let (lo, hi) = range;
    let s = if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let x = s * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [0, 1, 2].map(|k| a[k] as f64 + f * (b[k] as f64 - a[k] as f64))
}

/// Qualitative palette for curves (Tableau 10), cycled.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

// ---------------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------------

/// `stem` with `ext` appended (not replaced: stems like `case_1.5MPa` keep their dot).
fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s: OsString = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let io_err = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io_err)?;
    let name = path
        .file_name()
        .ok_or_else(|| PlotError::Input(format!("{} has no file name", path.display())))?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{}.tmp-{}-{n}", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

fn check_size(size: (u32, u32)) -> Result<(), PlotError> {
    if size.0 < 50 || size.1 < 50 || size.0 > 20_000 || size.1 > 20_000 {
        return Err(PlotError::Input(format!(
            "figure size {}x{} px is out of 50..20000",
            size.0, size.1
        )));
    }
    Ok(())
}

/// Renders with `draw` into an RGB buffer and encodes it as PNG; returns the PNG bytes and
/// whatever `draw` returned.
fn render_png<R>(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<R, PlotError>,
) -> Result<(Vec<u8>, R), PlotError> {
    use image::ImageEncoder;
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    let out = {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        let out = draw(&root)?;
        root.present()?;
        out
    };
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&rgb, size.0, size.1, image::ColorType::Rgb8)
        .map_err(|e| PlotError::Encode(e.to_string()))?;
    Ok((png, out))
}

/// Renders with `draw` into an SVG document.
fn render_svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

/// Writes both renderings; both are complete in memory before either file is touched.
fn write_pair(stem: &Path, png: &[u8], svg: &str) -> Result<(), PlotError> {
    write_atomic(&with_ext(stem, "png"), png)?;
    write_atomic(&with_ext(stem, "svg"), svg.as_bytes())
}

/// Base font size in pixels for a figure or panel of `w × h` pixels.
fn font_px(w: u32, h: u32) -> f64 {
    (w.min(h) as f64 / 30.0).clamp(11.0, 30.0)
}

/// Tick label: enough decimals for any 1-2-5 tick step plotters picks over `span` (it picks at
/// most a dozen ticks), trailing zeros dropped; scientific notation for extreme magnitudes.
fn fmt_tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let step = (span.abs() / 50.0).max(f64::MIN_POSITIVE);
    let mag = v.abs().max(span.abs());
    if !(1e-3..1e6).contains(&mag) {
        return if v == 0.0 { "0".into() } else { format!("{v:.2e}") };
    }
    let decimals = (-step.log10().floor()).clamp(0.0, 10.0) as usize;
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

/// `(lo, hi)` widened when empty so that plotters gets a usable axis range.
fn non_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    if hi > lo {
        (lo, hi)
    } else {
        let d = if lo.abs() > 0.0 { lo.abs() * 0.05 } else { 1.0 };
        (lo - d, hi + d)
    }
}

// ---------------------------------------------------------------------------------------------
// Curves
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Field maps
// ---------------------------------------------------------------------------------------------

/// One panel: a nodal field on a Q4 mesh (nodes in m, cells counter-clockwise).
#[derive(Clone, Debug)]
pub struct FieldMap<'a> {
    pub title: String,
    pub nodes: &'a [[f64; 2]],
    pub cells: &'a [[usize; 4]],
    pub values: &'a [f64],
    pub range: (f64, f64),
}

/// Several nodal fields side by side (one panel per case) on the real mesh geometry, axes
/// in mm with equal aspect and a shared colour bar (over the union of the maps' ranges).
/// `mirror` also draws the mirror image about x = 0 (the model is a half domain with its
/// symmetry axis at x = 0); `window` = `[x0, x1, y0, y1]` in m zooms in (in displayed,
/// i.e. mirrored, coordinates). Each quad is split into bilinear sub-cells, so the colour
/// follows the Q4 interpolation of the nodal values.
pub fn field_maps(
    stem: &Path,
    maps: &[FieldMap],
    mirror: bool,
    window: Option<[f64; 4]>,
    size: (u32, u32),
) -> Result<(), PlotError> {
    field_maps_labelled(stem, maps, "", mirror, window, size)
}

/// [`field_maps`] with a quantity name on the colour bar (e.g. `"damage d (-)"`).
pub fn field_maps_labelled(
    stem: &Path,
    maps: &[FieldMap],
    bar_label: &str,
    mirror: bool,
    window: Option<[f64; 4]>,
    size: (u32, u32),
) -> Result<(), PlotError> {
    register_fonts()?;
    check_size(size)?;
    let (png, _) = render_png(size, |root| {
        draw_field_maps(root, maps, bar_label, mirror, window, PNG_DETAIL)
    })?;
    let svg = render_svg(size, |root| {
        draw_field_maps(root, maps, bar_label, mirror, window, SVG_DETAIL).map(|_| ())
    })?;
    // Without anti-aliasing of the tile edges, SVG viewers show no hairline seams between cells.
    let svg = svg.replace("<polygon ", "<polygon shape-rendering=\"crispEdges\" ");
    write_pair(stem, &png, &svg)
}

fn validate_map(m: &FieldMap) -> Result<(), PlotError> {
    let bad = |what: String| Err(PlotError::Input(format!("field map '{}': {what}", m.title)));
    if m.values.len() != m.nodes.len() {
        return bad(format!("{} values for {} nodes", m.values.len(), m.nodes.len()));
    }
    if let Some(c) = m.cells.iter().find(|c| c.iter().any(|&n| n >= m.nodes.len())) {
        return bad(format!("cell {c:?} refers to a node past {}", m.nodes.len()));
    }
    if m.nodes.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return bad("a node has a non-finite coordinate".into());
    }
    if !(m.range.0.is_finite() && m.range.1.is_finite()) {
        return bad(format!("colour range {:?} is not finite", m.range));
    }
    if m.cells.is_empty() {
        return bad("no cells".into());
    }
    Ok(())
}

/// Displayed extent `[x0, x1, y0, y1]` in m of one map.
fn map_extent(m: &FieldMap, mirror: bool, window: Option<[f64; 4]>) -> [f64; 4] {
    if let Some(w) = window {
        return w;
    }
    let mut e = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for c in m.cells {
        for &n in c {
            let [x, y] = m.nodes[n];
            e = [e[0].min(x), e[1].max(x), e[2].min(y), e[3].max(y)];
            if mirror {
                e = [e[0].min(-x), e[1].max(-x), e[2], e[3]];
            }
        }
    }
    let (x0, x1) = non_degenerate(e[0], e[1]);
    let (y0, y1) = non_degenerate(e[2], e[3]);
    [x0, x1, y0, y1]
}

/// Pixel rectangle `[x0, y0, x1, y1]` of a plotting area (x1, y1 exclusive).
type PixelRect = [i32; 4];

fn pixel_rect<DB: DrawingBackend, CT: CoordTranslate>(a: &DrawingArea<DB, CT>) -> PixelRect {
    let (xr, yr) = a.get_pixel_range();
    [xr.start, yr.start, xr.end, yr.end]
}

/// Draws all panels and the colour bar; returns each panel's plotting rectangle in pixels.
fn draw_field_maps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    maps: &[FieldMap],
    bar_label: &str,
    mirror: bool,
    window: Option<[f64; 4]>,
    detail: Detail,
) -> Result<Vec<PixelRect>, PlotError> {
    if maps.is_empty() {
        return Err(PlotError::Input("no field maps given".into()));
    }
    for m in maps {
        validate_map(m)?;
    }
    if let Some(w) = window {
        if !(w.iter().all(|v| v.is_finite()) && w[1] > w[0] && w[3] > w[2]) {
            return Err(PlotError::Input(format!(
                "zoom window {w:?} must be [x0, x1, y0, y1] with x0 < x1, y0 < y1"
            )));
        }
    }
    let lo = maps
        .iter()
        .map(|m| m.range.0.min(m.range.1))
        .fold(f64::INFINITY, f64::min);
    let hi = maps
        .iter()
        .map(|m| m.range.0.max(m.range.1))
        .fold(f64::NEG_INFINITY, f64::max);
    let range = non_degenerate(lo, hi);

    let (w, h) = root.dim_in_pixel();
    let n = maps.len() as u32;
    let fs = font_px(w / n, h).min(h as f64 / 24.0).max(10.0);
    // Colour bar column: gap, bar, tick labels as wide as the widest likely label, bar label.
    let span = range.1 - range.0;
    let tick_style: TextStyle = (FONT, fs).into();
    let mut tick_w = 0;
    for f in [0.0, 0.25, 0.5, 0.75, 1.0, 0.1, 0.9] {
        tick_w = tick_w.max(
            root.estimate_text_size(&fmt_tick(range.0 + f * span, span), &tick_style)?
                .0,
        );
    }
    let label_w = if bar_label.is_empty() { 0 } else { (fs * 2.0) as u32 };
    let bar_w = (fs * 2.1) as u32 + tick_w + (fs * 1.0) as u32 + label_w;
    if w <= bar_w + 40 * n {
        return Err(PlotError::Input(format!(
            "figure width {w} px is too small for {n} panels"
        )));
    }
    let (panels_area, bar_area) = root.split_horizontally(w - bar_w);
    let mut rects = Vec::with_capacity(maps.len());
    for (m, area) in maps.iter().zip(panels_area.split_evenly((1, maps.len()))) {
        rects.push(draw_panel(
            &area,
            m,
            map_extent(m, mirror, window),
            mirror,
            range,
            fs,
            detail,
        )?);
    }
    let top = rects.iter().map(|r| r[1]).min().unwrap_or(0);
    let bottom = rects.iter().map(|r| r[3]).max().unwrap_or(h as i32);
    draw_colour_bar(&bar_area, range, bar_label, top, bottom, fs)?;
    Ok(rects)
}

/// One panel: title, axes in mm with equal aspect (the plotting area is shrunk to the data's
/// aspect ratio and centred), and the field. Returns the plotting rectangle in pixels.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &FieldMap,
    ext: [f64; 4],
    mirror: bool,
    range: (f64, f64),
    fs: f64,
    detail: Detail,
) -> Result<PixelRect, PlotError> {
    let title_style: TextStyle = (FONT, fs * 1.1).into();
    let (_, text_h) = area.estimate_text_size(&m.title, &title_style)?;
    let title_h = text_h as i32 + 2 * (text_h as i32 / 2).min(5);
    let (left, bottom) = ((fs * 4.6) as i32, (fs * 3.0) as i32);
    let (pad_top, pad_right) = ((fs * 0.6) as i32, (fs * 1.4) as i32);
    let (pw, ph) = area.dim_in_pixel();
    let aw = pw as i32 - left - pad_right;
    let ah = ph as i32 - title_h - bottom - pad_top;
    if aw < 20 || ah < 20 {
        return Err(PlotError::Input(format!("panel of {pw}x{ph} px is too small")));
    }
    let (dx, dy) = (ext[1] - ext[0], ext[3] - ext[2]);
    let (mx, my) = if dx / dy > aw as f64 / ah as f64 {
        (0, ah - (aw as f64 * dy / dx).round() as i32)
    } else {
        (aw - (ah as f64 * dx / dy).round() as i32, 0)
    };
    let area = area.margin(my / 2, my - my / 2, mx / 2, mx - mx / 2);
    let area = area.titled(&m.title, title_style)?;

    let mm = |v: f64| v * 1e3;
    let (x0, x1, y0, y1) = (mm(ext[0]), mm(ext[1]), mm(ext[2]), mm(ext[3]));
    let mut chart = ChartBuilder::on(&area)
        .margin_top(pad_top)
        .margin_right(pad_right)
        .x_label_area_size(bottom)
        .y_label_area_size(left)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (xs, ys) = (x1 - x0, y1 - y0);
    let xf = move |v: &f64| fmt_tick(*v, xs);
    let yf = move |v: &f64| fmt_tick(*v, ys);
    let plot_rect = pixel_rect(chart.plotting_area());
    let (paw, pah) = (
        (plot_rect[2] - plot_rect[0]) as f64,
        (plot_rect[3] - plot_rect[1]) as f64,
    );
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (mm)")
        .y_desc("y (mm)")
        .x_labels(((paw / (fs * 4.5)) as usize).clamp(2, 10))
        .y_labels(((pah / (fs * 1.8)) as usize).clamp(3, 10))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, fs))
        .axis_desc_style((FONT, fs))
        .draw()?;

    // Visible cells (with the copies that show) and their size in pixels.
    let px_per_m = paw / dx;
    let signs: &[f64] = if mirror { &[1.0, -1.0] } else { &[1.0] };
    let mut visible = Vec::new();
    for cell in m.cells {
        let p = cell.map(|i| m.nodes[i]);
        let (cx0, cx1) = p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| {
            (a.0.min(q[0]), a.1.max(q[0]))
        });
        let (cy0, cy1) = p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| {
            (a.0.min(q[1]), a.1.max(q[1]))
        });
        let shows = |s: f64| {
            let (ax0, ax1) = if s > 0.0 { (cx0, cx1) } else { (-cx1, -cx0) };
            ax1 >= ext[0] && ax0 <= ext[1] && cy1 >= ext[2] && cy0 <= ext[3]
        };
        let copies: Vec<f64> = signs.iter().copied().filter(|&s| shows(s)).collect();
        if !copies.is_empty() {
            visible.push((cell, copies, (cx1 - cx0).max(cy1 - cy0) * px_per_m));
        }
    }
    // Sub-cells per quad edge: about one per `sub_px` pixels, coarser if over the budget.
    let k_for = |size_px: f64, sub_px: f64| ((size_px / sub_px).ceil() as usize).clamp(1, 64);
    let wanted: usize = visible
        .iter()
        .map(|(_, c, sz)| c.len() * k_for(*sz, detail.sub_px).pow(2))
        .sum();
    let sub_px = detail.sub_px * (wanted as f64 / detail.budget as f64).sqrt().max(1.0);
    let mut polys: Vec<Polygon<(f64, f64)>> = Vec::new();
    for (cell, copies, size_px) in visible {
        let p = cell.map(|i| m.nodes[i]);
        let v = cell.map(|i| m.values[i]);
        let k = k_for(size_px, sub_px);
        for j in 0..k {
            for i in 0..k {
                let (a0, a1) = (i as f64 / k as f64, (i + 1) as f64 / k as f64);
                let (b0, b1) = (j as f64 / k as f64, (j + 1) as f64 / k as f64);
                let val = bilinear_scalar(&v, 0.5 * (a0 + a1), 0.5 * (b0 + b1));
                let col = colour(val, range).filled();
                let corners = [(a0, b0), (a1, b0), (a1, b1), (a0, b1)].map(|(a, b)| bilinear_point(&p, a, b));
                for &s in &copies {
                    let poly: Vec<[f64; 2]> = corners.iter().map(|q| [s * q[0], q[1]]).collect();
                    let poly = clip_to_rect(&poly, ext);
                    if poly.len() >= 3 {
                        polys.push(Polygon::new(
                            poly.iter().map(|q| (mm(q[0]), mm(q[1]))).collect::<Vec<_>>(),
                            col,
                        ));
                    }
                }
            }
        }
    }
    chart.draw_series(polys)?;
    // Frame the plotting area (plotters draws only the left and bottom axes).
    chart
        .plotting_area()
        .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
    Ok(plot_rect)
}

/// Point of the quad `p` at local coordinates `(a, b)` in [0, 1]² (corner order CCW).
fn bilinear_point(p: &[[f64; 2]; 4], a: f64, b: f64) -> [f64; 2] {
    let w = [(1.0 - a) * (1.0 - b), a * (1.0 - b), a * b, (1.0 - a) * b];
    [0, 1].map(|d| (0..4).map(|i| w[i] * p[i][d]).sum())
}

/// Q4 interpolation of nodal values `v` at local `(a, b)` in [0, 1]².
fn bilinear_scalar(v: &[f64; 4], a: f64, b: f64) -> f64 {
    (1.0 - a) * (1.0 - b) * v[0] + a * (1.0 - b) * v[1] + a * b * v[2] + (1.0 - a) * b * v[3]
}

/// Sutherland–Hodgman clip of a polygon against the rectangle `[x0, x1, y0, y1]`.
fn clip_to_rect(poly: &[[f64; 2]], r: [f64; 4]) -> Vec<[f64; 2]> {
    // (axis, bound, keep-if-greater)
    let planes = [(0, r[0], true), (0, r[1], false), (1, r[2], true), (1, r[3], false)];
    let mut out = poly.to_vec();
    for (ax, bound, greater) in planes {
        if out.is_empty() {
            break;
        }
        let inside = |q: &[f64; 2]| if greater { q[ax] >= bound } else { q[ax] <= bound };
        let input = std::mem::take(&mut out);
        for (i, cur) in input.iter().enumerate() {
            let prev = &input[(i + input.len() - 1) % input.len()];
            let cross = || {
                let t = (bound - prev[ax]) / (cur[ax] - prev[ax]);
                [prev[0] + t * (cur[0] - prev[0]), prev[1] + t * (cur[1] - prev[1])]
            };
            match (inside(prev), inside(cur)) {
                (true, true) => out.push(*cur),
                (true, false) => out.push(cross()),
                (false, true) => {
                    out.push(cross());
                    out.push(*cur);
                }
                (false, false) => {}
            }
        }
    }
    out
}

/// Vertical colour bar spanning pixel rows `top..bottom`, ticks and an optional label on the right.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: (f64, f64),
    label: &str,
    top: i32,
    bottom: i32,
    fs: f64,
) -> Result<(), PlotError> {
    let (_, ay) = area.get_base_pixel();
    let (aw, ah) = area.dim_in_pixel();
    let bar_w = (fs * 1.3) as i32;
    let left_pad = (fs * 0.8) as i32;
    let label_w = if label.is_empty() { 0 } else { (fs * 2.0) as i32 };
    let ticks_w = aw as i32 - left_pad - bar_w - label_w;
    let mut chart = ChartBuilder::on(area)
        .margin_top((top - ay).max(0))
        .margin_bottom((ah as i32 - (bottom - ay)).max(0))
        .margin_left(left_pad)
        .margin_right(label_w)
        .right_y_label_area_size(ticks_w)
        .build_cartesian_2d(0.0..1.0, range.0..range.1)?;
    let span = range.1 - range.0;
    let yf = move |v: &f64| fmt_tick(*v, span);
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .set_all_tick_mark_size((fs * 0.4) as i32)
        .y_labels((((bottom - top) as f64 / (fs * 1.8)) as usize).clamp(3, 11))
        .y_label_formatter(&yf)
        .label_style((FONT, fs))
        .draw()?;
    let rect = pixel_rect(chart.plotting_area());
    let rows = (rect[3] - rect[1]).max(1) as usize;
    let strips = (0..rows).map(|i| {
        let a = range.0 + span * i as f64 / rows as f64;
        let b = range.0 + span * (i + 1) as f64 / rows as f64;
        Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b), range).filled())
    });
    chart.draw_series(strips)?;
    chart
        .plotting_area()
        .draw(&Rectangle::new([(0.0, range.0), (1.0, range.1)], BLACK.stroke_width(1)))?;
    if !label.is_empty() {
        // Drawn by hand: plotters puts a right-hand axis description at the area's outer edge,
        // where it is clipped.
        let style = TextStyle::from((FONT, fs).into_font())
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let x = aw as i32 - label_w / 2;
        let y = (rect[1] + rect[3]) / 2 - ay;
        area.draw_text(label, &style, (x, y))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    fn out_dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("bentofrac-plot-tests-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Relative luminance (Rec. 709, linear light) of an sRGB colour.
    fn luminance(r: u8, g: u8, b: u8) -> f64 {
        luminance_f([r, g, b].map(f64::from))
    }

    fn luminance_f(c: [f64; 3]) -> f64 {
        let lin = |c: f64| {
            let c = c / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(c[0]) + 0.7152 * lin(c[1]) + 0.0722 * lin(c[2])
    }

    /// Decodes `stem.png`, checks its size and that it is not blank; checks `stem.svg`.
    fn check_outputs(stem: &Path, size: (u32, u32)) -> image::RgbImage {
        let img = image::open(with_ext(stem, "png")).expect("PNG decodes").to_rgb8();
        assert_eq!(img.dimensions(), size);
        let lum: Vec<f64> = img.pixels().map(|p| luminance(p[0], p[1], p[2])).collect();
        let mean = lum.iter().sum::<f64>() / lum.len() as f64;
        let var = lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64;
        assert!(var > 1e-3, "PNG looks blank: luminance variance {var}");
        let distinct: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(distinct.len() > 2, "only {} distinct colours", distinct.len());
        let svg = std::fs::read_to_string(with_ext(stem, "svg")).expect("SVG exists");
        assert!(svg.contains("<svg"));
        img
    }

    /// Structured `nx × ny` Q4 mesh of `[0, lx] × [0, ly]`, cells counter-clockwise.
    fn grid(nx: usize, ny: usize, lx: f64, ly: f64) -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
        let nodes = (0..=ny)
            .flat_map(|j| (0..=nx).map(move |i| [lx * i as f64 / nx as f64, ly * j as f64 / ny as f64]))
            .collect();
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let cells = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]))
            .collect();
        (nodes, cells)
    }

    fn curves() -> Vec<Curve> {
        (0..3)
            .map(|k| {
                let t: Vec<f64> = (0..50).map(|i| i as f64 * 10.0).collect();
                let peak = 6.0 + k as f64;
                let y = t
                    .iter()
                    .map(|&t| if t < 300.0 { peak * t / 300.0 } else { 0.6 * peak })
                    .collect();
                Curve {
                    label: format!("case {k}: σ0 = {} MPa", 1 + k),
                    t,
                    y,
                    reference: Some(peak - 0.5),
                }
            })
            .collect()
    }

    #[test]
    fn font_registration_is_idempotent() {
        register_fonts().unwrap();
        register_fonts().unwrap();
        assert!(register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok());
        register_fonts().unwrap();
    }

    #[test]
    fn colour_is_monotone_in_luminance() {
        // The map itself is strictly monotone; the 8-bit colour may wobble by less than one
        // channel step where red falls while green rises.
        let (mut prev_f, mut prev_q) = (-1.0, -1.0);
        for i in 0..=2000 {
            let v = i as f64 / 2000.0;
            let l = luminance_f(colour_f(v, (0.0, 1.0)));
            assert!(l > prev_f, "map luminance drops at {v}: {prev_f} -> {l}");
            let c = colour(v, (0.0, 1.0));
            let q = luminance(c.0, c.1, c.2);
            assert!(q >= prev_q - 1e-3, "8-bit luminance drops at {v}: {prev_q} -> {q}");
            prev_f = l;
            prev_q = prev_q.max(q);
        }
        assert_eq!(colour(-5.0, (0.0, 1.0)), colour(0.0, (0.0, 1.0)));
        assert_eq!(colour(5.0, (0.0, 1.0)), colour(1.0, (0.0, 1.0)));
        assert_eq!(colour(f64::NAN, (0.0, 1.0)), RGBColor(128, 128, 128));
    }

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

    #[test]
    fn field_maps_render_two_panels_mirrored_and_zoomed() {
        let (nodes, cells) = grid(4, 3, 0.04, 0.03);
        let a: Vec<f64> = nodes.iter().map(|p| p[0] * 25.0).collect();
        let b: Vec<f64> = nodes
            .iter()
            .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt() * 20.0)
            .collect();
        let maps = [
            FieldMap {
                title: "case A, t = 60 s".into(),
                nodes: &nodes,
                cells: &cells,
                values: &a,
                range: (0.0, 1.0),
            },
            FieldMap {
                title: "case B, t = 60 s".into(),
                nodes: &nodes,
                cells: &cells,
                values: &b,
                range: (0.0, 1.0),
            },
        ];
        let size = (1000, 420);
        let stem = out_dir().join("field_maps");
        field_maps_labelled(&stem, &maps, "damage d (-)", true, None, size).unwrap();
        check_outputs(&stem, size);
        let stem = out_dir().join("field_maps_zoom");
        field_maps(&stem, &maps, false, Some([0.01, 0.03, 0.0, 0.02]), size).unwrap();
        check_outputs(&stem, size);
    }

    #[test]
    fn field_map_of_linear_field_is_a_monotone_ramp_with_equal_aspect() {
        let (lx, ly) = (0.1, 0.02);
        let (nodes, cells) = grid(10, 2, lx, ly);
        let d: Vec<f64> = nodes.iter().map(|p| p[0] / lx).collect();
        let maps = [FieldMap {
            title: "d = x/L".into(),
            nodes: &nodes,
            cells: &cells,
            values: &d,
            range: (0.0, 1.0),
        }];
        let size = (900, 400);
        let stem = out_dir().join("field_ramp");
        field_maps_labelled(&stem, &maps, "d (-)", false, None, size).unwrap();
        let img = check_outputs(&stem, size);
        register_fonts().unwrap();
        let (_, rects) = render_png(size, |root| {
            draw_field_maps(root, &maps, "d (-)", false, None, PNG_DETAIL)
        })
        .unwrap();
        let [x0, y0, x1, y1] = rects[0];
        let aspect = (x1 - x0) as f64 / (y1 - y0) as f64;
        assert!(
            (aspect - lx / ly).abs() < 0.1 * lx / ly,
            "aspect {aspect} vs {}",
            lx / ly
        );
        let yc = ((y0 + y1) / 2) as u32;
        let lum: Vec<f64> = (x0 + 3..x1 - 3)
            .map(|x| {
                let p = img.get_pixel(x as u32, yc);
                luminance(p[0], p[1], p[2])
            })
            .collect();
        for w in lum.windows(2) {
            assert!(w[1] >= w[0] - 2e-3, "luminance decreases: {} -> {}", w[0], w[1]);
        }
        assert!(
            lum[lum.len() - 1] - lum[0] > 0.5,
            "ramp too flat: {} .. {}",
            lum[0],
            lum[lum.len() - 1]
        );
    }

    #[test]
    fn mirrored_map_is_symmetric() {
        let (nodes, cells) = grid(6, 2, 0.06, 0.02);
        let v: Vec<f64> = nodes.iter().map(|p| p[0] / 0.06).collect();
        let maps = [FieldMap {
            title: "mirror".into(),
            nodes: &nodes,
            cells: &cells,
            values: &v,
            range: (0.0, 1.0),
        }];
        register_fonts().unwrap();
        let size = (800, 300);
        let (png, rects) = render_png(size, |root| draw_field_maps(root, &maps, "", true, None, PNG_DETAIL)).unwrap();
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        let [x0, y0, x1, y1] = rects[0];
        let yc = ((y0 + y1) / 2) as u32;
        for dx in 3..(x1 - x0) / 2 - 3 {
            let l = img.get_pixel((x0 + dx) as u32, yc);
            let r = img.get_pixel((x1 - 1 - dx) as u32, yc);
            let diff = (luminance(l[0], l[1], l[2]) - luminance(r[0], r[1], r[2])).abs();
            assert!(diff < 0.03, "asymmetric at {dx}: {l:?} vs {r:?}");
        }
    }

    #[test]
    fn fine_graded_mesh_has_no_seams() {
        // 160 × 60 cells, graded towards x = 0 as in a crack-refined mesh.
        let (mut nodes, cells) = grid(160, 60, 1.0, 0.3);
        for p in &mut nodes {
            p[0] = 0.5 * p[0] * p[0];
        }
        let v: Vec<f64> = nodes
            .iter()
            .map(|p| (-(p[0] * p[0] + p[1] * p[1]) / 0.01).exp())
            .collect();
        let maps = [FieldMap {
            title: "fine".into(),
            nodes: &nodes,
            cells: &cells,
            values: &v,
            range: (0.0, 1.0),
        }];
        register_fonts().unwrap();
        let size = (1200, 400);
        let t = std::time::Instant::now();
        let (png, rects) = render_png(size, |root| draw_field_maps(root, &maps, "", true, None, PNG_DETAIL)).unwrap();
        let svg = render_svg(size, |root| {
            draw_field_maps(root, &maps, "", true, None, SVG_DETAIL).map(|_| ())
        })
        .unwrap();
        eprintln!("fine mesh: {:?}, svg {} kB", t.elapsed(), svg.len() / 1000);
        let stem = out_dir().join("field_fine");
        field_maps_labelled(
            &stem,
            &maps,
            "p_w (MPa)",
            true,
            Some([-0.2, 0.2, 0.0, 0.15]),
            (900, 420),
        )
        .unwrap();
        check_outputs(&stem, (900, 420));
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        let [x0, y0, x1, y1] = rects[0];
        for y in y0 + 2..y1 - 2 {
            for x in x0 + 2..x1 - 2 {
                let p = img.get_pixel(x as u32, y as u32).0;
                assert!(p != [255, 255, 255], "white seam pixel at ({x}, {y})");
            }
        }
    }

    #[test]
    fn field_maps_reject_bad_input() {
        let (nodes, cells) = grid(2, 2, 1.0, 1.0);
        let short = vec![0.0; 3];
        let maps = [FieldMap {
            title: "bad".into(),
            nodes: &nodes,
            cells: &cells,
            values: &short,
            range: (0.0, 1.0),
        }];
        let stem = out_dir().join("never_written_map");
        assert!(matches!(
            field_maps(&stem, &maps, false, None, (400, 300)),
            Err(PlotError::Input(_))
        ));
        assert!(matches!(
            field_maps(&stem, &[], false, None, (400, 300)),
            Err(PlotError::Input(_))
        ));
    }

    #[test]
    fn helpers() {
        assert_eq!(fmt_tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(fmt_tick(-0.0, 1.0), "0");
        assert_eq!(fmt_tick(12.4, 200.0), "12");
        assert_eq!(fmt_tick(0.25, 2.0), "0.25");
        assert_eq!(fmt_tick(2.5e-4, 1e-3), "0.00025");
        assert_eq!(fmt_tick(2e-5, 5e-5), "2.00e-5");
        assert_eq!(fmt_tick(2e6, 5e6), "2.00e6");
        assert_eq!(
            with_ext(Path::new("a/case_1.5MPa"), "png"),
            PathBuf::from("a/case_1.5MPa.png")
        );
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let c = clip_to_rect(&sq, [1.0, 3.0, -1.0, 1.0]);
        let area: f64 = (0..c.len())
            .map(|i| {
                let (p, q) = (c[i], c[(i + 1) % c.len()]);
                p[0] * q[1] - q[0] * p[1]
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12);
    }
}
