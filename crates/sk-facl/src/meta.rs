//! The meta-game of population self-play: a zero-sum matrix game between the
//! populations of the two sides, and its solution by regret matching.
//!
//! Entry `(i, j)` of the matrix is the payoff of pursuer member `i` against evader
//! member `j` (the evader maximises it, the pursuers minimise it). The solver is
//! regret matching+ with alternating updates and linearly weighted averages
//! (Tammelin, 2014; Tammelin et al., 2015), a plain loop of additions and
//! multiplications: the same matrix gives the same mixtures, bit for bit, on every
//! machine.

use crate::Error;

/// A zero-sum game: `rows` pursuer members, `cols` evader members, payoffs row by
/// row.
#[derive(Debug, Clone, PartialEq)]
pub struct MetaGame {
    rows: usize,
    cols: usize,
    payoff: Vec<f64>,
}

/// The solution of a [`MetaGame`]: a mixture for each side and how far it is
/// from an equilibrium of the matrix.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MetaSolution {
    /// The pursuers' weights, one per row.
    pub pursuers: Vec<f64>,
    /// The evader's weights, one per column.
    pub evader: Vec<f64>,
    /// The value of the pair: `pursuersᵀ · M · evader`.
    pub value: f64,
    /// The matrix's NashConv of the pair: the best column against `pursuers`
    /// minus the best row against `evader` (0 at an exact equilibrium).
    pub gap: f64,
    /// Iterations of regret matching run.
    pub iterations: usize,
}

/// Iterations of regret matching at most.
pub const META_ITERATIONS: usize = 100_000;

/// Weights below this share are dropped from a solution (and the rest scaled back
/// to sum 1): what remains are the members an equilibrium plays.
pub const META_PRUNE: f64 = 1e-4;

impl MetaGame {
    /// A game of `rows × cols` payoffs, given row by row.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `meta.payoff` for an empty game, a length
    /// other than `rows × cols` or a payoff that is not finite.
    pub fn new(rows: usize, cols: usize, payoff: Vec<f64>) -> Result<Self, Error> {
        let invalid = |value: f64, reason: &'static str| Error::InvalidParameter {
            field: "meta.payoff",
            value,
            reason,
        };
        if rows == 0 || cols == 0 {
            return Err(invalid(0.0, "the meta-game needs a member on each side"));
        }
        if rows.checked_mul(cols) != Some(payoff.len()) {
            return Err(invalid(payoff.len() as f64, "needs rows × cols payoffs"));
        }
        if let Some(&p) = payoff.iter().find(|p| !p.is_finite()) {
            return Err(invalid(p, "every payoff must be finite"));
        }
        Ok(Self { rows, cols, payoff })
    }

    /// Pursuer members (rows).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Evader members (columns).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The payoff of row `i` against column `j`.
    pub fn payoff(&self, i: usize, j: usize) -> f64 {
        self.payoff[i * self.cols + j]
    }

    /// The evader's payoff of each column against the pursuers' mixture `p`.
    pub fn column_values(&self, p: &[f64]) -> Vec<f64> {
        (0..self.cols)
            .map(|j| (0..self.rows).map(|i| p[i] * self.payoff(i, j)).sum())
            .collect()
    }

    /// The evader's payoff against each row, for the evader's mixture `e`.
    pub fn row_values(&self, e: &[f64]) -> Vec<f64> {
        (0..self.rows)
            .map(|i| (0..self.cols).map(|j| e[j] * self.payoff(i, j)).sum())
            .collect()
    }

    /// The matrix's NashConv of a pair of mixtures: the best column against `p`
    /// minus the best (smallest) row against `e`.
    pub fn gap(&self, p: &[f64], e: &[f64]) -> f64 {
        let best_col = self
            .column_values(p)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        let best_row = self.row_values(e).into_iter().fold(f64::INFINITY, f64::min);
        best_col - best_row
    }

    /// Solves the game by regret matching+: [`META_ITERATIONS`] rounds at most,
    /// stopping once the averaged pair's gap is at most `1e-9` of the payoffs'
    /// range (checked every 1000 rounds); then weights below [`META_PRUNE`] are
    /// dropped. A dominant member gets weight 1.
    pub fn solve(&self) -> MetaSolution {
        let (m, n) = (self.rows, self.cols);
        let (lo, hi) = self
            .payoff
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let tolerance = 1e-9 * (hi - lo).max(1.0);
        let mut side_p = Side::new(m);
        let mut side_e = Side::new(n);
        let mut iterations = 0;
        while iterations < META_ITERATIONS {
            iterations += 1;
            let weight = iterations as f64;
            // The pursuers move first (they minimise), then the evader answers.
            let rows = self.row_values(&side_e.strategy);
            side_p.step(&rows, weight, |r, value, row| (r + value - row).max(0.0));
            let cols = self.column_values(&side_p.strategy);
            side_e.step(&cols, weight, |r, value, col| (r + col - value).max(0.0));
            if iterations.is_multiple_of(1000)
                && self.gap(&normalised(&side_p.average), &normalised(&side_e.average)) <= tolerance
            {
                break;
            }
        }
        let pursuers = pruned(&normalised(&side_p.average));
        let evader = pruned(&normalised(&side_e.average));
        let value = self
            .row_values(&evader)
            .iter()
            .zip(&pursuers)
            .map(|(v, w)| v * w)
            .sum();
        let gap = self.gap(&pursuers, &evader);
        MetaSolution {
            pursuers,
            evader,
            value,
            gap,
            iterations,
        }
    }
}

