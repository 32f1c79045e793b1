//! The `GuideLaw` trait and the two laws that need no geometry beyond the line of
//! sight: pure pursuit and a fixed heading.

use crate::angle::wrap_angle;
use crate::{Engagement, Error};

/// A guide law: maps an engagement to a commanded heading.
///
/// Contract: for any engagement, either a finite heading in `(-pi, pi]` or a typed
/// [`Error`]. Every law in this crate starts by calling [`Engagement::check`], so a
/// NaN or infinite field, or a negative speed or `dt`, is an error whatever the law
/// would have read.
///
/// A law defined outside this crate reports its own error type through
/// [`Error::custom`] (read back typed with [`Error::custom_ref`]), or a message
/// through [`Error::law`].
///
/// Closures `Fn(&Engagement) -> Result<f64, Error>` are guide laws, so a new law is
/// one line; their output is wrapped to `(-pi, pi]`, and a non-finite output becomes
/// [`Error::NonFinite`] (`"closure heading"`), so the contract holds for them too.
///
/// ```
/// use skfacl_apollonius::{Engagement, Error, GuideLaw, Point2, PurePursuit};
///
/// // Pure pursuit, offset by a fixed lead of 0.1 rad.
/// let lead = |e: &Engagement| -> Result<f64, Error> { Ok(PurePursuit.heading(e)? + 0.1) };
/// let e = Engagement {
///     pursuer: Point2::new(0.0, 0.0),
///     pursuer_heading: 0.0,
///     evader: Point2::new(0.0, 10.0),
///     evader_heading: 0.0,
///     pursuer_speed: 1.0,
///     evader_speed: 1.0,
///     dt: 0.1,
/// };
/// assert!((lead.heading(&e)? - (std::f64::consts::FRAC_PI_2 + 0.1)).abs() < 1e-12);
/// # Ok::<(), Error>(())
/// ```
pub trait GuideLaw {
    /// Commanded heading in radians (wrapped to `(-pi, pi]`).
    ///
    /// # Errors
    /// Whatever the law documents; at least the errors of [`Engagement::check`].
    fn heading(&self, engagement: &Engagement) -> Result<f64, Error>;

    /// The heading, and the line-of-sight angle `beta = atan2(y_E - y_P, x_E - x_P)`
    /// when the law computed it on the way (`None` otherwise, and when the positions
    /// coincide), so that a caller that needs `beta` too does not compute it again.
    /// `beta` is the raw `atan2` value, which may be `-pi`.
    ///
    /// The default calls [`GuideLaw::heading`] and returns `None`; laws that compute
    /// the line of sight override it. The heading is always that of
    /// [`GuideLaw::heading`], bit for bit.
    ///
    /// # Errors
    /// As [`GuideLaw::heading`].
    fn heading_and_line_of_sight(
        &self,
        engagement: &Engagement,
    ) -> Result<(f64, Option<f64>), Error> {
        self.heading(engagement).map(|heading| (heading, None))
    }

    /// [`GuideLaw::heading_and_line_of_sight`] for several engagements at once (for
    /// example one per pursuer of a team, all seeing the same evader), written into
    /// `out` in order; only the first `min(engagements.len(), out.len())` are
    /// evaluated. Laws may share work between the engagements (the Apollonius law
    /// computes the evader's direction once for consecutive engagements with the same
    /// evader heading); the results are those of one call each, bit for bit.
    ///
    /// # Errors
    /// The index of the first engagement that fails, with its error; the entries of
    /// `out` before it are written, the rest are unspecified.
    fn headings_and_lines_of_sight(
        &self,
        engagements: &[Engagement],
        out: &mut [(f64, Option<f64>)],
    ) -> Result<(), (usize, Error)> {
        for (i, (e, slot)) in engagements.iter().zip(out.iter_mut()).enumerate() {
            *slot = self.heading_and_line_of_sight(e).map_err(|err| (i, err))?;
        }
        Ok(())
    }

    /// Whether the law reads more than its own engagement: the [`Context`] of
    /// [`GuideLaw::heading_in_context`]. A caller that runs laws for a team (such as
    /// SK-FACL's agent) gathers the context only for laws that return true, and
    /// calls [`GuideLaw::headings_and_lines_of_sight`] for the others.
    ///
    /// The default is false: a law reads one engagement.
    fn reads_context(&self) -> bool {
        false
    }

