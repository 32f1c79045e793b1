//! The paper's rule grid, policy files and the readable rule table.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};
use skfacl_fuzzy::{Partition, RuleGrid, RuleGridSpec};

use crate::{Error, Facl, FaclValidParams, Update};

/// The `format` tag of a policy file.
pub const POLICY_FORMAT: &str = "skfacl-facl-policy";

/// The policy-file version this crate writes and reads.
pub const POLICY_VERSION: u32 = 1;

/// A learned policy as stored on disk (JSON): format tag, version, the grid layout,
/// both consequent vectors and the hyperparameters.
///
/// ```json
/// { "format": "skfacl-facl-policy", "version": 1,
///   "grid": { "inputs": [ { "name": "distance", "peaks": [-10.0, 0.0, 10.0],
///                           "labels": ["negative far", "close", "positive far"] }, ... ] },
///   "actor": [ ... 27 numbers ... ], "critic": [ ... ], "params": { ... } }
/// ```
///
/// Use [`Facl::save`] and [`Facl::load`] for the common case; this type is for tools
/// that inspect files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyFile {
    /// Always [`POLICY_FORMAT`].
    pub format: String,
    /// [`POLICY_VERSION`] when written by this crate.
    pub version: u32,
    /// The rule grid the consequents belong to (validated when read).
    pub grid: RuleGridSpec,
    /// Actor consequents `w_l`, in the grid's rule order.
    pub actor: Vec<f64>,
    /// Critic consequents `theta_l`, in the grid's rule order.
    pub critic: Vec<f64>,
    /// Hyperparameters the policy was trained with (validated when read). Without
    /// traces they are written exactly as before traces existed (see
    /// [`FaclParams`](crate::FaclParams)).
    pub params: FaclValidParams,
}

/// [`Error::Io`] for `path`, to give to `map_err`.
fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_owned(),
        source,
    }
}

/// [`Error::Json`] for `path`, to give to `map_err`.
fn json_error(path: &Path) -> impl FnOnce(serde_json::Error) -> Error + '_ {
    move |source| Error::Json {
        path: path.to_owned(),
        source,
    }
}

/// Only the tag and version, read first so a newer file gives a version error rather
/// than a shape error.
#[derive(Deserialize)]
struct Header {
    format: String,
    version: u32,
}

impl PolicyFile {
    /// The policy of a learner: its grid, consequents and hyperparameters (the
    /// traces themselves are episode state and not stored).
    pub fn of<U: Update>(facl: &Facl<RuleGrid, U>) -> Self {
        Self {
            format: POLICY_FORMAT.to_owned(),
            version: POLICY_VERSION,
            grid: RuleGridSpec::from(facl.fis().clone()),
            actor: facl.actor().to_vec(),
            critic: facl.critic().to_vec(),
            params: *facl.params(),
        }
    }

