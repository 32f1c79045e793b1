//! The options of the Python functions, as typed Rust values, checked here with
//! errors that name the option as the caller spells it.

use crate::error::Error;
use crate::modes::{ActionMode, EvaderMode};
use sk_facl::{
    EvaderRewardParams, FaclBase, Guide, LearningConfig, Method, Report, RewardParams, apollonius,
};
use skfacl_apollonius::ProportionalNavigation;
/// At most this many steps per episode (`horizon / dt`), as on the command line.
pub use skfacl_pursuit_game::MAX_EPISODE_STEPS;
use skfacl_pursuit_game::{BehaviourSpec, DvReading, PRESETS, Scenario};
use std::path::PathBuf;

/// Which scenario to play: a preset or a TOML file, with the command line's
/// overrides (`--dv`, `--dv-reading`, `--dt`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScenarioOptions {
    /// A preset name (default `case2`).
    pub preset: Option<String>,
    /// A scenario file (TOML); excludes `preset`.
    pub scenario: Option<PathBuf>,
    /// Speed error as a fraction of `v_p`.
    pub dv: Option<f64>,
    /// Which speed `dv` perturbs: `actuation`, `estimate-own`, `estimate-evader`.
    pub dv_reading: Option<String>,
    /// Time step (s).
    pub dt: Option<f64>,
}

/// A scenario ready to play, with the name the reports give it.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedScenario {
    /// The preset's name or the file as given (what `skfacl simulate --json` calls
    /// `scenario`).
    pub name: String,
    /// The validated scenario.
    pub scenario: Scenario,
}

impl ScenarioOptions {
    /// The scenario, overridden and validated as `skfacl simulate` does it.
    ///
    /// # Errors
    /// [`Error::Option`] naming `preset`, `scenario`, `dv`, `dv_reading` or `dt`.
    pub fn load(&self) -> Result<NamedScenario, Error> {
        let (name, mut scenario, source) = match (&self.scenario, &self.preset) {
            (Some(_), Some(_)) => {
                return Err(Error::option(
                    "scenario",
                    "give either a preset or a scenario file, not both",
                ));
            }
            (Some(path), None) => {
                let scenario = Scenario::load(path)
                    .map_err(|e| Error::option("scenario", Report(&e).to_string()))?;
                (path.display().to_string(), scenario, "scenario")
            }
            (None, preset) => {
                let name = preset.as_deref().unwrap_or("case2");
                let scenario = Scenario::preset(name).map_err(|_| {
                    Error::option(
                        "preset",
                        format!(
                            "unknown preset {name:?}; the presets are {}",
                            PRESETS.join(", ")
                        ),
                    )
                })?;
                (name.to_owned(), scenario, "preset")
            }
        };
        if self.dv.is_some() || self.dv_reading.is_some() {
            let reading = match self.dv_reading.as_deref() {
                None => scenario.delta_v.reading,
                Some(text) => dv_reading(text)?,
            };
            let fraction = self.dv.unwrap_or(scenario.delta_v.fraction);
            scenario = scenario.with_speed_error(reading, fraction);
        }
        if let Some(dt) = self.dt {
            scenario = scenario.with_dt(dt);
        }
        let blame = if self.dt.is_some() {
            "dt"
        } else if self.dv.is_some() {
            "dv"
        } else {
            source
        };
        // One check, with the steps-per-episode limit (`MAX_EPISODE_STEPS`).
        scenario
            .check()
            .map_err(|e| Error::option(blame, e.to_string()))?;
        Ok(NamedScenario { name, scenario })
    }
}

fn dv_reading(text: &str) -> Result<DvReading, Error> {
    match text.replace('_', "-").as_str() {
        "actuation" => Ok(DvReading::Actuation),
        "estimate-own" => Ok(DvReading::EstimateOwn),
        "estimate-evader" => Ok(DvReading::EstimateEvader),
        _ => Err(unknown(
            "dv_reading",
            "reading",
            text,
            "actuation, estimate-own or estimate-evader",
        )),
    }
}

/// The error of a name `text` that `option` does not know: `unknown {what} {text:?};
/// use {choices}`.
fn unknown(option: &str, what: &str, text: &str, choices: &str) -> Error {
    Error::option(option, format!("unknown {what} {text:?}; use {choices}"))
}

