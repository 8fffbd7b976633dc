//! Structured tensor-product Q4 mesh of a rectangle `[0, W] × [0, H]`.
//!
//! Each axis is built from segments (length, target element size, optional geometric
//! grading to a second size). Every zone edge (injection, material, initial damage, fixed
//! pressure — any axis-aligned rectangle) is inserted as a mesh line by construction, so a
//! zone never cuts an element. The mesh knows nothing of the physics that runs on it.

use std::fmt;

/// One stretch of an axis: `length` long, elements of `size` at its start, graded
/// geometrically to `grade_to` at its end when given (uniform otherwise).
#[derive(Clone, Debug, PartialEq)]
pub struct AxisSegment {
    pub length: f64,
    pub size: f64,
    pub grade_to: Option<f64>,
}

impl AxisSegment {
    pub fn uniform(length: f64, size: f64) -> Self {
        Self {
            length,
            size,
            grade_to: None,
        }
    }
    pub fn graded(length: f64, from: f64, to: f64) -> Self {
        Self {
            length,
            size: from,
            grade_to: Some(to),
        }
    }
    fn end_size(&self) -> f64 {
        self.grade_to.unwrap_or(self.size)
    }
}

/// Axis-aligned rectangle `[x0, x1] × [y0, y1]` in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Rect {
    pub fn new(x0: f64, x1: f64, y0: f64, y1: f64) -> Self {
        Self { x0, x1, y0, y1 }
    }
    pub fn contains(&self, p: [f64; 2], tol: f64) -> bool {
        p[0] >= self.x0 - tol && p[0] <= self.x1 + tol && p[1] >= self.y0 - tol && p[1] <= self.y1 + tol
    }
}

/// A named outer side of the rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
    Bottom,
    Top,
}

impl Side {
    pub const ALL: [Side; 4] = [Side::Left, Side::Right, Side::Bottom, Side::Top];

    /// Outward unit normal.
    pub fn normal(self) -> [f64; 2] {
        match self {
            Side::Left => [-1.0, 0.0],
            Side::Right => [1.0, 0.0],
            Side::Bottom => [0.0, -1.0],
            Side::Top => [0.0, 1.0],
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
            Side::Bottom => "bottom",
            Side::Top => "top",
        }
    }
}

/// A corner of the rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    BottomLeft,
    BottomRight,
    TopLeft,
    TopRight,
}

/// A boundary edge: two nodes, its length and the outward normal of its side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub nodes: [usize; 2],
    pub length: f64,
    pub normal: [f64; 2],
}

/// Everything needed to build a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSpec {
    pub x: Vec<AxisSegment>,
    pub y: Vec<AxisSegment>,
    /// Rectangles whose edges must be mesh lines.
    pub zones: Vec<Rect>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// A segment value that is not a positive finite number.
    BadSegment {
        axis: char,
        index: usize,
        key: &'static str,
        value: f64,
    },
    NoSegments {
        axis: char,
    },
    /// A zone that is empty or reaches outside the domain.
    ZoneOutside {
        index: usize,
        rect: Rect,
        width: f64,
        height: f64,
    },
    /// A rectangle whose edges are not mesh lines (it was not declared when the mesh was built).
    NotAligned {
        rect: Rect,
        coordinate: f64,
        axis: char,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::BadSegment { axis, index, key, value } => write!(
                f,
                "mesh.{axis}[{index}].{key} = {value}: must be a positive finite length in metres"
            ),
            MeshError::NoSegments { axis } => write!(f, "mesh.{axis}: at least one segment is needed"),
            MeshError::ZoneOutside { index, rect, width, height } => write!(
                f,
                "zone {index} [{}, {}] × [{}, {}] m is empty or outside the domain [0, {width}] × [0, {height}] m",
                rect.x0, rect.x1, rect.y0, rect.y1
            ),
            MeshError::NotAligned { rect, coordinate, axis } => write!(
                f,
                "rectangle [{}, {}] × [{}, {}] m: {axis} = {coordinate} is not a mesh line; declare the zone when building the mesh",
                rect.x0, rect.x1, rect.y0, rect.y1
            ),
        }
    }
}

impl std::error::Error for MeshError {}

/// Structured Q4 mesh; node `(i, j)` has id `j * (nx + 1) + i`, elements are counter-clockwise.
#[derive(Clone, Debug)]
pub struct Mesh {
    xs: Vec<f64>,
    ys: Vec<f64>,
    nodes: Vec<[f64; 2]>,
    elems: Vec<[usize; 4]>,
}

