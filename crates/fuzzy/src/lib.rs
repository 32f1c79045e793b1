//! # skfacl-fuzzy
//!
//! Triangular fuzzy partitions, sparse product rule grids and zero-order
//! Takagi–Sugeno–Kang (TSK) output: the fuzzy inference system (FIS) shared by the
//! actor and the critic of SK-FACL (paper section 2.2, eqs. 5–7 and 10).
//!
//! It depends on no other crate of the workspace; `skfacl-facl` builds its learner on
//! the [`FuzzyInference`] trait defined here.
//!
//! - [`Triangle`]: one triangular membership function, shoulders included.
//! - [`Partition`]: a Ruspini partition of one input into `n >= 2` labelled sets;
//!   outside its interval the nearest set has membership 1.
//! - [`RuleGrid`]: the product grid over `k` inputs. Firing is sparse: at most `2^k`
//!   rules fire, written into a reusable [`Firing`] buffer without allocation.
//!
//! ```
//! use skfacl_fuzzy::{FuzzyInference, Partition, RuleGrid};
//!
//! // The paper's FIS: s1 in [-10, 10], s2 and s3 in [-1, 1], three sets each.
//! let grid = RuleGrid::new(vec![
//!     Partition::uniform(-10.0, 10.0, 3)?
//!         .with_labels(["negative far", "close", "positive far"])?
//!         .named("distance"),
//!     Partition::uniform(-1.0, 1.0, 3)?.named("angle"),
//!     Partition::uniform(-1.0, 1.0, 3)?.named("rate"),
//! ])?;
//! let mut firing = grid.new_firing();
//! grid.fire(&[4.0, 0.5, -0.25], &mut firing)?;
//! assert_eq!(firing.len(), 8); // 2^3 of the 27 rules
//!
//! let actor = vec![0.1; grid.num_rules()];
//! let action = firing.output(&actor)?; // eq. 5: sum_l phi_l w_l
//! assert!((action - 0.1).abs() < 1e-12);
//! println!("{}", grid.describe_rule(13, actor[13])?);
//! # Ok::<(), skfacl_fuzzy::Error>(())
//! ```
//!
//! Feature `serde` makes partitions and grids (de)serialisable, validated on load.

mod error;
mod grid;
mod membership;
mod partition;

pub use error::{CustomError, Error};
pub use grid::{Firing, FuzzyInference, RuleGrid, RuleGridSpec};
pub use membership::Triangle;
pub use partition::{Partition, PartitionSpec, default_labels};