/// How an environment plays the evader: the options `evader` (`"agent"` or
/// `"scripted"`), `evader_action`, `evader_max_correction` and `evader_reward`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EvaderOptions {
    /// `agent`: the evader is agent `evader_0`; `scripted`: it flies the scenario's
    /// behaviour. Default: see [`EvaderOptions::resolve`].
    pub evader: Option<String>,
    /// The meaning of its action (`correction` or `heading`); default: the
    /// pursuers'.
    pub action: Option<String>,
    /// Its maximum correction (rad); default: the pursuers' when its action meaning
    /// is theirs, else pi.
    pub max_correction: Option<f64>,
    /// `default`, or an [`EvaderRewardParams`] as JSON
    /// (`{"scale": 0.05, "goal_weight": 1.0, "failure": 1000.0}`).
    pub reward: Option<String>,
}

impl EvaderOptions {
    /// The evader mode for `scenario`, whose pursuers act with `pursuers`. Without
    /// `evader`, the evader is an agent when `agent_by_default` holds and the
    /// scenario gives it a goal (the duel) or makes it controlled, else scripted.
    ///
    /// # Errors
    /// [`Error::Option`] naming `evader` (an unknown mode), `evader_action`,
    /// `evader_max_correction` or `evader_reward` (a bad value, or one given for a
    /// scripted evader).
    pub fn resolve(
        &self,
        scenario: &Scenario,
        pursuers: ActionMode,
        agent_by_default: bool,
    ) -> Result<EvaderMode, Error> {
        let agent = match self.evader.as_deref() {
            Some("agent") => true,
            Some("scripted") => false,
            Some(other) => {
                return Err(unknown(
                    "evader",
                    "evader",
                    other,
                    "\"agent\" or \"scripted\"",
                ));
            }
            None => {
                agent_by_default
                    && (scenario.goal.is_some()
                        || scenario.evader.behaviour == BehaviourSpec::Controlled)
            }
        };
        if !agent {
            let given = [
                ("evader_action", self.action.is_some()),
                ("evader_max_correction", self.max_correction.is_some()),
                ("evader_reward", self.reward.is_some()),
            ];
            if let Some((option, _)) = given.iter().find(|(_, given)| *given) {
                return Err(Error::option(
                    *option,
                    "the evader is scripted here; it acts and is rewarded only as an agent \
                     (evader=\"agent\")",
                ));
            }
            return Ok(EvaderMode::Scripted);
        }
        let names = ("evader_action", "evader_max_correction");
        let action = match &self.action {
            None if self.max_correction.is_none() => pursuers,
            None => ActionMode::parse_named(pursuers.name(), self.max_correction, names)?,
            Some(name) => ActionMode::parse_named(name, self.max_correction, names)?,
        };
        Ok(EvaderMode::Agent {
            action,
            reward: evader_reward(self.reward.as_deref())?,
        })
    }
}

/// A guide law by its command-line name.
///
/// # Errors
/// [`Error::Option`] naming `option` for an unknown name.
pub fn guide(option: &str, name: &str) -> Result<Guide, Error> {
    match name {
        "apollonius" => Ok(apollonius()),
        "pure-pursuit" | "pure_pursuit" => Ok(Guide::PurePursuit),
        "parallel" => Ok(Guide::Parallel),
        "pn" => ProportionalNavigation::new(3.0)
            .map(Guide::Proportional)
            .map_err(Error::engine),
        _ => Err(unknown(
            option,
            "guide law",
            name,
            "apollonius, pure-pursuit, parallel or pn",
        )),
    }
}

/// The method, guide and learning configuration a training asks for, checked as
/// `skfacl train` checks its flags.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MethodOptions {
    /// `kc`, `sk-facl` (default), `facl`, or `facl-los` / `facl-abs`.
    pub method: Option<String>,
    /// Guide law of `kc` and `sk-facl` (default `apollonius`).
    pub guide: Option<String>,
    /// Base of pure FACL: `los` (default) or `abs`.
    pub facl_base: Option<String>,
    /// `default`, `paper`, or a configuration as JSON text.
    pub config: Option<String>,
}

