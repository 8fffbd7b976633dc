//! Bilinear quadrilateral (Q4) shape functions and the 2x2 Gauss rule.

/// Reference-element corner coordinates, counter-clockwise.
pub const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

const G: f64 = 0.577_350_269_189_625_8; // 1/√3

/// 2x2 Gauss points on [-1, 1]², all with weight 1.
pub const GAUSS_2X2: [[f64; 2]; 4] = [[-G, -G], [G, -G], [G, G], [-G, G]];

/// Two-point Gauss rule on [-1, 1] for edge integrals (weights 1).
pub const GAUSS_2: [f64; 2] = [-G, G];

/// Shape function values N_a(ξ, η).
#[inline]
pub fn values(xi: [f64; 2]) -> [f64; 4] {
    let mut n = [0.0; 4];
    for (a, c) in CORNERS.iter().enumerate() {
        n[a] = 0.25 * (1.0 + c[0] * xi[0]) * (1.0 + c[1] * xi[1]);
    }
    n
}

/// Reference gradients ∂N_a/∂ξ, ∂N_a/∂η.
#[inline]
pub fn ref_gradients(xi: [f64; 2]) -> [[f64; 2]; 4] {
    let mut g = [[0.0; 2]; 4];
    for (a, c) in CORNERS.iter().enumerate() {
        g[a][0] = 0.25 * c[0] * (1.0 + c[1] * xi[1]);
        g[a][1] = 0.25 * c[1] * (1.0 + c[0] * xi[0]);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_kronecker() {
        for xi in GAUSS_2X2 {
            let n = values(xi);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            let g = ref_gradients(xi);
            assert!(g.iter().map(|d| d[0]).sum::<f64>().abs() < 1e-15);
            assert!(g.iter().map(|d| d[1]).sum::<f64>().abs() < 1e-15);
        }
        for (a, c) in CORNERS.iter().enumerate() {
            let n = values(*c);
            for (b, v) in n.iter().enumerate() {
                assert_eq!(*v, if a == b { 1.0 } else { 0.0 });
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let xi = [0.3, -0.7];
        let g = ref_gradients(xi);
        let h = 1e-6;
        for k in 0..2 {
            let mut p = xi;
            let mut m = xi;
            p[k] += h;
            m[k] -= h;
            let (np, nm) = (values(p), values(m));
            for a in 0..4 {
                assert!(((np[a] - nm[a]) / (2.0 * h) - g[a][k]).abs() < 1e-9);
            }
        }
    }
}
