//! Numerical integration over a square: Gauss–Legendre rules, fixed tensor-product grids, and a
//! globally adaptive subdivision for integrands with kinks and edges (a spot's cone edge, the
//! horizon of a receiver's plane crossing the patch).

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

use crate::error::ReferenceError;

/// The largest Gauss–Legendre order accepted: beyond it the Newton iteration below still works,
/// but nothing here needs it.
pub const MAX_ORDER: usize = 64;

/// The `n`-point Gauss–Legendre rule on [-1, 1]: `(nodes, weights)`, exact for polynomials of
/// degree up to `2n - 1`.
///
/// The nodes are the roots of the Legendre polynomial `P_n`, found by Newton's method from the
/// Chebyshev-like guess `cos(pi (i + 3/4) / (n + 1/2))` (close enough that the iteration
/// converges to the `i`-th root in a few steps); the weights are `2 / ((1 - x²) P_n'(x)²)`.
pub fn gauss_legendre(n: usize) -> Result<(Vec<f64>, Vec<f64>), ReferenceError> {
    if n == 0 || n > MAX_ORDER {
        return Err(ReferenceError::InvalidParameter {
            name: "quadrature order",
            value: n as f64,
            reason: "must be between 1 and 64",
        });
    }
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(n, x);
            let step = p / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        // The roots lie strictly inside (-1, 1), where P_n' is finite and non-zero.
        let (_, dp) = legendre(n, x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        // Roots come in ± pairs; the middle one of an odd rule is 0.
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    Ok((nodes, weights))
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, dp)
}

/// A tensor-product Gauss–Legendre rule ready to apply to rectangles.
#[derive(Clone, Debug)]
pub struct Rule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl Rule {
    pub fn new(order: usize) -> Result<Rule, ReferenceError> {
        let (nodes, weights) = gauss_legendre(order)?;
        Ok(Rule { nodes, weights })
    }

    pub fn order(&self) -> usize {
        self.nodes.len()
    }

    /// `∫∫ f` over `[u0, u1] x [v0, v1]` by the `order²`-point product rule.
    pub fn apply(&self, f: &impl Fn(f64, f64) -> f64, cell: Cell) -> f64 {
        let (hu, hv) = (0.5 * (cell.u1 - cell.u0), 0.5 * (cell.v1 - cell.v0));
        let (cu, cv) = (0.5 * (cell.u0 + cell.u1), 0.5 * (cell.v0 + cell.v1));
        let mut sum = 0.0;
        for (yv, wv) in self.nodes.iter().zip(&self.weights) {
            let v = cv + hv * yv;
            let mut row = 0.0;
            for (yu, wu) in self.nodes.iter().zip(&self.weights) {
                row += wu * f(cu + hu * yu, v);
            }
            sum += wv * row;
        }
        sum * hu * hv
    }

    /// `∫∫ f` over `[-1, 1]²` by the product rule on a `cells x cells` grid (composite).
    pub fn apply_grid(&self, f: &impl Fn(f64, f64) -> f64, cells: usize) -> f64 {
        let n = cells.max(1);
        let side = 2.0 / n as f64;
        let mut sum = 0.0;
        for j in 0..n {
            for i in 0..n {
                let (u0, v0) = (-1.0 + i as f64 * side, -1.0 + j as f64 * side);
                sum += self.apply(
                    f,
                    Cell {
                        u0,
                        u1: u0 + side,
                        v0,
                        v1: v0 + side,
                    },
                );
            }
        }
        sum
    }
}

/// An axis-aligned rectangle of the integration domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub u0: f64,
    pub u1: f64,
    pub v0: f64,
    pub v1: f64,
}

impl Cell {
    fn quadrants(self) -> [Cell; 4] {
        let (um, vm) = (0.5 * (self.u0 + self.u1), 0.5 * (self.v0 + self.v1));
        [
            Cell {
                u1: um,
                v1: vm,
                ..self
            },
            Cell {
                u0: um,
                v1: vm,
                ..self
            },
            Cell {
                u1: um,
                v0: vm,
                ..self
            },
            Cell {
                u0: um,
                v0: vm,
                ..self
            },
        ]
    }
}

/// How hard [`integrate_adaptive`] tries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveOptions {
    /// Gauss–Legendre points per axis in every cell.
    pub order: usize,
    /// Stop when the summed error estimate is below this fraction of the integral's magnitude.
    pub relative_tolerance: f64,
    /// ... or below this absolute value (for integrals that are 0 or nearly so).
    pub absolute_tolerance: f64,
    /// Give up (an error) after this many integrand evaluations.
    pub max_evaluations: usize,
}

