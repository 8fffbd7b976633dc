//! Peak detection on a sampled time series `(t, p)`, e.g. the injection pressure whose first and second
//! maxima mark fracture initiation and re-opening.
//!
//! # Rule
//! * A **peak** is a local maximum: a sample (or the first sample of a plateau of equal values) whose
//!   neighbour before the plateau and neighbour after it are both strictly lower. The series ends are
//!   *not* peaks: a series that rises (or stays flat) up to its last sample has no peak there, and a
//!   series that starts at its maximum and falls has no peak at `t[0]`, because nothing shows the value
//!   would not have kept rising (resp. was not higher before the record started).
//! * Its **prominence** is the standard topographic one: walk from the peak to each side until a sample
//!   strictly higher than the peak, or the end of the series; take the minimum on each side; the
//!   prominence is the peak value minus the *higher* of the two minima. Ground of equal height does
//!   not stop the walk, so two equal peaks separated by a valley both keep the valley depth.
//! * A peak is reported when its prominence is `>= min_prominence`; so noise wiggles whose height above
//!   their surroundings is below `min_prominence` are ignored, whatever the absolute level.
//! * Non-finite pressure samples (NaN, ±inf) are skipped, as if absent; the reported `index` still
//!   refers to the input slices.
//!
//! The prominences are computed in O(n) with a monotonic stack, so long noisy series are cheap.

/// A detected peak: time, value and index of the sample in the input slices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub t: f64,
    pub value: f64,
    pub index: usize,
}