impl MethodOptions {
    /// The method, its guide and configuration.
    ///
    /// # Errors
    /// [`Error::Option`] naming `method`, `guide`, `facl_base` or `config`.
    pub fn resolve(&self) -> Result<(Method, Guide, LearningConfig), Error> {
        let base = |text: &str| match text {
            "los" => Ok(FaclBase::LineOfSight),
            "abs" => Ok(FaclBase::Absolute),
            _ => Err(unknown("facl_base", "base", text, "los or abs")),
        };
        let method = match self.method.as_deref().unwrap_or("sk-facl") {
            "kc" => Method::KnowledgeControl,
            "sk-facl" | "sk_facl" => Method::SkFacl,
            "facl" => Method::Facl(base(self.facl_base.as_deref().unwrap_or("los"))?),
            "facl-los" => Method::Facl(FaclBase::LineOfSight),
            "facl-abs" => Method::Facl(FaclBase::Absolute),
            other => {
                return Err(unknown(
                    "method",
                    "method",
                    other,
                    "kc, sk-facl, facl, facl-los or facl-abs",
                ));
            }
        };
        if let (Method::Facl(_), Some(_)) = (method, &self.guide) {
            return Err(Error::option(
                "guide",
                "pure FACL uses no guide law; its base is facl_base",
            ));
        }
        if self.facl_base.is_some() && self.method.as_deref() != Some("facl") {
            return Err(Error::option(
                "facl_base",
                format!(
                    "only method=\"facl\" takes a base; method {:?} has {}",
                    method.name(),
                    if matches!(method, Method::Facl(_)) {
                        "its base in its name"
                    } else {
                        "a guide law"
                    }
                ),
            ));
        }
        let guide = guide("guide", self.guide.as_deref().unwrap_or("apollonius"))?;
        let config = learning_config("config", self.config.as_deref())?;
        Ok((method, guide, config))
    }
}

/// `default` (the project's configuration, the default), `paper`, or a
/// [`LearningConfig`] as JSON (unknown fields are errors), checked.
///
/// # Errors
/// [`Error::Option`] naming `option` and the field.
pub fn learning_config(option: &str, text: Option<&str>) -> Result<LearningConfig, Error> {
    let config = named_or_json(
        option,
        text,
        &[
            ("default", LearningConfig::project_default()),
            ("paper", LearningConfig::paper()),
        ],
        ("configuration", "a learning configuration"),
    )?;
    config
        .check()
        .map_err(|e| Error::option(option, Report(&e).to_string()))?;
    Ok(config)
}

/// `default` (the project's reward), `paper` (eq. 25), or a [`RewardParams`] as JSON
/// (`{"kind": "terminal-miss", "scale": 1.0, "miss": "exact"}`), checked.
///
/// # Errors
/// [`Error::Option`] naming `reward`.
pub fn reward(text: Option<&str>) -> Result<RewardParams, Error> {
    let params = named_or_json(
        "reward",
        text,
        &[
            ("default", LearningConfig::project_default().reward),
            ("paper", LearningConfig::paper().reward),
        ],
        ("reward", "a reward"),
    )?;
    params
        .check()
        .map_err(|e| Error::option("reward", e.to_string()))?;
    Ok(params)
}

/// `default` (the evader's reward of the two-sided game, as `skfacl train --side
/// evader` pays it) or an [`EvaderRewardParams`] as JSON, checked.
///
/// # Errors
/// [`Error::Option`] naming `evader_reward`.
pub fn evader_reward(text: Option<&str>) -> Result<EvaderRewardParams, Error> {
    let params = named_or_json(
        "evader_reward",
        text,
        &[(
            "default",
            sk_facl::EvaderLearningConfig::evader_default().reward,
        )],
        ("evader reward", "an evader reward"),
    )?;
    params
        .check()
        .map_err(|e| Error::option("evader_reward", e.to_string()))?;
    Ok(params)
}

