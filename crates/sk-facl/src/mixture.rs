//! Mixed strategies of the two-sided game: a team that plays one of several
//! policies per episode, drawn from the episode's seed, and the mixture policy file
//! that lists them.

use crate::Error;
use crate::agent::Mode;
use crate::config::{Agent, EvaderAgent, Method};
use crate::guide::Guide;
use crate::policy::{EvaderPolicy, PolicyError, Side, SidePolicy, TeamPolicy};
use crate::teams::Team;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_pursuit_game::Step;
use std::path::{Path, PathBuf};

/// The `format` tag of a mixture policy file.
pub const MIXTURE_FORMAT: &str = "skfacl-mixture";
/// The version this crate writes and reads.
pub const MIXTURE_VERSION: u32 = 1;

/// How far the weights of a mixture may sum from 1.
const WEIGHT_TOLERANCE: f64 = 1e-9;

/// The ChaCha8 stream a mixture draws its member from (apart from the agents'
/// exploration streams, which are the agent indices).
const DRAW_STREAM: u64 = 0x6d69_7874; // "mixt"

/// A mixed strategy: several teams for the same agents, one of which plays each
/// episode, drawn with the given weights from the episode's environment seed (the
/// same seed always draws the same member). With one member it is that member.
///
/// The mixture is a [`Team`]: it forwards every call to the member drawn at
/// [`Team::begin_episode`], in any mode (a mixture in [`Mode::Train`] trains the
/// member drawn).
#[derive(Debug, Clone)]
pub struct Mixture<T> {
    members: Vec<T>,
    weights: Vec<f64>,
    /// Cumulative weights, the last one 1.
    cumulative: Vec<f64>,
    current: usize,
}

impl<T> Mixture<T> {
    /// A mixture of `members` with `weights` (finite, `>= 0`, summing to 1 within
    /// 1e-9). As a [`Team`], every member must control the same agents (the
    /// loaders, [`load_pursuers`] and [`load_evader`], build them so).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mixture.weights` for no members, a
    /// length mismatch, a bad weight or a sum other than 1.
    pub fn new(members: Vec<T>, weights: Vec<f64>) -> Result<Self, Error> {
        let invalid = |value: f64, reason: &'static str| Error::InvalidParameter {
            field: "mixture.weights",
            value,
            reason,
        };
        if members.is_empty() {
            return Err(invalid(0.0, "a mixture needs at least one member"));
        }
        if members.len() != weights.len() {
            return Err(invalid(weights.len() as f64, "needs one weight per member"));
        }
        if let Some(&w) = weights.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(invalid(w, "every weight must be finite and >= 0"));
        }
        let sum: f64 = weights.iter().sum();
        if (sum - 1.0).abs() > WEIGHT_TOLERANCE {
            return Err(invalid(sum, "the weights must sum to 1"));
        }
        let mut cumulative = Vec::with_capacity(weights.len());
        let mut total = 0.0;
        for w in &weights {
            total += w / sum;
            cumulative.push(total);
        }
        // The last member that plays (and any weightless ones after it) closes the
        // interval at 1, so that rounding never draws a member of weight 0.
        let last = weights.iter().rposition(|&w| w > 0.0).unwrap_or(0);
        for c in &mut cumulative[last..] {
            *c = 1.0;
        }
        Ok(Self {
            members,
            weights,
            cumulative,
            current: 0,
        })
    }

    /// Every member with the same weight.
    ///
    /// # Errors
    /// As [`Mixture::new`] (no members).
    pub fn uniform(members: Vec<T>) -> Result<Self, Error> {
        let n = members.len();
        Self::new(members, vec![1.0 / n.max(1) as f64; n])
    }

    /// One member, weight 1.
    pub fn single(member: T) -> Self {
        Self {
            members: vec![member],
            weights: vec![1.0],
            cumulative: vec![1.0],
            current: 0,
        }
    }

    /// The members.
    pub fn members(&self) -> &[T] {
        &self.members
    }

    /// The members, mutably.
    pub fn members_mut(&mut self) -> &mut [T] {
        &mut self.members
    }

    /// The weights, as given.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The member an episode with environment seed `env_seed` plays.
    pub fn draw(&self, env_seed: u64) -> usize {
        if self.members.len() == 1 {
            return 0;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(env_seed);
        rng.set_stream(DRAW_STREAM);
        let u: f64 = rng.random();
        self.cumulative
            .iter()
            .position(|&c| u < c)
            .unwrap_or(self.members.len() - 1)
    }

    /// The member playing the current episode.
    pub fn current(&self) -> usize {
        self.current
    }
}

impl<O: ?Sized, T: Team<O>> Team<O> for Mixture<T> {
    fn first_agent(&self) -> usize {
        self.members[self.current].first_agent()
    }

    fn num_agents(&self) -> usize {
        self.members[self.current].num_agents()
    }

    fn begin_episode(&mut self, obs: &O, env_seed: u64, mode: Mode) -> Result<(), Error> {
        self.current = self.draw(env_seed);
        self.members[self.current].begin_episode(obs, env_seed, mode)
    }