    /// The heading (and line of sight, as [`GuideLaw::heading_and_line_of_sight`])
    /// of an agent that also sees a [`Context`]: other engagements that bear on its
    /// choice (threats), for example every pursuer chasing an evader whose own
    /// engagement is its course to a goal
    /// ([`ApolloniusEvasion`](crate::ApolloniusEvasion)), and the time. What a threat
    /// means is the law's to document.
    ///
    /// The default ignores the context and returns
    /// [`GuideLaw::heading_and_line_of_sight`], so every law that reads one
    /// engagement is a law of this kind too.
    ///
    /// # Errors
    /// As [`GuideLaw::heading`], for the own engagement or a threat.
    fn heading_in_context(
        &self,
        engagement: &Engagement,
        context: &Context<'_>,
    ) -> Result<(f64, Option<f64>), Error> {
        let _ = context;
        self.heading_and_line_of_sight(engagement)
    }
}

/// What an agent sees besides its own engagement, for laws that read it
/// ([`GuideLaw::heading_in_context`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct Context<'a> {
    /// Other engagements that bear on the agent's choice; their meaning is the
    /// law's to document (for an evader, one per pursuer chasing it).
    pub threats: &'a [Engagement],
    /// The time since the start of the episode (s), if known.
    pub time: Option<f64>,
}

impl<'a> Context<'a> {
    /// A context of `threats` at `time`.
    #[must_use]
    pub fn new(threats: &'a [Engagement], time: Option<f64>) -> Self {
        Self { threats, time }
    }
}

impl<F: Fn(&Engagement) -> Result<f64, Error>> GuideLaw for F {
    fn heading(&self, engagement: &Engagement) -> Result<f64, Error> {
        let heading = self(engagement)?;
        if heading.is_finite() {
            Ok(wrap_angle(heading))
        } else {
            Err(Error::NonFinite {
                field: "closure heading",
                value: heading,
            })
        }
    }
}

/// Implements [`GuideLaw`] for boxed laws, forwarding every method (so that a boxed
/// law shares work between engagements as the law inside does).
macro_rules! forward_boxed_law {
    ($($dyn_law:ty),*) => {
        $(
            impl GuideLaw for Box<$dyn_law> {
                fn heading(&self, engagement: &Engagement) -> Result<f64, Error> {
                    (**self).heading(engagement)
                }

                fn reads_context(&self) -> bool {
                    (**self).reads_context()
                }

                fn heading_in_context(
                    &self,
                    engagement: &Engagement,
                    context: &Context<'_>,
                ) -> Result<(f64, Option<f64>), Error> {
                    (**self).heading_in_context(engagement, context)
                }

                fn heading_and_line_of_sight(
                    &self,
                    engagement: &Engagement,
                ) -> Result<(f64, Option<f64>), Error> {
                    (**self).heading_and_line_of_sight(engagement)
                }

                fn headings_and_lines_of_sight(
                    &self,
                    engagements: &[Engagement],
                    out: &mut [(f64, Option<f64>)],
                ) -> Result<(), (usize, Error)> {
                    (**self).headings_and_lines_of_sight(engagements, out)
                }
            }
        )*
    };
}

forward_boxed_law!(dyn GuideLaw + '_, dyn GuideLaw + Send + Sync + '_);

