//! The guide law: aim where the buoy will be in `lead` seconds if it went straight.

use skfacl::apollonius::{Engagement, Error as GuideError, GuideLaw, Vector2};

/// Why [`AimAhead`] refused an engagement.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AimError {
    /// The tug left the harbour (the law is only charted inside it).
    #[error("tug at ({x}, {y}) is outside the harbour (radius {radius} m)")]
    OutsideHarbour {
        /// The tug's x (m).
        x: f64,
        /// The tug's y (m).
        y: f64,
        /// The harbour's radius (m).
        radius: f64,
    },
    /// The aim point is the tug itself: no direction to steer.
    #[error("the aim point is on the tug")]
    OnAimPoint,
}

/// The law's error as the guide crate's, typed: a caller reads it back with
/// `Error::custom_ref::<AimError>()` (through the trainer, `guide_error`).
impl From<AimError> for GuideError {
    fn from(e: AimError) -> Self {
        GuideError::custom(e)
    }
}

/// Lead pursuit: the heading towards the buoy's straight-line position `lead` s
/// ahead, charted inside a harbour of `radius` m around the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AimAhead {
    /// How far ahead to aim (s).
    pub lead: f64,
    /// The harbour's radius (m): outside it the law refuses.
    pub radius: f64,
}

impl AimAhead {
    /// The heading, failing with the law's own error.
    ///
    /// # Errors
    /// [`AimError`].
    pub fn aim(&self, e: &Engagement) -> Result<f64, AimError> {
        if e.pursuer.coords.norm() > self.radius {
            return Err(AimError::OutsideHarbour {
                x: e.pursuer.x,
                y: e.pursuer.y,
                radius: self.radius,
            });
        }
        let ahead = e.evader
            + Vector2::new(e.evader_heading.cos(), e.evader_heading.sin())
                * e.evader_speed
                * self.lead;
        let d = ahead - e.pursuer;
        if d.norm() == 0.0 {
            return Err(AimError::OnAimPoint);
        }
        Ok(d.y.atan2(d.x))
    }
}

impl GuideLaw for AimAhead {
    fn heading(&self, e: &Engagement) -> Result<f64, GuideError> {
        Ok(self.aim(e)?)
    }
}
