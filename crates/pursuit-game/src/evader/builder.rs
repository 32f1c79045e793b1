//! Building the behaviour a [`BehaviourSpec`] describes.

use super::behaviour::{EvaderBehaviour, GoalSeeking, StraightLine};
use super::random::RandomEvader;
use super::scripted::Scripted;
use super::smart::SmartEvader;
use super::spec::BehaviourSpec;
use crate::error::Error;

impl BehaviourSpec {
    /// Builds the behaviour; [`BehaviourSpec::Controlled`] has none
    /// ([`Error::ControlledEvader`]).
    ///
    /// # Errors
    /// As [`BehaviourSpec::validate`], naming the field under `behaviour`.
    pub fn build(&self) -> Result<Box<dyn EvaderBehaviour>, Error> {
        self.validate("behaviour")?;
        self.build_checked().ok_or(Error::ControlledEvader)
    }

    /// Builds a behaviour whose spec has been validated (as part of a
    /// [`Scenario::check`](crate::Scenario::check)); `None` for
    /// [`BehaviourSpec::Controlled`], whose heading is an action.
    pub(crate) fn build_checked(&self) -> Option<Box<dyn EvaderBehaviour>> {
        Some(match self {
            Self::Straight => Box::new(StraightLine),
            Self::GoalSeeking => Box::new(GoalSeeking),
            Self::Controlled => return None,
            Self::Scripted { changes } => Box::new(Scripted::new_unchecked(changes.clone())),
            Self::Smart(params) => Box::new(SmartEvader::new_unchecked(*params)),
            Self::Random(params) => Box::new(RandomEvader::new_unchecked(*params)),
        })
    }
}
