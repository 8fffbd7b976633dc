//! What the summary reads off a cut line at the end of a run: where the fracture crosses
//! it and the state around the crossing (MODEL.md case 7: the volumetric strain tensile
//! at the fracture with compressive minima beside it, the water pressure peaking beside
//! it, the fracture gas-filled and the clay two millimetres away saturated).

/// Phase field from which a cut-line point counts as on the fracture.
const ON_CRACK: f64 = 0.9;
/// Distance from the crossing at which `sw_beside` is read, m.
pub const BESIDE: f64 = 2e-3;

/// Values along one cut line, point by point; `s` is the distance from its start, m.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cut {
    pub s: Vec<f64>,
    pub d: Vec<f64>,
    pub pw: Vec<f64>,
    pub ev: Vec<f64>,
    /// Water saturation (two-phase runs; empty otherwise).
    pub sw: Vec<f64>,
}

/// The summary's values of one cut line; all `None` when no point reaches d = 0.9.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CutMetrics {
    /// Distance along the line of the point of largest d, m.
    pub crack: Option<f64>,
    /// Volumetric strain ε_v there.
    pub ev_crack: Option<f64>,
    /// Smallest ε_v before and after the crossing along the line, and its distance from
    /// the crossing, m.
    pub ev_min_before: Option<(f64, f64)>,
    pub ev_min_after: Option<(f64, f64)>,
    /// Distance from the crossing of the largest water pressure on the line, m.
    pub pw_peak_offset: Option<f64>,
    /// S_w at the crossing, and the smaller of S_w at [`BESIDE`] before and after it.
    pub sw_crack: Option<f64>,
    pub sw_beside: Option<f64>,
}

/// Linear interpolation of `v` over increasing `s` at `x` (`None` outside the line).
fn at(s: &[f64], v: &[f64], x: f64) -> Option<f64> {
    if s.is_empty() || x < s[0] || x > s[s.len() - 1] {
        return None;
    }
    if s.len() == 1 {
        return Some(v[0]);
    }
    // s[k − 1] ≤ x ≤ s[k].
    let k = s.partition_point(|&y| y < x).clamp(1, s.len() - 1);
    let (s0, s1) = (s[k - 1], s[k]);
    let w = if s1 > s0 { (x - s0) / (s1 - s0) } else { 0.0 };
    Some(v[k - 1] + w * (v[k] - v[k - 1]))
}

