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

mod arrows;
mod curves;
mod field_maps;

use std::ffi::OsString;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

/// Re-exported so callers of [`colour`] need not name plotters.
pub use plotters::style::RGBColor;

pub use curves::{profile, time_series, Curve};
pub use field_maps::{field_maps, field_maps_labelled, fitted_size, FieldMap};

/// Font family name under which the bundled DejaVu Sans is registered.
const FONT: &str = "sans-serif";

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

/// Writes `bytes` to `path` with [`write_atomic`](crate::output::atomic::write_atomic),
/// creating the folder first.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let io_err = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    if path.file_name().is_none() {
        return Err(PlotError::Input(format!("{} has no file name", path.display())));
    }
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io_err)?;
    }
    crate::output::atomic::write_atomic(path, bytes).map_err(io_err)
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

/// Output folder, sample data and image checks shared by the tests of the submodules.
#[cfg(test)]
mod fixtures {
    use std::path::{Path, PathBuf};

    use super::{with_ext, Curve};

    pub fn out_dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("bentofrac-plot-tests-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Relative luminance (Rec. 709, linear light) of an sRGB colour.
    pub fn luminance(r: u8, g: u8, b: u8) -> f64 {
        luminance_f([r, g, b].map(f64::from))
    }

    pub fn luminance_f(c: [f64; 3]) -> f64 {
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
    pub fn check_outputs(stem: &Path, size: (u32, u32)) -> image::RgbImage {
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
    pub fn grid(nx: usize, ny: usize, lx: f64, ly: f64) -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
        let nodes = (0..=ny)
            .flat_map(|j| (0..=nx).map(move |i| [lx * i as f64 / nx as f64, ly * j as f64 / ny as f64]))
            .collect();
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let cells = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]))
            .collect();
        (nodes, cells)
    }

    pub fn curves() -> Vec<Curve> {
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
                    dash: (k % 2) as u8,
                    ..Default::default()
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::{luminance, luminance_f};
    use super::*;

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
    }
}