/// Implements [`GuideLaw`] for a law that reads its [`Context`]: without a context it
/// is the law `base` (heading and line of sight, bit for bit), and
/// [`GuideLaw::heading_in_context`] is the expression `in_context` (of the law, the
/// engagement and the context). The docs given before `heading` and before
/// `in_context` go on the trait methods.
macro_rules! reads_context_law {
    (
        $law:ty,
        base: |$this:ident| $base:expr,
        $(#[$heading_doc:meta])*
        heading,
        $(#[$context_doc:meta])*
        in_context: |$law_in:ident, $engagement:ident, $context:ident| $in_context:expr $(,)?
    ) => {
        impl $crate::law::GuideLaw for $law {
            $(#[$heading_doc])*
            fn heading(&self, engagement: &$crate::Engagement) -> Result<f64, $crate::Error> {
                let $this = self;
                $base.heading(engagement)
            }

            fn heading_and_line_of_sight(
                &self,
                engagement: &$crate::Engagement,
            ) -> Result<(f64, Option<f64>), $crate::Error> {
                let $this = self;
                $base.heading_and_line_of_sight(engagement)
            }

            fn reads_context(&self) -> bool {
                true
            }

            $(#[$context_doc])*
            fn heading_in_context(
                &self,
                engagement: &$crate::Engagement,
                context: &$crate::law::Context<'_>,
            ) -> Result<(f64, Option<f64>), $crate::Error> {
                let ($law_in, $engagement, $context) = (self, engagement, context);
                $in_context
            }
        }
    };
}

pub(crate) use reads_context_law;

/// Pure pursuit: head at the evader's current position, `theta = beta`.
///
/// Needs no speed. Coincident positions return the evader's heading (wrapped):
/// sitting on the evader, matching its direction is the only sensible command.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PurePursuit;

impl GuideLaw for PurePursuit {
    /// # Errors
    /// [`Engagement::check`]'s errors; [`Error::Overflow`] when `E - P` overflows.
    fn heading(&self, e: &Engagement) -> Result<f64, Error> {
        self.heading_and_line_of_sight(e)
            .map(|(heading, _)| heading)
    }

    /// # Errors
    /// As [`PurePursuit::heading`](GuideLaw::heading).
    fn heading_and_line_of_sight(&self, e: &Engagement) -> Result<(f64, Option<f64>), Error> {
        e.check()?;
        Ok(match e.bearing()? {
            Some(sight) => (sight.beta, Some(sight.raw_beta)),
            None => (wrap_angle(e.evader_heading), None),
        })
    }
}

/// A constant absolute heading, whatever the engagement: the neutral law for a
/// learner that commands the absolute heading itself (`Fixed::zero()` plus the
/// actor's output is the actor's output).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed {
    angle: f64,
}

impl Fixed {
    /// A law that always commands `heading` (stored wrapped to `(-pi, pi]`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] (`"heading"`) for NaN or an infinity.
    pub fn new(heading: f64) -> Result<Self, Error> {
        if !heading.is_finite() {
            return Err(Error::NonFinite {
                field: "heading",
                value: heading,
            });
        }
        Ok(Self {
            angle: wrap_angle(heading),
        })
    }

    /// The law that always commands heading 0.
    #[must_use]
    pub const fn zero() -> Self {
        Self { angle: 0.0 }
    }

    /// The commanded heading.
    #[must_use]
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

impl Default for Fixed {
    fn default() -> Self {
        Self::zero()
    }
}

impl GuideLaw for Fixed {
    /// # Errors
    /// [`Engagement::check`]'s errors (the engagement is checked for uniformity with
    /// the other laws even though the heading does not depend on it).
    fn heading(&self, e: &Engagement) -> Result<f64, Error> {
        e.check()?;
        Ok(self.angle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use std::f64::consts::PI;

    fn engagement() -> Engagement {
        Engagement {
            pursuer: Point2::new(1.0, 1.0),
            pursuer_heading: 0.5,
            evader: Point2::new(1.0, -4.0),
            evader_heading: 2.0,
            pursuer_speed: 45.0,
            evader_speed: 50.0,
            dt: 0.1,
        }
    }

    #[test]
    fn pure_pursuit_points_at_the_evader() {
        assert!((PurePursuit.heading(&engagement()).unwrap() + PI / 2.0).abs() < 1e-15);
        let mut e = engagement();
        e.evader = e.pursuer;
        e.evader_heading = 7.0;
        assert!((PurePursuit.heading(&e).unwrap() - wrap_angle(7.0)).abs() < 1e-15);
        e.pursuer_speed = 0.0;
        assert!(PurePursuit.heading(&e).is_ok());
    }

    #[test]
    fn fixed_law() {
        assert_eq!(Fixed::zero().heading(&engagement()), Ok(0.0));
        let f = Fixed::new(3.0 * PI).unwrap();
        assert!((f.angle() - PI).abs() < 1e-12);
        assert!(matches!(
            Fixed::new(f64::NAN),
            Err(Error::NonFinite {
                field: "heading",
                ..
            })
        ));
        let mut e = engagement();
        e.dt = f64::NAN;
        assert!(matches!(
            Fixed::zero().heading(&e),
            Err(Error::NonFinite { field: "dt", .. })
        ));
    }

    #[test]
    fn closure_output_is_wrapped_and_nan_rejected() {
        let spin = |_: &Engagement| -> Result<f64, Error> { Ok(3.0 * PI / 2.0) };
        assert!((spin.heading(&engagement()).unwrap() + PI / 2.0).abs() < 1e-12);
        let broken = |_: &Engagement| -> Result<f64, Error> { Ok(f64::NAN) };
        assert!(matches!(
            broken.heading(&engagement()),
            Err(Error::NonFinite {
                field: "closure heading",
                ..
            })
        ));
    }

    #[test]
    fn boxed_laws_dispatch() {
        let laws: Vec<Box<dyn GuideLaw>> = vec![Box::new(PurePursuit), Box::new(Fixed::zero())];
        let e = engagement();
        assert!((laws[0].heading(&e).unwrap() + PI / 2.0).abs() < 1e-15);
        assert_eq!(laws[1].heading(&e), Ok(0.0));
    }
}
