//! Field maps: nodal fields drawn on the real Q4 mesh, one panel per case in rows of at
//! most [`MAX_COLUMNS`], each with the domain's own aspect ratio (a strip thinner than
//! [`MAX_ASPECT`] to one is stretched across, and its title says by how much), optional
//! mirroring and zoom, bilinear sub-cells clipped to the window, and the shared colour bar
//! with the quantity and its unit. [`fitted_size`] gives a figure size the panels fill.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    check_size, colour, fmt_tick, non_degenerate, register_fonts, render_png, render_svg, write_pair, PlotError, FONT,
};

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

/// Panels per row of a field-map figure.
pub const MAX_COLUMNS: usize = 3;

/// The most a panel's width exceeds its height, or its height its width, as drawn.
pub const MAX_ASPECT: f64 = 6.0;

/// One panel: a nodal field on a Q4 mesh (nodes in m, cells counter-clockwise).
#[derive(Clone, Debug)]
pub struct FieldMap<'a> {
    pub title: String,
    pub nodes: &'a [[f64; 2]],
    pub cells: &'a [[usize; 4]],
    pub values: &'a [f64],
    pub range: (f64, f64),
    /// A vector per cell drawn as arrows over the map ([`super::arrows`]), or none (empty).
    pub arrows: &'a [[f64; 2]],
}