    fn actions(&self) -> &[f64] {
        self.members[self.current].actions()
    }

    fn after_step(&mut self, step: &Step<'_, O>, mode: Mode) -> Result<(), Error> {
        self.members[self.current].after_step(step, mode)
    }
}

/// One member of a [`MixturePolicy`] file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixtureMember {
    /// A policy file of the mixture's side (not another mixture), relative to the
    /// mixture file's folder unless absolute.
    pub policy: PathBuf,
    /// Its probability.
    pub weight: f64,
}

/// A mixture policy file: the members (policy files of one side) and their weights.
/// Wherever a policy file is read (`simulate`, `train --opponent`, `evaluate`), a
/// mixture file may stand; each episode plays one member, drawn from the episode's
/// seed.
///
/// ```json
/// {"format": "skfacl-mixture", "version": 1, "side": "evader",
///  "members": [{"policy": "evader-1.json", "weight": 0.5},
///              {"policy": "evader-2.json", "weight": 0.5}]}
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixturePolicy {
    /// Always [`MIXTURE_FORMAT`].
    pub format: String,
    /// [`MIXTURE_VERSION`].
    pub version: u32,
    /// The side every member plays.
    pub side: Side,
    /// The members, in order.
    pub members: Vec<MixtureMember>,
}

impl MixturePolicy {
    /// A mixture of `members` (paths as they will be written) of `side`.
    pub fn new(side: Side, members: Vec<MixtureMember>) -> Self {
        Self {
            format: MIXTURE_FORMAT.to_owned(),
            version: MIXTURE_VERSION,
            side,
            members,
        }
    }

    /// Writes the file atomically (pretty JSON).
    ///
    /// # Errors
    /// [`PolicyError::Io`] naming the file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), PolicyError> {
        let path = path.as_ref();
        let mut text = serde_json::to_string_pretty(self).map_err(|source| PolicyError::Json {
            path: path.to_owned(),
            source,
        })?;
        text.push('\n');
        skfacl_io::write_atomic(path, text.as_bytes()).map_err(|source| PolicyError::Io {
            path: path.to_owned(),
            source,
        })
    }
}

/// Whether a policy file's text is a mixture file.
pub fn is_mixture(text: &str) -> bool {
    #[derive(serde::Deserialize)]
    struct Header {
        format: String,
    }
    serde_json::from_str::<Header>(text).is_ok_and(|h| h.format == MIXTURE_FORMAT)
}

/// Reads `path` as a mixture of `side` (checking weights and side), or `None` when
/// it is not a mixture file.
fn read_mixture(path: &Path, side: Side) -> Result<Option<MixturePolicy>, PolicyError> {
    let text = std::fs::read_to_string(path).map_err(|source| PolicyError::Io {
        path: path.to_owned(),
        source,
    })?;
    if !is_mixture(&text) {
        return Ok(None);
    }
    let mixture: MixturePolicy =
        serde_json::from_str(&text).map_err(|source| PolicyError::Json {
            path: path.to_owned(),
            source,
        })?;
    if mixture.version != MIXTURE_VERSION {
        return Err(PolicyError::Version {
            path: path.to_owned(),
            format: mixture.format,
            version: mixture.version,
        });
    }
    if mixture.side != side {
        return Err(PolicyError::WrongSide {
            path: path.to_owned(),
            found: mixture.side,
            expected: side,
        });
    }
    let mixture_error = |member: Option<usize>, reason: String| PolicyError::Mixture {
        path: path.to_owned(),
        member,
        reason,
    };
    if mixture.members.is_empty() {
        return Err(mixture_error(None, "has no members".to_owned()));
    }
    for (i, m) in mixture.members.iter().enumerate() {
        if !(m.weight.is_finite() && m.weight >= 0.0) {
            return Err(mixture_error(
                Some(i),
                format!(
                    "(`{}`) has weight {}; weights are finite and >= 0",
                    m.policy.display(),
                    m.weight
                ),
            ));
        }
    }
    let sum: f64 = mixture.members.iter().map(|m| m.weight).sum();
    if (sum - 1.0).abs() > WEIGHT_TOLERANCE {
        return Err(mixture_error(
            None,
            format!("its weights sum to {sum}, not 1"),
        ));
    }
    Ok(Some(mixture))
}

/// A policy file or mixture file, loaded: the mixture (a single policy is a
/// mixture of one member) and the method and guide of its first member.
#[derive(Debug, Clone)]
pub struct LoadedPolicy<A> {
    /// The members and weights.
    pub mixture: Mixture<A>,
    /// The first member's method.
    pub method: Method,
    /// The first member's guide.
    pub guide: Guide,
}