/// The defaults suit a reference for GPU comparisons (percent-level tolerances), for smooth and
/// for discontinuous integrands alike: order 6 (lower orders have too few nodes to see every cell
/// a hard spot edge cuts), a relative tolerance of 1e-5 (the estimate is conservative), and 10^8
/// evaluations, well above what a hard edge takes. docs/rendering.md has the measured errors and
/// costs behind these choices.
impl Default for AdaptiveOptions {
    fn default() -> Self {
        Self {
            order: 6,
            relative_tolerance: 1e-5,
            absolute_tolerance: 1e-300,
            max_evaluations: 100_000_000,
        }
    }
}

/// The result of an adaptive integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integral {
    pub value: f64,
    /// The sum over the cells of `|fine - coarse| + |coarse - lower|`, where `coarse` is the rule
    /// on the cell, `fine` the rule on its four quadrants (the value uses `fine`) and `lower` the
    /// rule one order lower on the cell: an upper estimate of the error of `value` for integrands
    /// that are smooth inside each cell.
    ///
    /// A node-based estimate cannot see what falls between the nodes: a step placed where the
    /// coarse and fine rules give the same partial weights (with symmetric rules, a step just
    /// left of a cell's middle gives both exactly half) scores 0. The lower-order rule, whose
    /// nodes interlace the others, catches those cases; it makes a miss unlikely, not impossible,
    /// so for discontinuous integrands check the value against a tighter tolerance.
    pub error_estimate: f64,
    pub evaluations: usize,
    pub cells: usize,
}

/// A cell with its estimate, ordered by its error so that the heap splits the worst one next.
struct Scored {
    cell: Cell,
    fine: f64,
    error: f64,
}