/// The value `text` names in `named` (the first one without `text`), or `text` as
/// JSON (unknown fields are errors); `what` is the noun of the messages, bare and
/// with its article.
fn named_or_json<T: Clone + serde::de::DeserializeOwned>(
    option: &str,
    text: Option<&str>,
    named: &[(&str, T)],
    what: (&str, &str),
) -> Result<T, Error> {
    let text = text.unwrap_or(named[0].0);
    if let Some((_, value)) = named.iter().find(|(name, _)| *name == text) {
        return Ok(value.clone());
    }
    if text.trim_start().starts_with('{') {
        return serde_json::from_str(text)
            .map_err(|e| Error::option(option, format!("not {}: {e}", what.1)));
    }
    let names: Vec<String> = named.iter().map(|(name, _)| format!("{name:?}")).collect();
    let choices = format!("{} or a dict", names.join(", "));
    Err(unknown(option, what.0, text, &choices))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn option_of(e: Error) -> String {
        match e {
            Error::Option { option, .. } => option,
            other => panic!("not an option error: {other}"),
        }
    }

    #[test]
    fn scenario_defaults_to_case2_and_applies_overrides() {
        let s = ScenarioOptions::default().load().unwrap();
        assert_eq!(s.name, "case2");
        assert_eq!(s.scenario, Scenario::case2());
        let s = ScenarioOptions {
            preset: Some("case1".into()),
            dv: Some(0.1),
            dv_reading: Some("estimate_own".into()),
            dt: Some(0.5),
            ..Default::default()
        }
        .load()
        .unwrap();
        assert_eq!(
            s.scenario,
            Scenario::case1()
                .with_speed_error(DvReading::EstimateOwn, 0.1)
                .with_dt(0.5)
        );
    }

    #[test]
    fn bad_scenario_options_name_the_option() {
        let load = |o: ScenarioOptions| option_of(o.load().unwrap_err());
        let preset = |p: &str| ScenarioOptions {
            preset: Some(p.into()),
            ..Default::default()
        };
        assert_eq!(load(preset("nope")), "preset");
        let err = preset("nope").load().unwrap_err().to_string();
        assert!(err.contains("case1, case2, case3, duel"), "{err}");
        assert_eq!(
            load(ScenarioOptions {
                dt: Some(-1.0),
                ..Default::default()
            }),
            "dt"
        );
        assert_eq!(
            load(ScenarioOptions {
                dt: Some(1e-9),
                ..Default::default()
            }),
            "dt"
        );
        assert_eq!(
            load(ScenarioOptions {
                dv: Some(f64::NAN),
                ..Default::default()
            }),
            "dv"
        );
        assert_eq!(
            load(ScenarioOptions {
                dv_reading: Some("sideways".into()),
                ..Default::default()
            }),
            "dv_reading"
        );
        assert_eq!(
            load(ScenarioOptions {
                scenario: Some("/nonexistent/s.toml".into()),
                ..Default::default()
            }),
            "scenario"
        );
    }

    #[test]
    fn methods_follow_the_command_line_rules() {
        let resolve = |method: &str, guide: Option<&str>, base: Option<&str>| {
            MethodOptions {
                method: Some(method.into()),
                guide: guide.map(Into::into),
                facl_base: base.map(Into::into),
                config: None,
            }
            .resolve()
        };
        let (m, g, c) = resolve("sk-facl", None, None).unwrap();
        assert_eq!((m, g), (Method::SkFacl, apollonius()));
        assert_eq!(c, LearningConfig::project_default());
        let (m, ..) = resolve("facl", None, Some("abs")).unwrap();
        assert_eq!(m, Method::Facl(FaclBase::Absolute));
        let (m, ..) = resolve("facl-los", None, None).unwrap();
        assert_eq!(m, Method::Facl(FaclBase::LineOfSight));
        let (_, g, _) = resolve("kc", Some("pn"), None).unwrap();
        assert_eq!(g.name(), "pn");
        let option = |r: Result<_, Error>| option_of(r.unwrap_err());
        assert_eq!(option(resolve("facl", Some("apollonius"), None)), "guide");
        assert_eq!(option(resolve("sk-facl", None, Some("los"))), "facl_base");
        assert_eq!(option(resolve("facl", None, Some("up"))), "facl_base");
        assert_eq!(option(resolve("ppo", None, None)), "method");
        assert_eq!(option(resolve("kc", Some("magic"), None)), "guide");
    }

    #[test]
    fn configurations_and_rewards_parse_and_check() {
        assert_eq!(
            learning_config("config", Some("paper")).unwrap(),
            LearningConfig::paper()
        );
        let err = learning_config("config", Some(r#"{"facl": {"critic_rate": 2.0}}"#));
        let text = err.unwrap_err().to_string();
        assert!(
            text.starts_with("config: ") && text.contains("critic_rate"),
            "{text}"
        );
        let err = learning_config("config", Some(r#"{"colour": 1}"#)).unwrap_err();
        assert!(err.to_string().contains("colour"), "{err}");
        assert_eq!(
            option_of(learning_config("config", Some("best")).unwrap_err()),
            "config"
        );

        assert_eq!(reward(Some("paper")).unwrap(), RewardParams::default());
        let r = reward(Some(
            r#"{"kind": "terminal-miss", "scale": 2.0, "miss": "exact"}"#,
        ));
        assert!(
            matches!(r, Ok(RewardParams::TerminalMiss { scale, .. }) if scale.to_bits() == 2f64.to_bits())
        );
        let err = reward(Some(r#"{"kind": "zem-shaping", "scale": 1e400}"#)).unwrap_err();
        assert_eq!(option_of(err), "reward");
        assert_eq!(option_of(reward(Some("dense")).unwrap_err()), "reward");
    }

    #[test]
    fn the_evader_is_an_agent_of_the_duel_by_default() {
        let duel = Scenario::duel();
        let pursuers = ActionMode::Correction {
            max_correction: 0.5,
        };
        let resolve =
            |o: &EvaderOptions, s: &Scenario, by_default: bool| o.resolve(s, pursuers, by_default);
        let none = EvaderOptions::default();
        // The duel's evader (a goal) and a controlled one are agents, with the
        // pursuers' action meaning and the two-sided game's reward.
        let expected = EvaderMode::Agent {
            action: pursuers,
            reward: sk_facl::EvaderLearningConfig::evader_default().reward,
        };
        assert_eq!(resolve(&none, &duel, true).unwrap(), expected);
        let controlled = Scenario::case2().with_evader_behaviour(BehaviourSpec::Controlled);
        assert_eq!(resolve(&none, &controlled, true).unwrap(), expected);
        // Case 2's evader, or any evader where agents are not the default, is scripted.
        assert_eq!(
            resolve(&none, &Scenario::case2(), true).unwrap(),
            EvaderMode::Scripted
        );
        assert_eq!(resolve(&none, &duel, false).unwrap(), EvaderMode::Scripted);
        let given = |evader: Option<&str>, action: Option<&str>, max: Option<f64>| EvaderOptions {
            evader: evader.map(Into::into),
            action: action.map(Into::into),
            max_correction: max,
            reward: None,
        };
        assert_eq!(
            resolve(&given(Some("scripted"), None, None), &duel, true).unwrap(),
            EvaderMode::Scripted
        );
        let action = |o: EvaderOptions| match resolve(&o, &duel, true).unwrap() {
            EvaderMode::Agent { action, .. } => action,
            EvaderMode::Scripted => panic!("scripted"),
        };
        assert_eq!(
            action(given(None, Some("heading"), None)),
            ActionMode::Heading
        );
        assert_eq!(
            action(given(Some("agent"), Some("correction"), None)),
            ActionMode::Correction {
                max_correction: std::f64::consts::PI
            }
        );
        assert_eq!(
            action(given(None, None, Some(0.25))),
            ActionMode::Correction {
                max_correction: 0.25
            }
        );
        let r = EvaderOptions {
            reward: Some(r#"{"failure": 10.0}"#.into()),
            ..EvaderOptions::default()
        };
        assert!(matches!(
            resolve(&r, &duel, true).unwrap(),
            EvaderMode::Agent { reward, .. } if reward.failure.to_bits() == 10f64.to_bits()
                && reward.scale.to_bits() == 0.05f64.to_bits()
        ));
    }

    #[test]
    fn bad_evader_options_name_the_option() {
        let duel = Scenario::duel();
        let option = |o: EvaderOptions, pursuers: ActionMode| {
            option_of(o.resolve(&duel, pursuers, true).unwrap_err())
        };
        let heading = ActionMode::Heading;
        let o =
            |evader: Option<&str>, action: Option<&str>, max: Option<f64>, reward: Option<&str>| {
                EvaderOptions {
                    evader: evader.map(Into::into),
                    action: action.map(Into::into),
                    max_correction: max,
                    reward: reward.map(Into::into),
                }
            };
        assert_eq!(option(o(Some("boss"), None, None, None), heading), "evader");
        assert_eq!(
            option(o(None, Some("turn"), None, None), heading),
            "evader_action"
        );
        assert_eq!(
            option(o(None, Some("correction"), Some(9.0), None), heading),
            "evader_max_correction"
        );
        // The pursuers fly headings: so does the evader, which has no correction then.
        assert_eq!(
            option(o(None, None, Some(0.5), None), heading),
            "evader_max_correction"
        );
        assert_eq!(
            option(o(None, None, None, Some("dense")), heading),
            "evader_reward"
        );
        assert_eq!(
            option(o(None, None, None, Some(r#"{"colour": 1}"#)), heading),
            "evader_reward"
        );
        assert_eq!(
            option(o(None, None, None, Some(r#"{"scale": 1e400}"#)), heading),
            "evader_reward"
        );
        // Options of an evader agent, for a scripted evader.
        assert_eq!(
            option(o(Some("scripted"), Some("heading"), None, None), heading),
            "evader_action"
        );
        let scripted = EvaderOptions {
            reward: Some("default".into()),
            ..EvaderOptions::default()
        };
        let err = scripted
            .resolve(&Scenario::case2(), heading, true)
            .unwrap_err();
        assert_eq!(option_of(err), "evader_reward");
    }
}
