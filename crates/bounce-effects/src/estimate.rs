//! A Monte Carlo estimate and its standard error.

/// `value` estimates a quantity with standard error `std_error` (one standard deviation of the
/// estimator, from the samples' own variance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub std_error: f64,
    /// How many samples (shadow rays, paths) it took.
    pub samples: usize,
}

impl Estimate {
    /// The mean of `values` and its standard error (the sample standard deviation over
    /// `sqrt(n)`); 0 samples give NaN.
    pub fn mean_of(values: &[f64]) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
        Self {
            value: mean,
            std_error: (var / n).sqrt(),
            samples: values.len(),
        }
    }

    /// The share `hits / trials` of Bernoulli trials. Its standard error is taken at the
    /// Laplace estimate `(hits + 1) / (trials + 2)`, so that no hit (or every hit) does not claim
    /// a standard error of 0.
    pub fn proportion(hits: usize, trials: usize) -> Self {
        let n = trials as f64;
        let laplace = (hits as f64 + 1.0) / (n + 2.0);
        Self {
            value: hits as f64 / n,
            std_error: (laplace * (1.0 - laplace) / n).sqrt(),
            samples: trials,
        }
    }

    /// This estimate divided by `denominator` (exact).
    pub fn scaled(self, denominator: f64) -> Self {
        Self {
            value: self.value / denominator,
            std_error: self.std_error / denominator.abs(),
            samples: self.samples,
        }
    }

    /// `self / other` for independent estimates, its standard error to first order (the delta
    /// method: relative errors add in quadrature).
    pub fn ratio(self, other: Self) -> Self {
        let value = self.value / other.value;
        let rel = (self.std_error / self.value).powi(2) + (other.std_error / other.value).powi(2);
        Self {
            value,
            std_error: value.abs() * rel.sqrt(),
            samples: self.samples + other.samples,
        }
    }

    /// How many standard errors `exact` lies from the estimate.
    pub fn z_score(&self, exact: f64) -> f64 {
        (self.value - exact) / self.std_error
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_standard_error_of_known_values() {
        let e = Estimate::mean_of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(e.value, 2.5);
        // Sample variance 5/3, over 4 samples.
        assert!((e.std_error - (5.0f64 / 12.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_proportion_without_hits_still_has_an_error() {
        let e = Estimate::proportion(0, 100);
        assert_eq!(e.value, 0.0);
        assert!(e.std_error > 0.0 && e.std_error < 0.02);
        let half = Estimate::proportion(50, 100);
        assert!((half.std_error - 0.05).abs() < 1e-3);
    }

    #[test]
    fn ratios_add_relative_errors_in_quadrature() {
        let a = Estimate {
            value: 2.0,
            std_error: 0.2,
            samples: 1,
        };
        let b = Estimate {
            value: 4.0,
            std_error: 0.4,
            samples: 1,
        };
        let r = a.ratio(b);
        assert_eq!(r.value, 0.5);
        assert!((r.std_error - 0.5 * (0.02f64).sqrt()).abs() < 1e-12);
    }
}
