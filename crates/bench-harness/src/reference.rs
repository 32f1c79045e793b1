//! The paper's numbers that the reproduction compares with (section 5), in one
//! table: [`PAPER_VALUES`].
//!
//! Each entry says what was measured ([`Measured`]), the value, the range where
//! the paper gives one, and where the paper reports it (section and figure).
//! [`compare`](crate::reproduce::compare) puts our runs beside every entry; an
//! entry without runs to compare with is an error, not a missing row.
//!
//! ```
//! use skfacl_bench_harness::reference::{Measured, PAPER_VALUES, PaperMethod};
//!
//! let sk_facl_p0 = PAPER_VALUES
//!     .iter()
//!     .find(|v| v.measured == Measured::Case2Trained { method: PaperMethod::SkFacl, pursuer: 0 })
//!     .unwrap();
//! assert_eq!((sk_facl_p0.value, sk_facl_p0.section), (23.0, "5.2"));
//! ```

/// A method as the paper reports it. Its pure FACL has one number; the
/// reproduction compares both of its bases ([`PaperMethod::ours`]) with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperMethod {
    /// SK-FACL.
    SkFacl,
    /// Pure FACL (the paper does not say over which base).
    Facl,
}

impl PaperMethod {
    /// The reproduction's methods compared with this one.
    pub fn ours(self) -> &'static [sk_facl::Method] {
        use sk_facl::{FaclBase, Method};
        match self {
            PaperMethod::SkFacl => &[Method::SkFacl],
            PaperMethod::Facl => &[
                Method::Facl(FaclBase::LineOfSight),
                Method::Facl(FaclBase::Absolute),
            ],
        }
    }
}

/// What a reference value measures: always a minimum distance between a pursuer
/// and the evader.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measured {
    /// Case 1, knowledge control from the nominal start, without the speed error
    /// or with Delta v = 30 %.
    Case1Kc {
        /// Delta v = 30 % (otherwise none).
        speed_error: bool,
        /// The pursuer.
        pursuer: usize,
    },
    /// Case 2 (Delta v = 30 %), after 50,000 training episodes.
    Case2Trained {
        /// The method.
        method: PaperMethod,
        /// The pursuer.
        pursuer: usize,
    },
    /// Fig. 17, knowledge control, mean over perturbed starts.
    Fig17Kc {
        /// Delta v = 30 % (otherwise 0).
        speed_error: bool,
        /// The pursuer.
        pursuer: usize,
    },
    /// Fig. 17, SK-FACL at Delta v = 30 %, mean over perturbed starts.
    Fig17SkFacl {
        /// The pursuer.
        pursuer: usize,
    },
}

/// One number of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperValue {
    /// What it measures.
    pub measured: Measured,
    /// The value.
    pub value: f64,
    /// The range the paper gives for it, if any.
    pub range: Option<(f64, f64)>,
    /// The paper's section.
    pub section: &'static str,
    /// Where in that section: the figure (and `text` where the number is in the
    /// text, not the figure).
    pub source: &'static str,
}

const fn case1(speed_error: bool, pursuer: usize, value: f64, source: &'static str) -> PaperValue {
    PaperValue {
        measured: Measured::Case1Kc {
            speed_error,
            pursuer,
        },
        value,
        range: None,
        section: "5.1",
        source,
    }
}

const fn case2(method: PaperMethod, pursuer: usize, value: f64) -> PaperValue {
    PaperValue {
        measured: Measured::Case2Trained { method, pursuer },
        value,
        range: None,
        section: "5.2",
        source: "Fig. 15 / text",
    }
}

const fn fig17(measured: Measured, value: f64, range: (f64, f64)) -> PaperValue {
    PaperValue {
        measured,
        value,
        range: Some(range),
        section: "5.3",
        source: "Fig. 17",
    }
}

/// Every number of section 5 that the reproduction compares with, in the order
/// of the summary's table (Case 2 and Fig. 17's SK-FACL entries are compared once
/// per learning configuration).
pub const PAPER_VALUES: [PaperValue; 11] = [
    // §5.1, Figs. 9d and 10d: "the minimum distances ... were 12.4 and 23.0" and
    // "155.6 and 112.7".
    case1(false, 0, 12.4, "Fig. 9d"),
    case1(false, 1, 23.0, "Fig. 9d"),
    case1(true, 0, 155.6, "Fig. 10d"),
    case1(true, 1, 112.7, "Fig. 10d"),
    // §5.2, Fig. 15: SK-FACL "approximately 23.0 ... 34.5", FACL "about 285.1 ...
    // 123.3" after 50,000 training times.
    case2(PaperMethod::SkFacl, 0, 23.0),
    case2(PaperMethod::Facl, 0, 285.1),
    case2(PaperMethod::SkFacl, 1, 34.5),
    case2(PaperMethod::Facl, 1, 123.3),
    // §5.3, Fig. 17 (P1): knowledge control "averaged at 34.0 and floated within
    // [34.0~74.4]" at Delta v = 0, "220.6 ... [220.6~256.0]" at 30 %; SK-FACL
    // "31.8 ... [1.1~63.7]".
    fig17(
        Measured::Fig17Kc {
            speed_error: false,
            pursuer: 1,
        },
        34.0,
        (34.0, 74.4),
    ),
    fig17(
        Measured::Fig17Kc {
            speed_error: true,
            pursuer: 1,
        },
        220.6,
        (220.6, 256.0),
    ),
    fig17(Measured::Fig17SkFacl { pursuer: 1 }, 31.8, (1.1, 63.7)),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_sits_in_its_range_and_names_its_section() {
        for v in PAPER_VALUES {
            if let Some((lo, hi)) = v.range {
                assert!(lo <= v.value && v.value <= hi, "{v:?}");
            }
            assert!(["5.1", "5.2", "5.3"].contains(&v.section), "{v:?}");
            assert!(v.source.starts_with("Fig. "), "{v:?}");
        }
        // Each measured quantity appears once.
        for (i, a) in PAPER_VALUES.iter().enumerate() {
            for b in &PAPER_VALUES[i + 1..] {
                assert_ne!(a.measured, b.measured);
            }
        }
    }
}
