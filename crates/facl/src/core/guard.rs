//! The divergence guard of [`FaclCore`](super::FaclCore): upper bounds on the
//! consequents' magnitudes, and the copy a checked [`UpdateStep`](super::UpdateStep) restores.

/// Below this, the sum of two terms bounded by it cannot overflow.
pub(crate) const SAFE: f64 = f64::MAX / 4.0;

/// Upper bounds on the consequents' magnitudes and the copy a checked step restores.
#[derive(Debug, Clone, Default)]
pub(super) struct Guard {
    /// `>= max_l |w_l|`.
    pub(super) actor: f64,
    /// `>= max_l |theta_l|`.
    pub(super) critic: f64,
    /// The consequents before a checked step (allocated by the first one).
    pub(super) saved_actor: Vec<f64>,
    pub(super) saved_critic: Vec<f64>,
}

impl Guard {
    /// The exact maxima.
    pub(super) fn tighten(&mut self, actor: &[f64], critic: &[f64]) {
        self.actor = max_abs(actor);
        self.critic = max_abs(critic);
    }
}

/// Largest magnitude (of finite values).
pub(super) fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}