/// All peaks of `p(t)` with prominence at least `min_prominence`, in time order (see the module docs
/// for the exact rule).
///
/// # Panics
/// If `t` and `p` have different lengths.
pub fn peaks(t: &[f64], p: &[f64], min_prominence: f64) -> Vec<Peak> {
    assert_eq!(t.len(), p.len(), "peaks: t and p must have the same length");
    let idx: Vec<usize> = (0..p.len()).filter(|&i| p[i].is_finite()).collect();
    let v: Vec<f64> = idx.iter().map(|&i| p[i]).collect();
    let n = v.len();
    if n < 3 {
        return Vec::new();
    }
    let left = side_minima(v.iter().copied());
    let mut right = side_minima(v.iter().rev().copied());
    right.reverse();

    let mut out = Vec::new();
    let mut i = 1;
    while i + 1 < n {
        if v[i] > v[i - 1] {
            let mut j = i;
            while j + 1 < n && v[j + 1] == v[i] {
                j += 1;
            }
            if j + 1 < n && v[j + 1] < v[i] {
                let prominence = v[i] - left[i].max(right[j]);
                if prominence >= min_prominence {
                    out.push(Peak {
                        t: t[idx[i]],
                        value: v[i],
                        index: idx[i],
                    });
                }
            }
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

/// The first two peaks (in time) of [`peaks`], e.g. initiation and re-opening pressure.
pub fn first_two(t: &[f64], p: &[f64], min_prominence: f64) -> (Option<Peak>, Option<Peak>) {
    let mut it = peaks(t, p, min_prominence).into_iter();
    (it.next(), it.next())
}

/// For every sample `k`, the minimum of the samples strictly before it, scanning back until a sample
/// strictly higher than `v[k]` (or the start). Equals `v[k]` when the previous sample is already higher.
/// A stack holds the candidates for "previous higher sample" (strictly decreasing values), each with the
/// minimum of the stretch between it and the stack entry below it, so every sample is pushed and popped once.
fn side_minima(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut stack: Vec<(f64, f64)> = Vec::new(); // (value, min over (previous stack entry, this entry])
    let mut out = Vec::new();
    for x in v {
        let mut m = f64::INFINITY;
        while let Some(&(y, seg_min)) = stack.last() {
            if y > x {
                break;
            }
            m = m.min(seg_min);
            stack.pop();
        }
        out.push(m.min(x));
        stack.push((x, m.min(x)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn indices(p: &[f64], prom: f64) -> Vec<usize> {
        let t: Vec<f64> = (0..p.len()).map(|i| i as f64).collect();
        peaks(&t, p, prom).iter().map(|k| k.index).collect()
    }

    /// Direct O(n²) implementation of the documented rule, for cross-checking.
    fn brute(p: &[f64], prom: f64) -> Vec<usize> {
        let n = p.len();
        let mut out = Vec::new();
        let mut i = 1;
        while i + 1 < n {
            let mut j = i;
            while j + 1 < n && p[j + 1] == p[i] {
                j += 1;
            }
            if p[i] > p[i - 1] && j + 1 < n && p[j + 1] < p[i] {
                let h = p[i];
                let lm = p[..i].iter().rev().take_while(|&&x| x <= h).fold(h, |a, &b| a.min(b));
                let rm = p[j + 1..].iter().take_while(|&&x| x <= h).fold(h, |a, &b| a.min(b));
                if h - lm.max(rm) >= prom {
                    out.push(i);
                }
            }
            i = j.max(i) + 1;
        }
        out
    }

    fn two_bumps(t: f64) -> f64 {
        5.0 * (-(t - 3.0).powi(2) / 0.5).exp() + 4.0 * (-(t - 7.0).powi(2) / 0.5).exp() + 0.5
    }

    #[test]
    fn clean_two_peak_curve() {
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
        let p: Vec<f64> = t.iter().map(|&t| two_bumps(t)).collect();
        let found = peaks(&t, &p, 0.5);
        assert_eq!(found.len(), 2);
        assert_eq!(found[0].index, 300);
        assert!((found[0].t - 3.0).abs() < 1e-12 && (found[0].value - 5.5).abs() < 1e-6);
        assert_eq!(found[1].index, 700);
        let (a, b) = first_two(&t, &p, 0.5);
        assert_eq!((a.unwrap().index, b.unwrap().index), (300, 700));
    }

    #[test]
    fn noise_below_prominence_is_ignored() {
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
        // high-frequency wiggle of amplitude 0.05 (peak-to-valley 0.1)
        let p: Vec<f64> = t.iter().map(|&t| two_bumps(t) + 0.05 * (t * 150.0).sin()).collect();
        assert!(peaks(&t, &p, 0.0).len() > 20, "the wiggles are local maxima");
        let found = peaks(&t, &p, 0.5);
        assert_eq!(found.len(), 2);
        assert!((found[0].t - 3.0).abs() < 0.05 && (found[1].t - 7.0).abs() < 0.05);
    }

    #[test]
    fn prominence_uses_higher_of_the_two_minima() {
        // peak 5 at 1: left min 0, right min 2 (walk stops at 8) -> prominence 3; peak 8 at 3: 8 - max(0, 1) = 7
        let p = [0.0, 5.0, 2.0, 8.0, 1.0];
        assert_eq!(indices(&p, 3.0), vec![1, 3]);
        assert_eq!(indices(&p, 3.5), vec![3]);
        assert_eq!(indices(&p, 7.0), vec![3]);
        assert_eq!(indices(&p, 7.01), Vec::<usize>::new());
        // equal peaks: equal ground does not stop the walk, both keep prominence 4
        assert_eq!(indices(&[0.0, 4.0, 1.0, 4.0, 0.0], 4.0), vec![1, 3]);
    }

    #[test]
    fn plateau_counts_once_at_first_sample() {
        assert_eq!(indices(&[0.0, 1.0, 3.0, 3.0, 3.0, 1.0, 0.0], 1.0), vec![2]);
        // a shoulder (flat then rising) is not a peak
        assert_eq!(indices(&[0.0, 2.0, 2.0, 3.0, 0.0], 0.5), vec![3]);
        // a plateau reaching the end is not a peak
        assert_eq!(indices(&[0.0, 1.0, 2.0, 2.0], 0.0), Vec::<usize>::new());
    }

    #[test]
    fn monotone_series_have_no_peak() {
        let up: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let down: Vec<f64> = up.iter().rev().copied().collect();
        assert!(
            indices(&up, 0.0).is_empty(),
            "rising to the end: no peak at the last sample"
        );
        assert!(
            indices(&down, 0.0).is_empty(),
            "falling from the start: no peak at the first sample"
        );
        assert!(indices(&[2.0; 10], 0.0).is_empty());
    }

    #[test]
    fn edge_cases() {
        assert!(peaks(&[], &[], 0.0).is_empty());
        assert!(peaks(&[0.0], &[1.0], 0.0).is_empty());
        assert!(peaks(&[0.0, 1.0], &[1.0, 0.0], 0.0).is_empty());
        assert_eq!(first_two(&[], &[], 0.0), (None, None));
        let (a, b) = first_two(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], 0.5);
        assert_eq!(
            a,
            Some(Peak {
                t: 1.0,
                value: 1.0,
                index: 1
            })
        );
        assert_eq!(b, None);
    }

    #[test]
    fn non_finite_samples_are_skipped() {
        // NaN between the rise and the fall does not split the peak; index refers to the input
        assert_eq!(indices(&[0.0, 1.0, f64::NAN, 3.0, f64::NAN, 1.0], 1.0), vec![3]);
        assert!(indices(&[f64::NAN; 5], 0.0).is_empty());
    }

    #[test]
    fn matches_brute_force_on_random_series() {
        let mut s: u64 = 0x2545F4914F6CDD1D;
        for _ in 0..200 {
            let n = 1 + (s % 60) as usize;
            let p: Vec<f64> = (0..n)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    (s % 7) as f64 // few levels: many plateaus and ties
                })
                .collect();
            for prom in [0.0, 1.0, 2.5, 4.0] {
                assert_eq!(indices(&p, prom), brute(&p, prom), "p = {p:?}, prom = {prom}");
            }
        }
    }

    #[test]
    #[should_panic(expected = "same length")]
    fn length_mismatch_panics() {
        peaks(&[0.0, 1.0], &[0.0], 0.0);
    }
}