impl Mesh {
    pub fn build(spec: &MeshSpec) -> Result<Mesh, MeshError> {
        let width = axis_length('x', &spec.x)?;
        let height = axis_length('y', &spec.y)?;
        let mut xcuts = Vec::new();
        let mut ycuts = Vec::new();
        for (index, z) in spec.zones.iter().enumerate() {
            let ok = z.x0.is_finite()
                && z.x1.is_finite()
                && z.y0.is_finite()
                && z.y1.is_finite()
                && z.x0 < z.x1
                && z.y0 < z.y1
                && z.x0 >= -1e-12 * width
                && z.y0 >= -1e-12 * height
                && z.x1 <= width * (1.0 + 1e-12)
                && z.y1 <= height * (1.0 + 1e-12);
            if !ok {
                return Err(MeshError::ZoneOutside {
                    index,
                    rect: *z,
                    width,
                    height,
                });
            }
            xcuts.extend([z.x0, z.x1]);
            ycuts.extend([z.y0, z.y1]);
        }
        let xs = axis_coordinates(&spec.x, &xcuts);
        let ys = axis_coordinates(&spec.y, &ycuts);
        Ok(Mesh::from_lines(xs, ys))
    }

    /// A mesh from explicit, strictly increasing mesh-line coordinates.
    pub fn from_lines(xs: Vec<f64>, ys: Vec<f64>) -> Mesh {
        let (nx, ny) = (xs.len() - 1, ys.len() - 1);
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1));
        for &y in &ys {
            for &x in &xs {
                nodes.push([x, y]);
            }
        }
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut elems = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                elems.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh { xs, ys, nodes, elems }
    }

    /// A uniform `nx × ny` mesh of `[0, w] × [0, h]`.
    pub fn uniform(w: f64, h: f64, nx: usize, ny: usize) -> Mesh {
        let xs = (0..=nx).map(|i| w * i as f64 / nx as f64).collect();
        let ys = (0..=ny).map(|j| h * j as f64 / ny as f64).collect();
        Mesh::from_lines(xs, ys)
    }

    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }
    pub fn n_elems(&self) -> usize {
        self.elems.len()
    }
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.nodes
    }
    pub fn elems(&self) -> &[[usize; 4]] {
        &self.elems
    }
    /// Mesh-line coordinates along x and y.
    pub fn lines(&self) -> (&[f64], &[f64]) {
        (&self.xs, &self.ys)
    }
    pub fn width(&self) -> f64 {
        self.xs[self.xs.len() - 1] - self.xs[0]
    }
    pub fn height(&self) -> f64 {
        self.ys[self.ys.len() - 1] - self.ys[0]
    }
    fn nx(&self) -> usize {
        self.xs.len() - 1
    }
    fn ny(&self) -> usize {
        self.ys.len() - 1
    }
    fn id(&self, i: usize, j: usize) -> usize {
        j * (self.nx() + 1) + i
    }

    /// Moves nodes (for distorted-mesh tests); topology is unchanged.
    pub fn displace_nodes(&mut self, f: impl Fn(usize, [f64; 2]) -> [f64; 2]) {
        for (n, p) in self.nodes.iter_mut().enumerate() {
            *p = f(n, *p);
        }
    }

    /// Nodes of a side, ordered by increasing coordinate along it.
    pub fn side_nodes(&self, side: Side) -> Vec<usize> {
        let (nx, ny) = (self.nx(), self.ny());
        match side {
            Side::Bottom => (0..=nx).map(|i| self.id(i, 0)).collect(),
            Side::Top => (0..=nx).map(|i| self.id(i, ny)).collect(),
            Side::Left => (0..=ny).map(|j| self.id(0, j)).collect(),
            Side::Right => (0..=ny).map(|j| self.id(nx, j)).collect(),
        }
    }

    /// Boundary edges of a side with their length and outward normal.
    pub fn side_edges(&self, side: Side) -> Vec<Edge> {
        let nodes = self.side_nodes(side);
        nodes
            .windows(2)
            .map(|w| {
                let (a, b) = (self.nodes[w[0]], self.nodes[w[1]]);
                Edge {
                    nodes: [w[0], w[1]],
                    length: (b[0] - a[0]).hypot(b[1] - a[1]),
                    normal: side.normal(),
                }
            })
            .collect()
    }

    pub fn corner(&self, c: Corner) -> usize {
        let (nx, ny) = (self.nx(), self.ny());
        match c {
            Corner::BottomLeft => self.id(0, 0),
            Corner::BottomRight => self.id(nx, 0),
            Corner::TopLeft => self.id(0, ny),
            Corner::TopRight => self.id(nx, ny),
        }
    }

    /// Index range of mesh lines covering `[a, b]`, or the coordinate that is not a line.
    fn line_range(lines: &[f64], a: f64, b: f64) -> Result<(usize, usize), f64> {
        let tol = 1e-9 * (lines[lines.len() - 1] - lines[0]);
        let find = |v: f64| lines.iter().position(|&l| (l - v).abs() <= tol).ok_or(v);
        Ok((find(a)?, find(b)?))
    }

    /// Mesh-line index ranges (i0, i1, j0, j1) of a rectangle whose edges are mesh lines.
    fn rect_lines(&self, r: &Rect) -> Result<(usize, usize, usize, usize), MeshError> {
        let (i0, i1) = Mesh::line_range(&self.xs, r.x0, r.x1).map_err(|c| MeshError::NotAligned {
            rect: *r,
            coordinate: c,
            axis: 'x',
        })?;
        let (j0, j1) = Mesh::line_range(&self.ys, r.y0, r.y1).map_err(|c| MeshError::NotAligned {
            rect: *r,
            coordinate: c,
            axis: 'y',
        })?;
        Ok((i0, i1, j0, j1))
    }

    /// Elements inside a rectangle; its edges must be mesh lines.
    pub fn elems_in(&self, r: &Rect) -> Result<Vec<usize>, MeshError> {
        let (i0, i1, j0, j1) = self.rect_lines(r)?;
        let nx = self.nx();
        Ok((j0..j1).flat_map(|j| (i0..i1).map(move |i| j * nx + i)).collect())
    }

    /// Nodes inside or on a rectangle; its edges must be mesh lines.
    pub fn nodes_in(&self, r: &Rect) -> Result<Vec<usize>, MeshError> {
        let (i0, i1, j0, j1) = self.rect_lines(r)?;
        Ok((j0..=j1).flat_map(|j| (i0..=i1).map(move |i| self.id(i, j))).collect())
    }

    /// Element extents `(hx, hy)` along the axes.
    pub fn elem_extent(&self, e: usize) -> (f64, f64) {
        let [a, b, c, _] = self.elems[e];
        let (pa, pb, pc) = (self.nodes[a], self.nodes[b], self.nodes[c]);
        (
            (pb[0] - pa[0]).hypot(pb[1] - pa[1]),
            (pc[0] - pb[0]).hypot(pc[1] - pb[1]),
        )
    }

    /// Element size h_e = √(area of the element rectangle), used by the aperture of Eq. 57.
    pub fn elem_size(&self, e: usize) -> f64 {
        let (hx, hy) = self.elem_extent(e);
        (hx * hy).sqrt()
    }

    pub fn elem_centroid(&self, e: usize) -> [f64; 2] {
        let mut c = [0.0; 2];
        for &n in &self.elems[e] {
            c[0] += 0.25 * self.nodes[n][0];
            c[1] += 0.25 * self.nodes[n][1];
        }
        c
    }
}