impl PartialEq for Scored {
    fn eq(&self, other: &Self) -> bool {
        self.error.total_cmp(&other.error) == Ordering::Equal
    }
}
impl Eq for Scored {}
impl PartialOrd for Scored {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Scored {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// Side of the initial grid: cells are scored before any is accepted, so a feature smaller than
/// the whole square (a cone edge, a horizon) cannot hide between the nodes of one coarse rule.
const INITIAL_CELLS: usize = 4;

/// `∫∫ f` over `[-1, 1]²`, globally adaptive: start from a 4 x 4 grid, score every cell (see
/// [`Integral::error_estimate`]), and keep splitting the cell with the largest score until the
/// summed score is within tolerance. Smooth integrands converge like the product rule
/// (exponentially in the order); an edge or kink costs cells along it.
// Whole: one subdivision loop; its heap of cells and running sums are its state.
pub fn integrate_adaptive(
    f: &impl Fn(f64, f64) -> f64,
    options: &AdaptiveOptions,
) -> Result<Integral, ReferenceError> {
    let positive = |name, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(ReferenceError::InvalidParameter {
                name,
                value,
                reason: "must be finite and positive",
            })
        }
    };
    positive("relative_tolerance", options.relative_tolerance)?;
    positive("absolute_tolerance", options.absolute_tolerance)?;
    let rule = Rule::new(options.order)?;
    // The lower-order rule only checks the cell (order 1 has none below it: itself again).
    let lower = Rule::new(options.order.saturating_sub(1).max(1))?;
    let per_cell = 5 * rule.order() * rule.order() + lower.order() * lower.order();
    let mut evaluations = 0;
    let score = |cell: Cell, evaluations: &mut usize| {
        let coarse = rule.apply(f, cell);
        let check = lower.apply(f, cell);
        let fine: f64 = cell.quadrants().iter().map(|q| rule.apply(f, *q)).sum();
        *evaluations += per_cell;
        Scored {
            cell,
            fine,
            error: (fine - coarse).abs() + (coarse - check).abs(),
        }
    };
    let mut heap = BinaryHeap::new();
    let side = 2.0 / INITIAL_CELLS as f64;
    for j in 0..INITIAL_CELLS {
        for i in 0..INITIAL_CELLS {
            let (u0, v0) = (-1.0 + i as f64 * side, -1.0 + j as f64 * side);
            let cell = Cell {
                u0,
                u1: u0 + side,
                v0,
                v1: v0 + side,
            };
            heap.push(score(cell, &mut evaluations));
        }
    }
    let sums = |heap: &BinaryHeap<Scored>| -> (f64, f64) {
        heap.iter()
            .fold((0.0, 0.0), |(v, e), s| (v + s.fine, e + s.error))
    };
    let tolerance =
        |value: f64| (options.relative_tolerance * value.abs()).max(options.absolute_tolerance);
    // Running sums, updated as cells are split (re-summing the heap every step would make the
    // whole O(cells²)); re-summed exactly before accepting, so no drift can end the loop early.
    let (mut value, mut error) = sums(&heap);
    loop {
        if !(value.is_finite() && error.is_finite()) {
            return Err(ReferenceError::NonFiniteIntegral);
        }
        if error <= tolerance(value) {
            (value, error) = sums(&heap);
            if error <= tolerance(value) {
                return Ok(Integral {
                    value,
                    error_estimate: error,
                    evaluations,
                    cells: heap.len(),
                });
            }
        }
        if evaluations + 4 * per_cell > options.max_evaluations {
            return Err(ReferenceError::NotConverged {
                evaluations,
                error_estimate: error,
                tolerance: tolerance(value),
            });
        }
        let Some(worst) = heap.pop() else {
            return Err(ReferenceError::NonFiniteIntegral);
        };
        value -= worst.fine;
        error -= worst.error;
        for quadrant in worst.cell.quadrants() {
            let scored = score(quadrant, &mut evaluations);
            value += scored.fine;
            error += scored.error;
            heap.push(scored);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_up_to_degree_2n_minus_1_exactly() {
        for n in [1usize, 2, 3, 5, 8, 16, 33, 64] {
            let (x, w) = gauss_legendre(n).unwrap();
            assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-13, "n = {n}");
            for degree in 0..(2 * n).min(40) {
                let numeric: f64 = x
                    .iter()
                    .zip(&w)
                    .map(|(x, w)| w * x.powi(degree as i32))
                    .sum();
                let exact = if degree % 2 == 1 {
                    0.0
                } else {
                    2.0 / (degree as f64 + 1.0)
                };
                assert!(
                    (numeric - exact).abs() < 1e-13,
                    "n = {n}, x^{degree}: {numeric}"
                );
            }
            // Nodes ascending inside (-1, 1).
            assert!(x.windows(2).all(|p| p[0] < p[1]) && x[0] > -1.0 && x[n - 1] < 1.0);
        }
    }

    #[test]
    fn orders_outside_the_range_are_refused() {
        assert!(gauss_legendre(0).is_err());
        assert!(gauss_legendre(MAX_ORDER + 1).is_err());
    }

    #[test]
    fn adaptive_resolves_a_discontinuity() {
        // The indicator of the disk of radius 0.8: area pi 0.64.
        let f = |u: f64, v: f64| if u * u + v * v < 0.64 { 1.0 } else { 0.0 };
        let options = AdaptiveOptions {
            order: 2,
            relative_tolerance: 1e-4,
            ..AdaptiveOptions::default()
        };
        let result = integrate_adaptive(&f, &options).unwrap();
        let exact = PI * 0.64;
        assert!(
            (result.value / exact - 1.0).abs() < 1e-3,
            "{} vs {exact}",
            result.value
        );
    }

    #[test]
    fn adaptive_is_exact_for_smooth_integrands_at_once() {
        let f = |u: f64, v: f64| (u + 2.0 * v).exp();
        let exact = (1f64.exp() - (-1f64).exp()) * ((2f64).exp() - (-2f64).exp()) / 2.0;
        let result = integrate_adaptive(&f, &AdaptiveOptions::default()).unwrap();
        assert!(
            (result.value / exact - 1.0).abs() < 1e-12,
            "{}",
            result.value
        );
        assert_eq!(
            result.cells,
            INITIAL_CELLS * INITIAL_CELLS,
            "no split needed"
        );
    }

    #[test]
    fn a_budget_too_small_is_an_error_not_a_wrong_answer() {
        let f = |u: f64, _v: f64| if u < 0.123 { 1.0 } else { 0.0 };
        let options = AdaptiveOptions {
            relative_tolerance: 1e-12,
            max_evaluations: 10_000,
            ..AdaptiveOptions::default()
        };
        let err = integrate_adaptive(&f, &options).unwrap_err();
        assert!(matches!(err, ReferenceError::NotConverged { .. }), "{err}");
        let nan = |_u: f64, _v: f64| f64::NAN;
        assert!(integrate_adaptive(&nan, &AdaptiveOptions::default()).is_err());
    }
}
