//! A small deterministic generator (SplitMix64) and draws from a discrete distribution: the
//! estimates must give the same answer for the same seed, on any machine.

pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Running sums of non-negative weights, to draw an index in proportion to its weight.
pub struct Cdf(Vec<f64>);

impl Cdf {
    pub fn new(weights: impl IntoIterator<Item = f64>) -> Self {
        let mut total = 0.0;
        Self(
            weights
                .into_iter()
                .map(|w| {
                    total += w.max(0.0);
                    total
                })
                .collect(),
        )
    }

    pub fn total(&self) -> f64 {
        self.0.last().copied().unwrap_or(0.0)
    }

    /// An index drawn in proportion to its weight; `None` when every weight is 0.
    pub fn draw(&self, random: &mut Random) -> Option<usize> {
        let total = self.total();
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        let u = random.unit() * total;
        let i = self.0.partition_point(|&c| c <= u);
        Some(i.min(self.0.len() - 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_follow_the_weights_and_skip_zeros() {
        let cdf = Cdf::new([1.0, 0.0, 3.0]);
        let mut random = Random::new(7);
        let mut counts = [0usize; 3];
        for _ in 0..40_000 {
            counts[cdf.draw(&mut random).expect("weights")] += 1;
        }
        assert_eq!(counts[1], 0);
        let share = counts[2] as f64 / 40_000.0;
        assert!((share - 0.75).abs() < 0.01, "share {share}");
        assert!(Cdf::new([0.0, 0.0]).draw(&mut random).is_none());
    }
}
