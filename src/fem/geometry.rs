//! Per-element quantities at the 2x2 Gauss points, computed once per mesh so that
//! element loops only read them.

use super::shape::{self, GAUSS_2X2};
use crate::mesh::Mesh;

/// Shape values, physical gradients and weights (w · det J) at the four Gauss points.
#[derive(Clone, Copy, Debug, Default)]
pub struct ElementGeometry {
    pub n: [[f64; 4]; 4],
    /// dN_a/dx, dN_a/dy at each Gauss point.
    pub grad: [[[f64; 2]; 4]; 4],
    pub wdet: [f64; 4],
    /// Physical coordinates of each Gauss point.
    pub x: [[f64; 2]; 4],
}

impl ElementGeometry {
    /// Geometry of the Q4 element with the given corner coordinates (counter-clockwise).
    /// Panics on a degenerate or inverted element (meshes are built valid).
    pub fn new(p: &[[f64; 2]; 4]) -> Self {
        let mut g = ElementGeometry::default();
        for (q, xi) in GAUSS_2X2.iter().enumerate() {
            let n = shape::values(*xi);
            let dn = shape::ref_gradients(*xi);
            let mut j = [[0.0; 2]; 2]; // j[i][k] = ∂x_i/∂ξ_k
            for a in 0..4 {
                for i in 0..2 {
                    for k in 0..2 {
                        j[i][k] += p[a][i] * dn[a][k];
                    }
                }
                g.x[q][0] += n[a] * p[a][0];
                g.x[q][1] += n[a] * p[a][1];
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            assert!(det > 0.0, "inverted or degenerate element: det J = {det}");
            // Inverse transpose maps reference gradients to physical ones.
            let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
            for a in 0..4 {
                g.grad[q][a][0] = dn[a][0] * inv[0][0] + dn[a][1] * inv[1][0];
                g.grad[q][a][1] = dn[a][0] * inv[0][1] + dn[a][1] * inv[1][1];
            }
            g.n[q] = n;
            g.wdet[q] = det;
        }
        g
    }

    pub fn area(&self) -> f64 {
        self.wdet.iter().sum()
    }
}

/// Geometry of every element of a mesh.
#[derive(Clone, Debug)]
pub struct MeshGeometry {
    pub elems: Vec<ElementGeometry>,
}

impl MeshGeometry {
    pub fn new(mesh: &Mesh) -> Self {
        let nodes = mesh.nodes();
        let elems = mesh
            .elems()
            .iter()
            .map(|e| ElementGeometry::new(&[nodes[e[0]], nodes[e[1]], nodes[e[2]], nodes[e[3]]]))
            .collect();
        Self { elems }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distorted_element_integrates_area_and_linear_gradients() {
        let p = [[0.0, 0.0], [2.0, 0.2], [2.3, 1.5], [-0.1, 1.0]];
        let g = ElementGeometry::new(&p);
        let shoelace: f64 = 0.5
            * (0..4)
                .map(|k| p[k][0] * p[(k + 1) % 4][1] - p[(k + 1) % 4][0] * p[k][1])
                .sum::<f64>();
        assert!((g.area() - shoelace).abs() < 1e-13);
        // The gradient of the interpolated linear field f = 3x - 2y + 1 is exact.
        let f: Vec<f64> = p.iter().map(|x| 3.0 * x[0] - 2.0 * x[1] + 1.0).collect();
        for q in 0..4 {
            let gx: f64 = (0..4).map(|a| g.grad[q][a][0] * f[a]).sum();
            let gy: f64 = (0..4).map(|a| g.grad[q][a][1] * f[a]).sum();
            assert!((gx - 3.0).abs() < 1e-12 && (gy + 2.0).abs() < 1e-12);
        }
    }
}
