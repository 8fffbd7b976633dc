//! Arrows of a cell-wise vector field (a Darcy flux) over a field map: the cells are
//! binned on a regular grid of the displayed window, each bin shows the area-weighted mean
//! vector of the cells whose centroids it holds, and since a flux spans many orders of
//! magnitude (a fracture against the clay) the length grows with its logarithm over
//! [`DECADES`] below the largest bin's; weaker bins draw no arrow.

/// Orders of magnitude below the strongest bin that still get an arrow.
pub const DECADES: f64 = 3.0;

/// An arrow as a polyline in displayed mm: tail, head, one barb, head, the other barb.
pub type Glyph = [(f64, f64); 5];

/// The arrows of `vectors` (one per cell of `cells` on `nodes`, in m) over the displayed
/// extent `ext` = `[x0, x1, y0, y1]` (m), with mirrored copies (x and the x component
/// reversed) when `mirror`; `px_per_m` is the drawing's scale in x and y and `spacing_px`
/// the bin size in pixels. Directions are as drawn, so a stretched axis turns them.
pub fn glyphs(
    nodes: &[[f64; 2]],
    cells: &[[usize; 4]],
    vectors: &[[f64; 2]],
    ext: [f64; 4],
    mirror: bool,
    px_per_m: (f64, f64),
    spacing_px: f64,
) -> Vec<Glyph> {
    let (dx, dy) = (ext[1] - ext[0], ext[3] - ext[2]);
    let nbx = ((dx * px_per_m.0 / spacing_px).floor() as usize).max(1);
    let nby = ((dy * px_per_m.1 / spacing_px).floor() as usize).max(1);
    // Per bin: Σ area·v (displayed components) and Σ area.
    let mut bins = vec![([0.0f64; 2], 0.0f64); nbx * nby];
    let signs: &[f64] = if mirror { &[1.0, -1.0] } else { &[1.0] };
    for (cell, v) in cells.iter().zip(vectors) {
        if !(v[0].is_finite() && v[1].is_finite()) {
            continue;
        }
        let p = cell.map(|i| nodes[i]);
        let area = 0.5
            * (0..4)
                .map(|k| {
                    let (a, b) = (p[k], p[(k + 1) % 4]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum::<f64>()
                .abs();
        let c = p.iter().fold([0.0, 0.0], |s, q| [s[0] + q[0] / 4.0, s[1] + q[1] / 4.0]);
        for &s in signs {
            let (x, y) = (s * c[0], c[1]);
            if !(x >= ext[0] && x < ext[1] && y >= ext[2] && y < ext[3]) {
                continue;
            }
            let bx = (((x - ext[0]) / dx * nbx as f64) as usize).min(nbx - 1);
            let by = (((y - ext[2]) / dy * nby as f64) as usize).min(nby - 1);
            let b = &mut bins[by * nbx + bx];
            b.0[0] += area * s * v[0];
            b.0[1] += area * v[1];
            b.1 += area;
        }
    }
    let mean = |b: &([f64; 2], f64)| (b.1 > 0.0).then(|| [b.0[0] / b.1, b.0[1] / b.1]);
    let strongest = bins
        .iter()
        .filter_map(mean)
        .map(|m| m[0].hypot(m[1]))
        .fold(0.0, f64::max);
    if !(strongest > 0.0 && strongest.is_finite()) {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (k, b) in bins.iter().enumerate() {
        let Some(m) = mean(b) else { continue };
        let decades = (m[0].hypot(m[1]) / strongest).log10() + DECADES;
        if decades.is_nan() || decades <= 0.0 {
            continue;
        }
        // Drawn direction and length in pixels: a quarter of the bin at the threshold, up
        // to 0.85 of it at the strongest.
        let (ux, uy) = (m[0] * px_per_m.0, m[1] * px_per_m.1);
        let norm = ux.hypot(uy);
        let (ux, uy) = (ux / norm, uy / norm);
        let len = spacing_px * (0.25 + 0.6 * decades / DECADES);
        let centre = (
            ext[0] + ((k % nbx) as f64 + 0.5) * dx / nbx as f64,
            ext[2] + ((k / nbx) as f64 + 0.5) * dy / nby as f64,
        );
        // A point `a` pixels along the arrow and `b` across it from the centre, in mm.
        let at = |a: f64, b: f64| {
            (
                1e3 * (centre.0 + (a * ux - b * uy) / px_per_m.0),
                1e3 * (centre.1 + (a * uy + b * ux) / px_per_m.1),
            )
        };
        let (half, barb) = (0.5 * len, 0.3 * len);
        let head = at(half, 0.0);
        out.push([
            at(-half, 0.0),
            head,
            at(half - barb, 0.5 * barb),
            head,
            at(half - barb, -0.5 * barb),
        ]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4 × 2 grid of unit cells on [0, 4] × [0, 2] m.
    fn grid() -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
        let nodes: Vec<[f64; 2]> = (0..3).flat_map(|j| (0..5).map(move |i| [i as f64, j as f64])).collect();
        let cells = (0..2)
            .flat_map(|j| (0..4).map(move |i| [j * 5 + i, j * 5 + i + 1, j * 5 + i + 6, j * 5 + i + 5]))
            .collect();
        (nodes, cells)
    }

    fn direction(g: &Glyph) -> (f64, f64) {
        let (t, h) = (g[0], g[1]);
        let n = (h.0 - t.0).hypot(h.1 - t.1);
        ((h.0 - t.0) / n, (h.1 - t.1) / n)
    }

    #[test]
    fn a_uniform_flux_gives_equal_arrows_along_it_and_mirrored_copies_reverse_x() {
        let (nodes, cells) = grid();
        let v = vec![[3.0, 4.0]; cells.len()];
        // One bin per cell: 10 px per m, 10 px bins.
        let g = glyphs(&nodes, &cells, &v, [0.0, 4.0, 0.0, 2.0], false, (10.0, 10.0), 10.0);
        assert_eq!(g.len(), 8);
        for a in &g {
            let (ux, uy) = direction(a);
            assert!((ux - 0.6).abs() < 1e-12 && (uy - 0.8).abs() < 1e-12, "{a:?}");
            // The strongest bin's arrow: 0.85 of the 1 m (1000 mm) bin.
            let len = (a[1].0 - a[0].0).hypot(a[1].1 - a[0].1);
            assert!((len - 850.0).abs() < 1e-9, "{len}");
        }
        let g = glyphs(&nodes, &cells, &v, [-4.0, 4.0, 0.0, 2.0], true, (10.0, 10.0), 10.0);
        assert_eq!(g.len(), 16);
        let left = g.iter().filter(|a| a[0].0 < 0.0).map(direction);
        assert!(left.clone().count() == 8 && left.into_iter().all(|(ux, uy)| (ux + 0.6).abs() < 1e-12 && uy > 0.0));
    }

    #[test]
    fn length_follows_the_logarithm_and_weak_or_absent_flux_draws_nothing() {
        let (nodes, cells) = grid();
        let mut v = vec![[0.0, 0.0]; cells.len()];
        v[0] = [1.0, 0.0];
        v[1] = [1e-2, 0.0]; // two decades down
        v[2] = [1e-4, 0.0]; // below the threshold
        v[3] = [f64::NAN, 0.0];
        let g = glyphs(&nodes, &cells, &v, [0.0, 4.0, 0.0, 2.0], false, (10.0, 10.0), 10.0);
        let lens: Vec<f64> = g.iter().map(|a| (a[1].0 - a[0].0).hypot(a[1].1 - a[0].1)).collect();
        assert_eq!(lens.len(), 2, "{g:?}");
        assert!((lens[0] - 850.0).abs() < 1e-9 && (lens[1] - 1000.0 * (0.25 + 0.6 / 3.0)).abs() < 1e-9);
        assert!(glyphs(
            &nodes,
            &cells,
            &[[0.0, 0.0]; 8],
            [0.0, 4.0, 0.0, 2.0],
            false,
            (10.0, 10.0),
            10.0
        )
        .is_empty());
    }

    #[test]
    fn bins_average_by_area_and_a_stretched_axis_turns_the_drawn_direction() {
        let (nodes, cells) = grid();
        // The whole window is one bin: the mean of +x and +y cells is the diagonal.
        let v: Vec<[f64; 2]> = (0..8)
            .map(|i| if i % 2 == 0 { [1.0, 0.0] } else { [0.0, 1.0] })
            .collect();
        let g = glyphs(&nodes, &cells, &v, [0.0, 4.0, 0.0, 2.0], false, (1.0, 1.0), 100.0);
        assert_eq!(g.len(), 1);
        let (ux, uy) = direction(&g[0]);
        let s = 0.5f64.sqrt();
        assert!((ux - s).abs() < 1e-12 && (uy - s).abs() < 1e-12);
        // y drawn three times as large: the diagonal turns towards y on screen, and the
        // glyph in mm (divided by each axis's scale) stays along the vector.
        let g = glyphs(&nodes, &cells, &v, [0.0, 4.0, 0.0, 2.0], false, (1.0, 3.0), 100.0);
        let (ux, uy) = direction(&g[0]);
        assert!((ux - s).abs() < 1e-12 && (uy - s).abs() < 1e-12, "{ux} {uy}");
    }
}