    /// Reads and checks a policy file: JSON shape, format tag, version, grid and
    /// parameter validity.
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::PolicyFormat`], [`Error::PolicyVersion`] or
    /// [`Error::Json`] (which also covers an invalid grid or invalid parameters).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(io_error(path))?;
        let header: Header = serde_json::from_str(&text).map_err(json_error(path))?;
        if header.format != POLICY_FORMAT {
            return Err(Error::PolicyFormat {
                path: path.to_owned(),
                found: header.format,
                expected: POLICY_FORMAT,
            });
        }
        if header.version != POLICY_VERSION {
            return Err(Error::PolicyVersion {
                path: path.to_owned(),
                found: header.version,
                supported: POLICY_VERSION,
            });
        }
        serde_json::from_str(&text).map_err(json_error(path))
    }

    /// Writes the file atomically and durably through `skfacl-io`: a temporary file
    /// in the same folder, fsynced, renamed over `path`, then the folder fsynced
    /// (Unix); mode `0o644`. A reader never sees a half-written policy.
    ///
    /// # Errors
    /// [`Error::Io`] or [`Error::Json`].
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let mut text = serde_json::to_string_pretty(self).map_err(json_error(path))?;
        text.push('\n');
        skfacl_io::write_atomic(path, text.as_bytes()).map_err(io_error(path))
    }

    /// Checks that the stored grid is `expected`: same inputs, names, peaks (bit for
    /// bit) and labels.
    ///
    /// # Errors
    /// [`Error::GridMismatch`] naming the first difference (`path` is only used in
    /// the message).
    pub fn check_grid(&self, expected: &RuleGrid, path: &Path) -> Result<(), Error> {
        let mismatch = |field: String, expected: String, found: String| Error::GridMismatch {
            path: path.to_owned(),
            field,
            expected,
            found,
        };
        let (want, have) = (expected.inputs(), &self.grid.inputs);
        if want.len() != have.len() {
            return Err(mismatch(
                "inputs.len()".to_owned(),
                want.len().to_string(),
                have.len().to_string(),
            ));
        }
        for (k, (w, h)) in want.iter().zip(have).enumerate() {
            let same_peaks = w.len() == h.len()
                && w.peaks()
                    .iter()
                    .zip(h.peaks())
                    .all(|(a, b)| a.to_bits() == b.to_bits());
            if !same_peaks {
                return Err(mismatch(
                    format!("inputs[{k}].peaks"),
                    format!("{:?}", w.peaks()),
                    format!("{:?}", h.peaks()),
                ));
            }
            if w.name() != h.name() {
                return Err(mismatch(
                    format!("inputs[{k}].name"),
                    format!("{:?}", w.name()),
                    format!("{:?}", h.name()),
                ));
            }
            if w.labels() != h.labels() {
                return Err(mismatch(
                    format!("inputs[{k}].labels"),
                    format!("{:?}", w.labels()),
                    format!("{:?}", h.labels()),
                ));
            }
        }
        Ok(())
    }

    /// Builds the learner (with zero traces). `params` overrides the stored
    /// hyperparameters (e.g. a new `sigma` to go on training, `sigma = 0` to
    /// evaluate, or traces); `None` keeps them.
    ///
    /// Evenly spaced peaks are recognised as a uniform partition by `skfacl-fuzzy`, so
    /// a loaded grid equals (and fuzzifies bit-identically to) the grid that was saved.
    ///
    /// # Errors
    /// [`Error::Fuzzy`] for an invalid grid, [`Error::ConsequentLength`] or
    /// [`Error::NonFiniteConsequent`] for bad consequents.
    pub fn into_facl(self, params: Option<FaclValidParams>) -> Result<Facl<RuleGrid>, Error> {
        let grid = RuleGrid::try_from(self.grid)?;
        Facl::with_consequents(
            grid,
            params.unwrap_or(self.params),
            &self.actor,
            &self.critic,
        )
    }
}

impl Facl<RuleGrid> {
    /// The paper's FIS (section 4.2): `s1` (distance) in `[-10, 10]`, `s2` (heading
    /// angle difference) and `s3` (its derivative) in `[-1, 1]`, three uniform
    /// triangular sets each: 27 rules, at most 8 firing at once.
    ///
    /// The distance labels are the paper's (Fig. 3: "negative far", "close",
    /// "positive far"); the paper names no labels for `s2`, `s3`, which get
    /// "negative", "zero", "positive".
    pub fn paper_grid() -> RuleGrid {
        let partition = |lo: f64, hi: f64, name: &str, labels: [&str; 3]| {
            Partition::uniform(lo, hi, 3)
                .and_then(|p| p.with_labels(labels))
                .map(|p| p.named(name))
        };
        let grid = partition(
            -10.0,
            10.0,
            "distance",
            ["negative far", "close", "positive far"],
        )
        .and_then(|distance| {
            Ok(vec![
                distance,
                partition(-1.0, 1.0, "angle", ["negative", "zero", "positive"])?,
                partition(-1.0, 1.0, "angle rate", ["negative", "zero", "positive"])?,
            ])
        })
        .and_then(RuleGrid::new);
        // Constant, valid arguments (checked by a unit test): this cannot fail.
        grid.expect("the paper's grid is valid")
    }

    /// A learner on [`Facl::paper_grid`] with the paper's hyperparameters and zero
    /// consequents.
    pub fn paper() -> Self {
        Self::new(Self::paper_grid(), FaclValidParams::default())
    }

    /// Loads a policy saved by [`Facl::save`]. `params` overrides the stored
    /// hyperparameters; `None` keeps them. The grid is whatever the file holds; use
    /// [`Facl::load_expecting`] to insist on a given grid.
    ///
    /// # Errors
    /// As [`PolicyFile::read`] and [`PolicyFile::into_facl`].
    pub fn load(path: impl AsRef<Path>, params: Option<FaclValidParams>) -> Result<Self, Error> {
        PolicyFile::read(path)?.into_facl(params)
    }

    /// As [`Facl::load`], but the file's grid must be `expected`
    /// ([`PolicyFile::check_grid`]); the learner then uses `expected` itself.
    ///
    /// # Errors
    /// As [`Facl::load`], plus [`Error::GridMismatch`].
    pub fn load_expecting(
        path: impl AsRef<Path>,
        expected: &RuleGrid,
        params: Option<FaclValidParams>,
    ) -> Result<Self, Error> {
        let path = path.as_ref();
        let file = PolicyFile::read(path)?;
        file.check_grid(expected, path)?;
        Facl::with_consequents(
            expected.clone(),
            params.unwrap_or(file.params),
            &file.actor,
            &file.critic,
        )
    }
}

impl<U: Update> Facl<RuleGrid, U> {
    /// Saves the policy (grid, actor, critic, params) as versioned JSON, atomically.
    ///
    /// # Errors
    /// [`Error::Io`] or [`Error::Json`].
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        PolicyFile::of(self).write(path)
    }

    /// The actor as a rule table, one line per rule:
    /// `rule  7: IF distance is negative far AND angle is positive AND angle rate is
    /// zero THEN 0.012000 rad` (labels from the grid, consequent in radians). This is
    /// the interpretability the paper claims for the FIS (section 2.2).
    pub fn rule_table(&self) -> String {
        let width = self.num_rules().saturating_sub(1).to_string().len();
        let mut table = String::new();
        for (rule, &w) in self.actor().iter().enumerate() {
            let sentence = match self.fis().describe_rule(rule, w) {
                Ok(sentence) => sentence,
                Err(e) => format!("<{e}>"),
            };
            // Writing to a String cannot fail.
            let _ = writeln!(table, "rule {rule:>width$}: {sentence} rad");
        }
        table
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skfacl_fuzzy::FuzzyInference;

    #[test]
    fn paper_grid_has_27_rules_8_firing() {
        let grid = Facl::paper_grid();
        assert_eq!(grid.num_inputs(), 3);
        assert_eq!(grid.num_rules(), 27);
        assert_eq!(grid.max_fired(), 8);
        assert_eq!(grid.inputs()[0].peaks(), &[-10.0, 0.0, 10.0]);
        assert_eq!(grid.inputs()[1].peaks(), &[-1.0, 0.0, 1.0]);
        assert_eq!(grid.inputs()[2].peaks(), &[-1.0, 0.0, 1.0]);
        assert_eq!(grid.inputs()[0].labels()[1], "close");
        let mut firing = grid.new_firing();
        grid.fire(&[3.0, 0.4, -0.7], &mut firing).unwrap();
        assert_eq!(firing.len(), 8);
    }

    #[test]
    fn rule_table_has_one_labelled_line_per_rule() {
        let mut facl = Facl::paper();
        let actor: Vec<f64> = (0..27).map(|l| l as f64 * 0.01).collect();
        facl.set_actor(&actor).unwrap();
        let table = facl.rule_table();
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 27);
        // Rule 0: first set of every input; rule 26: last set of every input.
        assert_eq!(
            lines[0],
            "rule  0: IF distance is negative far AND angle is negative AND angle rate is \
             negative THEN 0.000000 rad"
        );
        assert!(lines[26].contains("distance is positive far AND angle is positive"));
        assert!(lines[26].ends_with("THEN 0.260000 rad"));
        // Rule 13 = (1, 1, 1): the centre rule.
        assert!(lines[13].contains("distance is close AND angle is zero AND angle rate is zero"));
    }
}