/// One side of the meta-game in [`MetaGame::solve`]: its regrets, its current
/// strategy and its weighted average strategy.
struct Side {
    regret: Vec<f64>,
    strategy: Vec<f64>,
    average: Vec<f64>,
}

impl Side {
    /// A side of `members` members: no regret, no average, the uniform strategy.
    fn new(members: usize) -> Self {
        Self {
            regret: vec![0.0; members],
            strategy: vec![1.0 / members as f64; members],
            average: vec![0.0; members],
        }
    }

    /// One round of regret matching+ against `values` (the payoff of each of the
    /// side's members against the other side's strategy): the strategy is matched
    /// to the regrets, each regret becomes `update(regret, value, values[i])` with
    /// `value` the strategy's payoff, the strategy is matched again and added to the
    /// average with `weight`.
    fn step(&mut self, values: &[f64], weight: f64, update: impl Fn(f64, f64, f64) -> f64) {
        regret_match(&self.regret, &mut self.strategy);
        let value: f64 = self.strategy.iter().zip(values).map(|(a, b)| a * b).sum();
        for (r, v) in self.regret.iter_mut().zip(values) {
            *r = update(*r, value, *v);
        }
        regret_match(&self.regret, &mut self.strategy);
        for (a, x) in self.average.iter_mut().zip(&self.strategy) {
            *a += weight * x;
        }
    }
}

/// The strategy of positive regrets (uniform when none is positive).
fn regret_match(regret: &[f64], strategy: &mut [f64]) {
    let total: f64 = regret.iter().sum();
    if total > 0.0 {
        for (s, r) in strategy.iter_mut().zip(regret) {
            *s = r / total;
        }
    } else {
        let uniform = 1.0 / strategy.len() as f64;
        strategy.fill(uniform);
    }
}

fn normalised(weights: &[f64]) -> Vec<f64> {
    let total: f64 = weights.iter().sum();
    weights.iter().map(|w| w / total).collect()
}

