//! A team policy file: the method, the learning configuration and every pursuer's
//! learned FACL policy, as versioned JSON written atomically; and the evader's
//! policy of the two-sided game, marked with its side.

use crate::Error;
use crate::agent::SkFacl;
use crate::config::{Agent, EvaderAgent, EvaderLearningConfig, LearningConfig, Method};
use crate::evader::EvaderFeatures;
use crate::guide::Guide;
use crate::learners::AnyLearner;
use skfacl_facl::{Facl, PolicyFile};
use skfacl_fuzzy::RuleGrid;
use std::path::Path;

/// The `format` tag of a team policy file.
pub const TEAM_POLICY_FORMAT: &str = "skfacl-team-policy";
/// The version this crate writes and reads.
pub const TEAM_POLICY_VERSION: u32 = 1;

/// What `skfacl train --save` writes and `--policy` reads.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TeamPolicy {
    /// Always [`TEAM_POLICY_FORMAT`].
    pub format: String,
    /// [`TEAM_POLICY_VERSION`].
    pub version: u32,
    /// The method the policy was trained for.
    pub method: Method,
    /// The guide law the learners correct.
    pub guide: Guide,
    /// The learning configuration.
    pub config: LearningConfig,
    /// One FACL policy per pursuer, in scenario order.
    pub pursuers: Vec<PolicyFile>,
}

/// The side of the two-sided game a policy plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// The pursuers (a [`TeamPolicy`]).
    Pursuers,
    /// The evader (an [`EvaderPolicy`]).
    Evader,
}

impl Side {
    /// `pursuers` or `evader`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Pursuers => "pursuers",
            Side::Evader => "evader",
        }
    }

    /// `the pursuers'` or `the evader's`, for messages.
    pub fn possessive(self) -> &'static str {
        match self {
            Side::Pursuers => "the pursuers'",
            Side::Evader => "the evader's",
        }
    }

    /// The other side.
    #[must_use]
    pub fn other(self) -> Self {
        match self {
            Side::Pursuers => Side::Evader,
            Side::Evader => Side::Pursuers,
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a team policy could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PolicyError {
    /// Reading or writing the file failed.
    #[error("policy file `{}`", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid JSON of the right shape.
    #[error("policy file `{}` is not a valid team policy", path.display())]
    Json {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        #[source]
        source: serde_json::Error,
    },
    /// Wrong format tag or version.
    #[error("policy file `{}`: format `{format}` version {version}, expected `{TEAM_POLICY_FORMAT}` version {TEAM_POLICY_VERSION}", path.display())]
    Version {
        /// The file.
        path: std::path::PathBuf,
        /// Tag found.
        format: String,
        /// Version found.
        version: u32,
    },
    /// A pursuer's policy does not fit the paper's grid or is invalid.
    #[error("policy file `{}`, pursuer {pursuer}", path.display())]
    Pursuer {
        /// The file.
        path: std::path::PathBuf,
        /// Which pursuer.
        pursuer: usize,
        /// The cause.
        #[source]
        source: Box<skfacl_facl::Error>,
    },
    /// The policy's team size does not match the scenario.
    #[error("policy has {found} pursuers, the scenario has {expected}")]
    PursuerCount {
        /// In the file.
        found: usize,
        /// In the scenario.
        expected: usize,
    },
    /// The file is a policy of the other side (a pursuers' policy where an evader's
    /// is needed, or the reverse).
    #[error(
        "policy file `{}` is {} policy, not {}: train one with \
         `skfacl train --side {expected} --save`",
        path.display(), found.possessive(), expected.possessive()
    )]
    WrongSide {
        /// The file.
        path: std::path::PathBuf,
        /// The side it plays.
        found: Side,
        /// The side that was asked for.
        expected: Side,
    },
    /// The method has no learner to save.
    #[error("method `{method}` learns nothing: there is no policy to save")]
    NothingToSave {
        /// The method's name.
        method: &'static str,
    },
    /// A mixture policy file that is not valid: no members, weights that do not
    /// sum to 1, or a member (by index) that is missing, of the wrong side, another
    /// mixture or not a valid policy.
    #[error("mixture file `{}`{}: {reason}", path.display(),
            member.map_or_else(String::new, |m| format!(", member {m}")))]
    Mixture {
        /// The mixture file.
        path: std::path::PathBuf,
        /// The member at fault (index in `members`), if one is.
        member: Option<usize>,
        /// What is wrong, for a user.
        reason: String,
    },
    /// Building the agent failed.
    #[error(transparent)]
    Agent(#[from] Error),
}

impl TeamPolicy {
    /// The policy of a trained agent.
    ///
    /// # Errors
    /// [`PolicyError::NothingToSave`] for knowledge control.
    pub fn of(agent: &Agent, method: Method, config: LearningConfig) -> Result<Self, PolicyError> {
        let pursuers = learner_files(agent, method)?;
        Ok(Self {
            format: TEAM_POLICY_FORMAT.to_owned(),
            version: TEAM_POLICY_VERSION,
            method,
            guide: *agent.guide(),
            config,
            pursuers,
        })
    }