/// The smallest value of `v` over the points `range` and its distance from `sc`.
fn min_in(s: &[f64], v: &[f64], range: std::ops::Range<usize>, sc: f64) -> Option<(f64, f64)> {
    range
        .map(|i| (v[i], (s[i] - sc).abs()))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

impl Cut {
    pub fn metrics(&self) -> CutMetrics {
        let Some(ic) = (0..self.d.len())
            .max_by(|&a, &b| self.d[a].total_cmp(&self.d[b]))
            .filter(|&i| self.d[i] >= ON_CRACK)
        else {
            return CutMetrics::default();
        };
        let (s, sc) = (&self.s, self.s[ic]);
        let pw_peak = (0..self.pw.len()).max_by(|&a, &b| self.pw[a].total_cmp(&self.pw[b]));
        let two_phase = self.sw.len() == self.s.len();
        let beside = || {
            let before = at(s, &self.sw, sc - BESIDE)?;
            let after = at(s, &self.sw, sc + BESIDE)?;
            Some(before.min(after))
        };
        CutMetrics {
            crack: Some(sc),
            ev_crack: Some(self.ev[ic]),
            ev_min_before: min_in(s, &self.ev, 0..ic, sc),
            ev_min_after: min_in(s, &self.ev, ic + 1..s.len(), sc),
            pw_peak_offset: pw_peak.map(|i| (s[i] - sc).abs()),
            sw_crack: two_phase.then(|| self.sw[ic]),
            sw_beside: if two_phase { beside() } else { None },
        }
    }
}

impl CutMetrics {
    /// The summary columns of the cut line `name`: `<name>_crack_mm`, `<name>_ev_crack`,
    /// `<name>_ev_min_before`, `<name>_ev_min_before_mm`, `<name>_ev_min_after`,
    /// `<name>_ev_min_after_mm`, `<name>_pw_peak_offset_mm`, `<name>_sw_crack`,
    /// `<name>_sw_2mm`.
    pub fn columns(&self, name: &str) -> Vec<(String, Option<f64>)> {
        let mm = |v: Option<f64>| v.map(|v| v * 1e3);
        vec![
            (format!("{name}_crack_mm"), mm(self.crack)),
            (format!("{name}_ev_crack"), self.ev_crack),
            (format!("{name}_ev_min_before"), self.ev_min_before.map(|m| m.0)),
            (format!("{name}_ev_min_before_mm"), mm(self.ev_min_before.map(|m| m.1))),
            (format!("{name}_ev_min_after"), self.ev_min_after.map(|m| m.0)),
            (format!("{name}_ev_min_after_mm"), mm(self.ev_min_after.map(|m| m.1))),
            (format!("{name}_pw_peak_offset_mm"), mm(self.pw_peak_offset)),
            (format!("{name}_sw_crack"), self.sw_crack),
            (format!("{name}_sw_2mm"), self.sw_beside),
        ]
    }

    /// The inverse of [`Self::columns`], from a stored summary row.
    pub fn from_columns(name: &str, num: impl Fn(&str) -> Option<f64>) -> Self {
        let get = |c: &str| num(&format!("{name}_{c}"));
        let m = |c: &str| get(c).map(|v| v * 1e-3);
        let pair = |v: &str, d: &str| get(v).zip(m(d));
        CutMetrics {
            crack: m("crack_mm"),
            ev_crack: get("ev_crack"),
            ev_min_before: pair("ev_min_before", "ev_min_before_mm"),
            ev_min_after: pair("ev_min_after", "ev_min_after_mm"),
            pw_peak_offset: m("pw_peak_offset_mm"),
            sw_crack: get("sw_crack"),
            sw_beside: get("sw_2mm"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crack at s = 5 mm on a 10 mm line (points every 0.5 mm): ε_v tensile at the
    /// crack with minima 1.5 mm before and 2.5 mm after it, p_w largest 1 mm after it,
    /// S_w 0.05 at the crack rising linearly to 1 at 2.5 mm from it.
    #[test]
    fn reads_the_crossing_and_its_surroundings() {
        let s: Vec<f64> = (0..=20).map(|i| i as f64 * 0.5e-3).collect();
        let r = |x: f64| (x - 5e-3).abs();
        let cut = Cut {
            d: s.iter().map(|&x| (1.0 - r(x) / 2e-3).max(0.0)).collect(),
            pw: s
                .iter()
                .map(|&x| 1e6 + 1e5 * (-(x - 6e-3).powi(2) / 1e-6).exp())
                .collect(),
            ev: s
                .iter()
                .map(|&x| match x {
                    x if (x - 5e-3).abs() < 1e-9 => 0.01,
                    x if (x - 3.5e-3).abs() < 1e-9 => -0.002,
                    x if (x - 7.5e-3).abs() < 1e-9 => -0.003,
                    _ => -0.001,
                })
                .collect(),
            sw: s.iter().map(|&x| (0.05 + 0.95 * r(x) / 2.5e-3).min(1.0)).collect(),
            s,
        };
        let m = cut.metrics();
        let close = |a: Option<f64>, b: f64| a.is_some_and(|a| (a - b).abs() < 1e-12);
        assert!(close(m.crack, 5e-3));
        assert!(close(m.ev_crack, 0.01));
        assert!(close(m.ev_min_before.map(|v| v.0), -0.002) && close(m.ev_min_before.map(|v| v.1), 1.5e-3));
        assert!(close(m.ev_min_after.map(|v| v.0), -0.003) && close(m.ev_min_after.map(|v| v.1), 2.5e-3));
        assert!(close(m.pw_peak_offset, 1e-3));
        assert!(close(m.sw_crack, 0.05));
        assert!(close(m.sw_beside, 0.05 + 0.95 * 0.8));
        // The columns read back to the same metrics.
        let cols = m.columns("AB");
        let back = CutMetrics::from_columns("AB", |c| cols.iter().find(|(k, _)| k == c).and_then(|v| v.1));
        assert_eq!(back.crack.map(|v| (v * 1e6).round()), Some(5000.0));
        assert!(close(back.sw_beside, 0.05 + 0.95 * 0.8));
        // Without a point at d ≥ 0.9 there is no crossing and no values.
        let intact = Cut {
            d: vec![0.5; cut.s.len()],
            ..cut
        };
        assert_eq!(intact.metrics(), CutMetrics::default());
    }
}