/// Several nodal fields side by side (one panel per case, [`MAX_COLUMNS`] to a row) on the
/// real mesh geometry, axes in mm with equal aspect and a shared colour bar (over the union
/// of the maps' ranges).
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
    if !m.arrows.is_empty() && m.arrows.len() != m.cells.len() {
        return bad(format!("{} arrow vectors for {} cells", m.arrows.len(), m.cells.len()));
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

/// How much a panel of extent `ext` is stretched across its thin direction, `(x, y)`: 1
/// unless it is more than [`MAX_ASPECT`] times wider than high (or higher than wide), then
/// the least of 2, 5, 10, 20, 50, … that brings it within.
fn stretch(ext: [f64; 4]) -> (f64, f64) {
    let aspect = (ext[1] - ext[0]) / (ext[3] - ext[2]);
    let factor = |a: f64| {
        let need = a / MAX_ASPECT;
        let mut k = 1.0;
        for step in [2.0, 2.5, 2.0].iter().cycle() {
            if k >= need {
                break;
            }
            k *= step;
        }
        k
    };
    if aspect > MAX_ASPECT {
        (1.0, factor(aspect))
    } else if aspect < 1.0 / MAX_ASPECT {
        (factor(1.0 / aspect), 1.0)
    } else {
        (1.0, 1.0)
    }
}

/// The aspect ratio (width over height) a panel of extent `ext` is drawn with.
fn drawn_aspect(ext: [f64; 4]) -> f64 {
    let (sx, sy) = stretch(ext);
    (ext[1] - ext[0]) * sx / ((ext[3] - ext[2]) * sy)
}

/// Base font size of the panels of a figure `(w, h)` with `cols × rows` panels.
fn panel_font_px(w: u32, h: u32, cols: usize, rows: usize) -> f64 {
    let (cw, ch) = (w as f64 / cols as f64, h as f64 / rows as f64);
    (cw.min(ch) / 30.0).clamp(11.0, 24.0)
}

/// The plotting area a panel asks for (px): about 380 across, up to 760 along a wide domain.
fn plot_box(m: &FieldMap, mirror: bool, window: Option<[f64; 4]>) -> (f64, f64) {
    const SIDE: f64 = 380.0;
    let a = drawn_aspect(map_extent(m, mirror, window));
    if a >= 1.0 {
        let w = (SIDE * a).min(2.0 * SIDE);
        (w, w / a)
    } else {
        (SIDE * a, SIDE)
    }
}

/// Base font size (px) the panel margins of [`fitted_size`] are reckoned with.
const FITTED_FONT_PX: f64 = 15.0;

/// The widths of the panel grid's columns and the heights of its rows (px at the fitted
/// size): each the most a panel in it asks for, with room for its title and axes.
fn grid_tracks(maps: &[FieldMap], mirror: bool, window: Option<[f64; 4]>) -> (Vec<f64>, Vec<f64>) {
    let cols = maps.len().clamp(1, MAX_COLUMNS);
    let rows = maps.len().div_ceil(cols).max(1);
    let margin = 6.0 * FITTED_FONT_PX;
    let (mut widths, mut heights) = (vec![0.0_f64; cols], vec![0.0_f64; rows]);
    for (i, m) in maps.iter().enumerate() {
        let (w, h) = plot_box(m, mirror, window);
        widths[i % cols] = widths[i % cols].max(w + margin);
        heights[i / cols] = heights[i / cols].max(h + margin);
    }
    (widths, heights)
}

/// A figure size for [`field_maps`] that the panels fill: each panel's plotting area about
/// 380 px across (up to 760 px along a wide domain), [`MAX_COLUMNS`] panels to a row, each
/// column as wide as its widest panel, and room for the titles, axes and colour bar.
pub fn fitted_size(maps: &[FieldMap], mirror: bool, window: Option<[f64; 4]>) -> (u32, u32) {
    let (widths, heights) = grid_tracks(maps, mirror, window);
    let bar = 9.0 * FITTED_FONT_PX;
    let w = widths.iter().sum::<f64>() + bar;
    let h: f64 = heights.iter().sum();
    (
        w.round().clamp(400.0, 20_000.0) as u32,
        h.round().clamp(300.0, 20_000.0) as u32,
    )
}

/// Pixel breakpoints dividing `total` px in proportion to `tracks`.
fn breakpoints(tracks: &[f64], total: u32) -> Vec<i32> {
    let sum: f64 = tracks.iter().sum();
    let mut at = 0.0;
    tracks[..tracks.len() - 1]
        .iter()
        .map(|t| {
            at += t;
            (at / sum * total as f64).round() as i32
        })
        .collect()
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
    let cols = maps.len().min(MAX_COLUMNS);
    let rows = maps.len().div_ceil(cols);
    let fs = panel_font_px(w, h, cols, rows);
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
    if w <= bar_w + 40 * cols as u32 {
        return Err(PlotError::Input(format!(
            "figure width {w} px is too small for {cols} panels in a row"
        )));
    }
    let (panels_area, bar_area) = root.split_horizontally(w - bar_w);
    let (widths, heights) = grid_tracks(maps, mirror, window);
    let (pw, ph) = panels_area.dim_in_pixel();
    let cells = panels_area.split_by_breakpoints(breakpoints(&widths, pw), breakpoints(&heights, ph));
    let mut rects = Vec::with_capacity(maps.len());
    for (m, area) in maps.iter().zip(cells) {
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
/// aspect ratio, or to [`stretch`]'s, and centred), and the field. Returns the plotting
/// rectangle in pixels.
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
    let (sx, sy) = stretch(ext);
    let title = match (sx > 1.0, sy > 1.0) {
        (true, _) => format!("{} (x stretched ×{sx})", m.title),
        (_, true) => format!("{} (y stretched ×{sy})", m.title),
        _ => m.title.clone(),
    };
    let (_, text_h) = area.estimate_text_size(&title, &title_style)?;
    let title_h = text_h as i32 + 2 * (text_h as i32 / 2).min(5);
    let (left, bottom) = ((fs * 4.6) as i32, (fs * 3.0) as i32);
    let (pad_top, pad_right) = ((fs * 0.6) as i32, (fs * 1.4) as i32);
    // Room above the title, so that it does not touch the figure's edge or the row above.
    let gap = (fs * 0.6) as i32;
    let (pw, ph) = area.dim_in_pixel();
    let aw = pw as i32 - left - pad_right;
    let ah = ph as i32 - gap - title_h - bottom - pad_top;
    if aw < 20 || ah < 20 {
        return Err(PlotError::Input(format!("panel of {pw}x{ph} px is too small")));
    }
    let (dx, dy) = (ext[1] - ext[0], ext[3] - ext[2]);
    let aspect = drawn_aspect(ext);
    let (mx, my) = if aspect > aw as f64 / ah as f64 {
        (0, ah - (aw as f64 / aspect).round() as i32)
    } else {
        (aw - (ah as f64 * aspect).round() as i32, 0)
    };
    let area = area.margin(gap + my / 2, my - my / 2, mx / 2, mx - mx / 2);
    let area = area.titled(&title, title_style)?;

    let mm = |v: f64| v * 1e3;
    let (x0, x1, y0, y1) = (mm(ext[0]), mm(ext[1]), mm(ext[2]), mm(ext[3]));
    // A margin left of the axis label, which plotters draws from the label area's very edge.
    let pad_left = (fs * 0.6) as i32;
    let mut chart = ChartBuilder::on(&area)
        .margin_top(pad_top)
        .margin_right(pad_right)
        .margin_left(pad_left)
        .x_label_area_size(bottom)
        .y_label_area_size(left - pad_left)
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
    let px_per_m = (paw / dx, pah / dy);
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
            visible.push((cell, copies, ((cx1 - cx0) * px_per_m.0).max((cy1 - cy0) * px_per_m.1)));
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
    if !m.arrows.is_empty() {
        let arrows = super::arrows::glyphs(m.nodes, m.cells, m.arrows, ext, mirror, px_per_m, fs * 2.5);
        chart.draw_series(
            arrows
                .into_iter()
                .map(|g| PathElement::new(g.to_vec(), BLACK.stroke_width(1))),
        )?;
    }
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

#[cfg(test)]
mod tests {
    use super::super::fixtures::{check_outputs, grid, luminance, out_dir};
    use super::*;

    #[test]
    fn field_maps_render_two_panels_mirrored_and_zoomed() {
        let (nodes, cells) = grid(4, 3, 0.04, 0.03);
        let a: Vec<f64> = nodes.iter().map(|p| p[0] * 25.0).collect();
        let b: Vec<f64> = nodes
            .iter()
            .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt() * 20.0)
            .collect();
        // A flux out of the origin, drawn as arrows on the second panel.
        let flux: Vec<[f64; 2]> = cells.iter().map(|c| nodes[c[2]]).collect();
        let maps = [
            FieldMap {
                title: "case A, t = 60 s".into(),
                nodes: &nodes,
                cells: &cells,
                values: &a,
                range: (0.0, 1.0),
                arrows: &[],
            },
            FieldMap {
                title: "case B, t = 60 s".into(),
                nodes: &nodes,
                cells: &cells,
                values: &b,
                range: (0.0, 1.0),
                arrows: &flux,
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
            arrows: &[],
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

    /// The plotting rectangles' width over height of `maps` drawn at their fitted size.
    fn drawn_aspects(maps: &[FieldMap], mirror: bool) -> Vec<f64> {
        register_fonts().unwrap();
        let size = fitted_size(maps, mirror, None);
        let (_, rects) = render_png(size, |root| {
            draw_field_maps(root, maps, "d (-)", mirror, None, PNG_DETAIL)
        })
        .unwrap();
        rects
            .iter()
            .map(|[x0, y0, x1, y1]| (x1 - x0) as f64 / (y1 - y0) as f64)
            .collect()
    }

    /// The 25 mm × 50 mm half domain is drawn 1:2, and mirrored (50 × 50) square; six cases
    /// go in two rows of three, each panel as large as one case alone.
    #[test]
    fn field_maps_keep_the_domain_aspect_ratio() {
        let (nodes, cells) = grid(10, 20, 0.025, 0.05);
        let v: Vec<f64> = nodes.iter().map(|p| p[1] / 0.05).collect();
        let map = FieldMap {
            title: "case".into(),
            nodes: &nodes,
            cells: &cells,
            values: &v,
            range: (0.0, 1.0),
            arrows: &[],
        };
        for (mirror, want) in [(false, 0.5), (true, 1.0)] {
            for a in drawn_aspects(std::slice::from_ref(&map), mirror) {
                assert!(
                    (a / want - 1.0).abs() < 0.02,
                    "mirror {mirror}: aspect {a}, want {want}"
                );
            }
        }
        let six = vec![map.clone(); 6];
        let (one, all) = (fitted_size(&six[..1], true, None), fitted_size(&six, true, None));
        assert!(all.0 < 3 * one.0 && all.1 == 2 * one.1, "{one:?} {all:?}");
        for a in drawn_aspects(&six, true) {
            assert!((a - 1.0).abs() < 0.02, "aspect {a}");
        }
        let stem = out_dir().join("field_maps_six");
        field_maps_labelled(&stem, &six, "d (-)", true, None, all).unwrap();
        check_outputs(&stem, all);
    }

    /// A 100 mm × 0.5 mm strip (200:1) is drawn stretched ×50 across, 4:1, and says so.
    #[test]
    fn a_thin_strip_is_stretched_and_says_so() {
        let (nodes, cells) = grid(20, 1, 0.1, 0.0005);
        let v: Vec<f64> = nodes.iter().map(|p| p[0] / 0.1).collect();
        let map = FieldMap {
            title: "column".into(),
            nodes: &nodes,
            cells: &cells,
            values: &v,
            range: (0.0, 1.0),
            arrows: &[],
        };
        assert_eq!(stretch(map_extent(&map, false, None)), (1.0, 50.0));
        assert_eq!(stretch([0.0, 0.01, 0.0, 0.05]), (1.0, 1.0));
        assert_eq!(stretch([0.0, 0.001, 0.0, 0.05]), (10.0, 1.0));
        let a = drawn_aspects(std::slice::from_ref(&map), false)[0];
        assert!((a / 4.0 - 1.0).abs() < 0.03, "aspect {a}");
        let svg = render_svg((900, 400), |root| {
            draw_field_maps(root, &[map], "", false, None, SVG_DETAIL).map(|_| ())
        })
        .unwrap();
        assert!(svg.contains("column (y stretched ×50)"), "no note in the title");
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
            arrows: &[],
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
            arrows: &[],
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
            arrows: &[],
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
        let (values, arrows) = (vec![0.0; nodes.len()], vec![[1.0, 0.0]; cells.len() + 1]);
        let maps = [FieldMap {
            values: &values,
            arrows: &arrows,
            ..maps[0].clone()
        }];
        let err = field_maps(&stem, &maps, false, None, (400, 300))
            .unwrap_err()
            .to_string();
        assert!(err.contains("5 arrow vectors for 4 cells"), "{err}");
    }

    #[test]
    fn clip_keeps_the_part_inside_the_rectangle() {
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