    /// Writes the policy as JSON, atomically and durably through `skfacl-io`
    /// (temporary file, fsync, rename, fsync of the folder; mode `0o644`).
    ///
    /// # Errors
    /// [`PolicyError::Io`].
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), PolicyError> {
        save_json(self, path.as_ref())
    }

    /// Reads and checks a policy file.
    ///
    /// # Errors
    /// [`PolicyError::Io`], [`PolicyError::Json`] or [`PolicyError::Version`];
    /// [`PolicyError::WrongSide`] for an evader's policy.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PolicyError> {
        load_json(path.as_ref(), Side::Pursuers)
    }

    /// Builds the agent this policy describes, for `pursuers` pursuers, with the
    /// learned consequents loaded.
    ///
    /// # Errors
    /// [`PolicyError::PursuerCount`], or an invalid pursuer policy.
    pub fn into_agent(self, pursuers: usize, seed: u64, path: &Path) -> Result<Agent, PolicyError> {
        if self.pursuers.len() != pursuers {
            return Err(PolicyError::PursuerCount {
                found: self.pursuers.len(),
                expected: pursuers,
            });
        }
        let mut agent = self.config.build(self.method, self.guide, pursuers, seed)?;
        load_learners(&mut agent, self.pursuers, &Facl::paper_grid(), path)?;
        Ok(agent)
    }
}

/// What `skfacl train --side evader --save` writes and `--evader-policy` reads: the
/// evader's method, guide, learning configuration and learned FACL policy, marked
/// `"side": "evader"` so that neither side's file is mistaken for the other's.
///
/// It shares the team policies' format tag and version
/// ([`TEAM_POLICY_FORMAT`], [`TEAM_POLICY_VERSION`]); a pursuers' file has no side.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaderPolicy {
    /// Always [`TEAM_POLICY_FORMAT`].
    pub format: String,
    /// [`TEAM_POLICY_VERSION`].
    pub version: u32,
    /// Always [`Side::Evader`].
    pub side: Side,
    /// The method the policy was trained for.
    pub method: Method,
    /// The guide law the learner corrects (goal seeking:
    /// [`Guide::PurePursuit`] on the evader's engagement).
    pub guide: Guide,
    /// The evader's learning configuration.
    pub config: EvaderLearningConfig,
    /// The evader's FACL policy (on [`EvaderFeatures::grid`]).
    pub evader: PolicyFile,
}

impl EvaderPolicy {
    /// The policy of a trained evader agent.
    ///
    /// # Errors
    /// [`PolicyError::NothingToSave`] for knowledge control.
    pub fn of(
        agent: &EvaderAgent,
        method: Method,
        config: EvaderLearningConfig,
    ) -> Result<Self, PolicyError> {
        let mut files = learner_files(agent, method)?;
        let evader = files.pop().ok_or(PolicyError::PursuerCount {
            found: 0,
            expected: 1,
        })?;
        Ok(Self {
            format: TEAM_POLICY_FORMAT.to_owned(),
            version: TEAM_POLICY_VERSION,
            side: Side::Evader,
            method,
            guide: *agent.guide(),
            config,
            evader,
        })
    }

    /// Writes the policy as JSON, atomically and durably (as [`TeamPolicy::save`]).
    ///
    /// # Errors
    /// [`PolicyError::Io`].
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), PolicyError> {
        save_json(self, path.as_ref())
    }

    /// Reads and checks an evader policy file.
    ///
    /// # Errors
    /// [`PolicyError::Io`], [`PolicyError::Json`] or [`PolicyError::Version`];
    /// [`PolicyError::WrongSide`] for a pursuers' policy.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PolicyError> {
        load_json(path.as_ref(), Side::Evader)
    }

    /// Builds the evader agent this policy describes, controlling agent `evader`
    /// of the game (the number of pursuers), with the learned consequents loaded.
    ///
    /// # Errors
    /// An invalid policy (named as pursuer 0 of the file).
    pub fn into_agent(
        self,
        evader: usize,
        seed: u64,
        path: &Path,
    ) -> Result<EvaderAgent, PolicyError> {
        let mut agent = self
            .config
            .build(self.method, self.guide, 1, seed)?
            .with_first_agent(evader);
        load_learners(&mut agent, vec![self.evader], &EvaderFeatures::grid(), path)?;
        Ok(agent)
    }
}

/// A side's policy file, as the loaders of policy and mixture files read it
/// ([`load_pursuers`](crate::load_pursuers), [`load_evader`](crate::load_evader)).
pub(crate) trait SidePolicy: Sized {
    /// The agent the policy builds.
    type Agent;
    /// The side whose files these are.
    const SIDE: Side;
    /// Reads and checks a policy file of this side.
    fn load_file(path: &Path) -> Result<Self, PolicyError>;
    /// The method and the guide law the policy was trained with.
    fn trained_with(&self) -> (Method, Guide);
    /// Builds the agent with the learned consequents: `agent` is the number of
    /// pursuers (pursuers' policy) or the evader's agent index (evader's policy).
    fn build(self, agent: usize, seed: u64, path: &Path) -> Result<Self::Agent, PolicyError>;
}