/// Drops weights below [`META_PRUNE`] and scales the rest to sum 1.
fn pruned(weights: &[f64]) -> Vec<f64> {
    let kept: Vec<f64> = weights
        .iter()
        .map(|&w| if w < META_PRUNE { 0.0 } else { w })
        .collect();
    normalised(&kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn game(rows: usize, cols: usize, payoff: &[f64]) -> MetaGame {
        MetaGame::new(rows, cols, payoff.to_vec()).unwrap()
    }

    #[test]
    fn matching_pennies_is_solved_at_one_half() {
        let g = game(2, 2, &[1.0, -1.0, -1.0, 1.0]);
        let s = g.solve();
        for w in s.pursuers.iter().chain(&s.evader) {
            assert!((w - 0.5).abs() < 1e-3, "{s:?}");
        }
        assert!(s.value.abs() < 1e-3 && s.gap < 1e-3, "{s:?}");
    }

    #[test]
    fn a_dominant_member_takes_all_the_weight() {
        // Row 1 concedes less than row 0 against every column; column 0 pays more
        // than column 1 against every row: the saddle point is (1, 0), value 3.
        let g = game(2, 2, &[5.0, 4.0, 3.0, 1.0]);
        let s = g.solve();
        assert_eq!(s.pursuers, vec![0.0, 1.0]);
        assert_eq!(s.evader, vec![1.0, 0.0]);
        assert!((s.value - 3.0).abs() < 1e-12, "{s:?}");
        assert!(s.gap.abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn a_3x3_game_meets_its_known_value() {
        // Rock-paper-scissors scaled and shifted: value 10, uniform equilibrium.
        let g = game(3, 3, &[10.0, 12.0, 8.0, 8.0, 10.0, 12.0, 12.0, 8.0, 10.0]);
        let s = g.solve();
        assert!((s.value - 10.0).abs() < 1e-3, "{s:?}");
        assert!(s.gap < 1e-2, "{s:?}");
        for w in s.pursuers.iter().chain(&s.evader) {
            assert!((w - 1.0 / 3.0).abs() < 1e-2, "{s:?}");
        }
    }

    #[test]
    fn the_same_matrix_gives_the_same_bits() {
        let g = game(2, 3, &[3.0, 1.0, 4.0, 1.0, 5.0, 9.0]);
        assert_eq!(g.solve(), g.solve());
    }

    proptest::proptest! {
        /// On any small game the solution is a pair of distributions whose value
        /// lies between the pure maximin and minimax, and whose gap (computed
        /// independently from the matrix) is small next to the payoffs' range.
        #[test]
        fn solutions_are_near_equilibria(
            rows in 1usize..5,
            cols in 1usize..5,
            cells in proptest::collection::vec(0.0f64..500.0, 16),
        ) {
            let payoff: Vec<f64> = cells[..rows * cols].to_vec();
            let g = MetaGame::new(rows, cols, payoff.clone()).unwrap();
            let s = g.solve();
            for w in [&s.pursuers, &s.evader] {
                proptest::prop_assert!(w.iter().all(|&x| x >= 0.0));
                proptest::prop_assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            }
            let cell = |i: usize, j: usize| payoff[i * cols + j];
            // The evader's guaranteed payoff with a pure column, and the pursuers'.
            let maximin = (0..cols)
                .map(|j| (0..rows).map(|i| cell(i, j)).fold(f64::INFINITY, f64::min))
                .fold(f64::NEG_INFINITY, f64::max);
            let minimax = (0..rows)
                .map(|i| (0..cols).map(|j| cell(i, j)).fold(f64::NEG_INFINITY, f64::max))
                .fold(f64::INFINITY, f64::min);
            let slack = 1.0;
            proptest::prop_assert!(s.value >= maximin - slack && s.value <= minimax + slack);
            let best_col = (0..cols)
                .map(|j| (0..rows).map(|i| s.pursuers[i] * cell(i, j)).sum::<f64>())
                .fold(f64::NEG_INFINITY, f64::max);
            let best_row = (0..rows)
                .map(|i| (0..cols).map(|j| s.evader[j] * cell(i, j)).sum::<f64>())
                .fold(f64::INFINITY, f64::min);
            proptest::prop_assert!((best_col - best_row - s.gap).abs() < 1e-9);
            proptest::prop_assert!(s.gap <= slack, "gap {} of {:?}", s.gap, s);
        }
    }

    #[test]
    fn bad_games_are_refused_with_the_field() {
        for (rows, cols, payoff) in [
            (0, 1, vec![]),
            (2, 2, vec![1.0; 3]),
            (1, 2, vec![1.0, f64::NAN]),
        ] {
            let err = MetaGame::new(rows, cols, payoff).unwrap_err();
            assert!(err.to_string().contains("meta.payoff"), "{err}");
        }
    }
}