fn axis_length(axis: char, segs: &[AxisSegment]) -> Result<f64, MeshError> {
    if segs.is_empty() {
        return Err(MeshError::NoSegments { axis });
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    for (index, s) in segs.iter().enumerate() {
        for (key, value) in [("length", s.length), ("size", s.size), ("grade_to", s.end_size())] {
            if !positive(value) {
                return Err(MeshError::BadSegment {
                    axis,
                    index,
                    key,
                    value,
                });
            }
        }
    }
    Ok(segs.iter().map(|s| s.length).sum())
}

/// Mesh-line coordinates of one axis: segment ends and zone edges are all lines.
fn axis_coordinates(segs: &[AxisSegment], cuts: &[f64]) -> Vec<f64> {
    let total: f64 = segs.iter().map(|s| s.length).sum();
    let tol = 1e-9 * total;
    let mut starts = Vec::with_capacity(segs.len());
    let mut breaks = vec![0.0];
    let mut acc = 0.0;
    for s in segs {
        starts.push(acc);
        acc += s.length;
        breaks.push(acc);
    }
    breaks.extend(cuts.iter().copied().filter(|&c| c > tol && c < total - tol));
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() <= tol);
    *breaks.last_mut().unwrap() = total;

    let mut lines = vec![0.0];
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = 0.5 * (a + b);
        let k = starts.iter().rposition(|&s| s <= mid).unwrap_or(0);
        let seg = &segs[k];
        // Element size varies linearly with position along a geometric grading.
        let size_at = |x: f64| seg.size + (seg.end_size() - seg.size) * ((x - starts[k]) / seg.length).clamp(0.0, 1.0);
        let (ha, hb) = (size_at(a), size_at(b));
        let len = b - a;
        let count = if ((hb - ha) / ha).abs() < 1e-9 {
            len / ha
        } else {
            len / (hb - ha) * (hb / ha).ln()
        };
        let n = (count.round() as usize).max(1);
        let ratio = if n > 1 {
            (hb / ha).powf(1.0 / (n - 1) as f64)
        } else {
            1.0
        };
        let weights: Vec<f64> = (0..n).map(|i| ratio.powi(i as i32)).collect();
        let sum: f64 = weights.iter().sum();
        let mut x = a;
        for (i, wgt) in weights.iter().enumerate() {
            x = if i + 1 == n { b } else { x + len * wgt / sum };
            lines.push(x);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_like() -> MeshSpec {
        MeshSpec {
            x: vec![AxisSegment::uniform(0.025, 0.25e-3)],
            y: vec![
                AxisSegment::graded(0.019875, 2e-3, 0.25e-3),
                AxisSegment::uniform(0.01025, 0.25e-3),
                AxisSegment::graded(0.019875, 0.25e-3, 2e-3),
            ],
            zones: vec![Rect::new(0.0, 3e-3, 0.025 - 0.125e-3, 0.025 + 0.125e-3)],
        }
    }

    #[test]
    fn uniform_axis_has_exact_size() {
        let m = Mesh::build(&MeshSpec {
            x: vec![AxisSegment::uniform(1.0, 0.1)],
            y: vec![AxisSegment::uniform(0.5, 0.25)],
            zones: vec![],
        })
        .unwrap();
        let (xs, ys) = m.lines();
        assert_eq!(xs.len(), 11);
        assert_eq!(ys.len(), 3);
        for w in xs.windows(2) {
            assert!((w[1] - w[0] - 0.1).abs() < 1e-12);
        }
        assert_eq!(m.n_elems(), 20);
        assert_eq!(m.n_nodes(), 33);
    }

    #[test]
    fn graded_axis_goes_between_sizes_monotonically() {
        let xs = axis_coordinates(&[AxisSegment::graded(0.019875, 2e-3, 0.25e-3)], &[]);
        let h: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(h.windows(2).all(|w| w[1] < w[0]));
        assert!((h[0] / 2e-3 - 1.0).abs() < 0.15, "first {}", h[0]);
        assert!((h[h.len() - 1] / 0.25e-3 - 1.0).abs() < 0.15, "last {}", h[h.len() - 1]);
        assert!((xs[xs.len() - 1] - 0.019875).abs() < 1e-15);
    }

    #[test]
    fn zone_edges_are_mesh_lines_and_zones_select_cells() {
        let m = Mesh::build(&paper_like()).unwrap();
        let zone = paper_like().zones[0];
        let elems = m.elems_in(&zone).unwrap();
        // 3 mm × 0.25 mm at h = 0.25 mm, split by the zone's mid-height edges.
        let area: f64 = elems
            .iter()
            .map(|&e| {
                let (hx, hy) = m.elem_extent(e);
                hx * hy
            })
            .sum();
        assert!((area - 3e-3 * 0.25e-3).abs() < 1e-15, "area {area}");
        for &e in &elems {
            assert!(zone.contains(m.elem_centroid(e), 0.0));
        }
        let nodes = m.nodes_in(&zone).unwrap();
        assert!(nodes.iter().all(|&n| zone.contains(m.nodes()[n], 1e-12)));
        let fine = m.elems().len();
        assert!(fine > 5000 && fine < 12000, "{fine} elements");
    }

    #[test]
    fn misaligned_rectangle_is_rejected() {
        let m = Mesh::uniform(1.0, 1.0, 4, 4);
        let err = m.elems_in(&Rect::new(0.0, 0.3, 0.0, 0.5)).unwrap_err();
        assert!(matches!(err, MeshError::NotAligned { axis: 'x', .. }), "{err}");
    }

    #[test]
    fn bad_input_names_the_key() {
        let mut s = paper_like();
        s.y[1].size = -1.0;
        assert_eq!(
            Mesh::build(&s).unwrap_err().to_string().split(' ').next(),
            Some("mesh.y[1].size")
        );
        let mut s = paper_like();
        s.zones[0].x1 = 0.03;
        assert!(matches!(Mesh::build(&s), Err(MeshError::ZoneOutside { index: 0, .. })));
    }

    #[test]
    fn sides_and_corners() {
        let m = Mesh::uniform(2.0, 1.0, 4, 2);
        assert_eq!(m.side_nodes(Side::Bottom).len(), 5);
        assert_eq!(m.side_nodes(Side::Left).len(), 3);
        let top = m.side_edges(Side::Top);
        assert_eq!(top.len(), 4);
        assert!((top.iter().map(|e| e.length).sum::<f64>() - 2.0).abs() < 1e-14);
        assert_eq!(m.nodes()[m.corner(Corner::TopRight)], [2.0, 1.0]);
        assert_eq!(m.nodes()[m.corner(Corner::BottomLeft)], [0.0, 0.0]);
        // Counter-clockwise: positive signed area.
        for e in m.elems() {
            let p: Vec<_> = e.iter().map(|&n| m.nodes()[n]).collect();
            let area2: f64 = (0..4)
                .map(|k| p[k][0] * p[(k + 1) % 4][1] - p[(k + 1) % 4][0] * p[k][1])
                .sum();
            assert!(area2 > 0.0);
        }
    }
}