/// Loads every member of a mixture with `load`, naming the member on failure.
fn load_members<A>(
    path: &Path,
    mixture: MixturePolicy,
    mut load: impl FnMut(&Path) -> Result<(A, Method, Guide), PolicyError>,
) -> Result<LoadedPolicy<A>, PolicyError> {
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut members = Vec::with_capacity(mixture.members.len());
    let mut weights = Vec::with_capacity(mixture.members.len());
    let mut first = None;
    for (i, m) in mixture.members.into_iter().enumerate() {
        let member_path = folder.join(&m.policy);
        let wrap = |source: PolicyError| PolicyError::Mixture {
            path: path.to_owned(),
            member: Some(i),
            reason: format!("(`{}`): {}", m.policy.display(), crate::Report(&source)),
        };
        let text = std::fs::read_to_string(&member_path).map_err(|source| {
            wrap(PolicyError::Io {
                path: member_path.clone(),
                source,
            })
        })?;
        if is_mixture(&text) {
            return Err(wrap(PolicyError::Mixture {
                path: member_path.clone(),
                member: None,
                reason: "is a mixture; members are single policies".to_owned(),
            }));
        }
        let (agent, method, guide) = load(&member_path).map_err(wrap)?;
        first.get_or_insert((method, guide));
        members.push(agent);
        weights.push(m.weight);
    }
    let (method, guide) = first.ok_or_else(|| PolicyError::Mixture {
        path: path.to_owned(),
        member: None,
        reason: "has no members".to_owned(),
    })?;
    Ok(LoadedPolicy {
        mixture: Mixture::new(members, weights)?,
        method,
        guide,
    })
}

fn single<A>((agent, method, guide): (A, Method, Guide)) -> LoadedPolicy<A> {
    LoadedPolicy {
        mixture: Mixture::single(agent),
        method,
        guide,
    }
}

/// Loads a policy file or mixture file of `P`'s side (a single policy is a mixture
/// of one member); `agent` as in [`SidePolicy::build`].
fn load_side<P: SidePolicy>(
    path: &Path,
    agent: usize,
    seed: u64,
) -> Result<LoadedPolicy<P::Agent>, PolicyError> {
    let load = |p: &Path| -> Result<(P::Agent, Method, Guide), PolicyError> {
        let policy = P::load_file(p)?;
        let (method, guide) = policy.trained_with();
        Ok((policy.build(agent, seed, p)?, method, guide))
    };
    match read_mixture(path, P::SIDE)? {
        Some(mixture) => load_members(path, mixture, load),
        None => load(path).map(single),
    }
}

/// Loads a pursuers' policy file or mixture file (a single policy is a mixture of
/// one member).
///
/// # Errors
/// The policy errors of the file or of a member (naming it), a mixture of the
/// evader's side, weights that do not sum to 1.
pub fn load_pursuers(
    path: &Path,
    pursuers: usize,
    seed: u64,
) -> Result<LoadedPolicy<Agent>, PolicyError> {
    load_side::<TeamPolicy>(path, pursuers, seed)
}

/// Loads an evader's policy file or mixture file (the evader is agent `evader`);
/// see [`load_pursuers`].
///
/// # Errors
/// As [`load_pursuers`].
pub fn load_evader(
    path: &Path,
    evader: usize,
    seed: u64,
) -> Result<LoadedPolicy<EvaderAgent>, PolicyError> {
    load_side::<EvaderPolicy>(path, evader, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_follow_the_weights_and_the_seed() {
        let m = Mixture::new(vec!['a', 'b', 'c'], vec![0.5, 0.25, 0.25]).unwrap();
        let mut counts = [0usize; 3];
        for seed in 0..20_000 {
            counts[m.draw(seed)] += 1;
            assert_eq!(m.draw(seed), m.draw(seed));
        }
        // Binomial standard deviations are about 70 and 61.
        assert!((counts[0] as i64 - 10_000).abs() < 400, "{counts:?}");
        assert!((counts[1] as i64 - 5_000).abs() < 400, "{counts:?}");
        let zero = Mixture::new(vec!['a', 'b'], vec![0.0, 1.0]).unwrap();
        assert!((0..1000).all(|s| zero.draw(s) == 1));
        // A weightless member after the last one that plays is never drawn, and the
        // members that play are drawn as without it.
        let tail = Mixture::new(vec!['a', 'b', 'c'], vec![0.7, 0.3, 0.0]).unwrap();
        let two = Mixture::new(vec!['a', 'b'], vec![0.7, 0.3]).unwrap();
        assert_eq!(tail.cumulative, vec![0.7, 1.0, 1.0]);
        assert!((0..5000).all(|s| tail.draw(s) == two.draw(s)));
    }

    #[test]
    fn bad_weights_are_refused() {
        assert!(Mixture::new(vec![1, 2], vec![0.5, 0.4]).is_err());
        assert!(Mixture::new(vec![1, 2], vec![1.5, -0.5]).is_err());
        assert!(Mixture::new(vec![1], vec![f64::NAN]).is_err());
        assert!(Mixture::<i32>::new(vec![], vec![]).is_err());
        assert!(Mixture::new(vec![1, 2], vec![1.0]).is_err());
        assert!(Mixture::uniform(vec![1, 2, 3]).is_ok());
    }
}
