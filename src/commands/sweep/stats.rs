//! Medians and spreads of repeated timings, the Pareto front of (time, error) points, and the
//! error a front reaches at a given time.

/// The median, minimum and maximum of repeated measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    /// NaN everywhere for no values (a device without timestamp queries).
    pub fn of(values: &[f64]) -> Spread {
        let mut v: Vec<f64> = values.to_vec();
        v.sort_by(f64::total_cmp);
        match v.len() {
            0 => Spread {
                median: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            },
            n => Spread {
                median: if n % 2 == 1 {
                    v[n / 2]
                } else {
                    0.5 * (v[n / 2 - 1] + v[n / 2])
                },
                min: v[0],
                max: v[n - 1],
            },
        }
    }
}

/// `true` for each point no other point dominates (another at most as slow and at most as wrong,
/// and better in one of the two). Points with a non-finite coordinate are never on the front.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    points
        .iter()
        .map(|p| {
            finite(p)
                && !points
                    .iter()
                    .any(|q| finite(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// The front of `points` sorted by time (equal points kept once).
pub fn front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut f: Vec<(f64, f64)> = points
        .iter()
        .zip(pareto_front(points))
        .filter(|(_, on)| *on)
        .map(|(p, _)| *p)
        .collect();
    f.sort_by(|a, b| a.0.total_cmp(&b.0));
    f.dedup();
    f
}

/// The error a front (sorted by time) reaches in time `t`: interpolated linearly in log-log
/// between its points, its best error past its slowest point, `None` before its fastest.
pub fn error_at(front: &[(f64, f64)], t: f64) -> Option<f64> {
    let first = front.first()?;
    if t < first.0 {
        return None;
    }
    for pair in front.windows(2) {
        let ((t0, e0), (t1, e1)) = (pair[0], pair[1]);
        if t <= t1 {
            if t1 <= t0 || e0 <= 0.0 || e1 <= 0.0 {
                return Some(e1.min(e0));
            }
            let a = (t.ln() - t0.ln()) / (t1.ln() - t0.ln());
            return Some((e0.ln() + a * (e1.ln() - e0.ln())).exp());
        }
    }
    front.last().map(|p| p.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_is_median_min_max() {
        let s = Spread::of(&[3.0, 1.0, 2.0]);
        assert_eq!((s.median, s.min, s.max), (2.0, 1.0, 3.0));
        assert_eq!(Spread::of(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
        assert!(Spread::of(&[]).median.is_nan());
    }

    #[test]
    fn the_front_keeps_the_undominated_points() {
        let points = [
            (1.0, 0.5),
            (2.0, 0.2),
            (2.0, 0.3),  // dominated by (2, 0.2)
            (3.0, 0.25), // dominated by (2, 0.2)
            (4.0, 0.1),
            (f64::NAN, 0.0), // never on the front
        ];
        assert_eq!(
            pareto_front(&points),
            [true, true, false, false, true, false]
        );
        assert_eq!(front(&points), [(1.0, 0.5), (2.0, 0.2), (4.0, 0.1)]);
    }

    #[test]
    fn error_at_interpolates_in_log_log() {
        let f = [(1.0, 1.0), (100.0, 0.01)];
        assert_eq!(error_at(&f, 0.5), None);
        let mid = error_at(&f, 10.0).unwrap();
        assert!((mid - 0.1).abs() < 1e-12, "{mid}");
        assert_eq!(error_at(&f, 1000.0), Some(0.01));
        assert_eq!(error_at(&f, 1.0), Some(1.0));
    }
}