impl SidePolicy for TeamPolicy {
    type Agent = Agent;
    const SIDE: Side = Side::Pursuers;

    fn load_file(path: &Path) -> Result<Self, PolicyError> {
        Self::load(path)
    }

    fn trained_with(&self) -> (Method, Guide) {
        (self.method, self.guide)
    }

    fn build(self, pursuers: usize, seed: u64, path: &Path) -> Result<Agent, PolicyError> {
        self.into_agent(pursuers, seed, path)
    }
}

impl SidePolicy for EvaderPolicy {
    type Agent = EvaderAgent;
    const SIDE: Side = Side::Evader;

    fn load_file(path: &Path) -> Result<Self, PolicyError> {
        Self::load(path)
    }

    fn trained_with(&self) -> (Method, Guide) {
        (self.method, self.guide)
    }

    fn build(self, evader: usize, seed: u64, path: &Path) -> Result<EvaderAgent, PolicyError> {
        self.into_agent(evader, seed, path)
    }
}

/// Every learner's FACL policy, with the one-step hyperparameters (the traces are in
/// the configuration).
fn learner_files<F, R>(
    agent: &SkFacl<Guide, AnyLearner, F, R>,
    method: Method,
) -> Result<Vec<PolicyFile>, PolicyError> {
    (0..agent.num_agents())
        .map(|i| {
            agent
                .learner(i)
                .and_then(AnyLearner::as_facl)
                .map(|facl| {
                    // Each learner's file keeps the one-step hyperparameters it has
                    // always had.
                    let mut file = PolicyFile::of(facl);
                    file.params = file.params.without_traces();
                    file
                })
                .ok_or(PolicyError::NothingToSave {
                    method: method.name(),
                })
        })
        .collect()
}

/// Loads learner `i`'s consequents from `files[i]`, on `grid`, keeping the
/// configuration's hyperparameters (traces included).
fn load_learners<F, R>(
    agent: &mut SkFacl<Guide, AnyLearner, F, R>,
    files: Vec<PolicyFile>,
    grid: &RuleGrid,
    path: &Path,
) -> Result<(), PolicyError> {
    for (i, file) in files.into_iter().enumerate() {
        let wrap = |source| PolicyError::Pursuer {
            path: path.to_owned(),
            pursuer: i,
            source: Box::new(source),
        };
        file.check_grid(grid, path).map_err(wrap)?;
        let mut facl = file.into_facl(None).map_err(wrap)?;
        if let Some(slot) = agent.learner_mut(i) {
            *slot = match slot {
                AnyLearner::FaclLambda(l) => {
                    facl.set_params(*l.params());
                    AnyLearner::FaclLambda(facl)
                }
                _ => AnyLearner::Facl(facl),
            };
        }
    }
    Ok(())
}

fn save_json<T: serde::Serialize>(policy: &T, path: &Path) -> Result<(), PolicyError> {
    let io = |source| PolicyError::Io {
        path: path.to_owned(),
        source,
    };
    let mut text = serde_json::to_string_pretty(policy).map_err(|source| PolicyError::Json {
        path: path.to_owned(),
        source,
    })?;
    text.push('\n');
    skfacl_io::write_atomic(path, text.as_bytes()).map_err(io)
}

/// Reads a team or evader policy: format and version first (a newer file gives a
/// version error, not a shape error), then the side, then the whole file.
fn load_json<T: serde::de::DeserializeOwned>(path: &Path, side: Side) -> Result<T, PolicyError> {
    let text = std::fs::read_to_string(path).map_err(|source| PolicyError::Io {
        path: path.to_owned(),
        source,
    })?;
    #[derive(serde::Deserialize)]
    struct Header {
        format: String,
        version: u32,
        #[serde(default)]
        side: Option<serde_json::Value>,
    }
    let json = |source| PolicyError::Json {
        path: path.to_owned(),
        source,
    };
    let header: Header = serde_json::from_str(&text).map_err(json)?;
    if header.format != TEAM_POLICY_FORMAT || header.version != TEAM_POLICY_VERSION {
        return Err(PolicyError::Version {
            path: path.to_owned(),
            format: header.format,
            version: header.version,
        });
    }
    // A file without a side is a pursuers' policy (as every file before the evader's
    // existed); a side that is not a known name is left to the shape check.
    let found = match &header.side {
        None => Some(Side::Pursuers),
        Some(value) => serde_json::from_value::<Side>(value.clone()).ok(),
    };
    if let Some(found) = found
        && found != side
    {
        return Err(PolicyError::WrongSide {
            path: path.to_owned(),
            found,
            expected: side,
        });
    }
    serde_json::from_str(&text).map_err(json)
}
