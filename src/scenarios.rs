//! Loading a scenario (a preset or a file) with errors that name their source, and
//! the command `scenario`.

use crate::options::{Preset, Reading, ScenarioChoice};
use crate::output::{Failure, check_output_file, out, write_text};
use clap::{Args, ValueEnum};
use skfacl_pursuit_game::{DvReading, Scenario, ValidScenario};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub(crate) struct ScenarioArgs {
    /// Which built-in scenario.
    #[arg(long, value_enum, default_value = "case2")]
    pub(crate) preset: Preset,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

/// A checked scenario ready to run, with its name.
#[derive(Debug)]
pub(crate) struct Loaded {
    pub(crate) name: String,
    pub(crate) scenario: ValidScenario,
    /// Steps of an episode that runs to the horizon (at most
    /// [`MAX_EPISODE_STEPS`](skfacl_pursuit_game::MAX_EPISODE_STEPS)).
    pub(crate) steps: u128,
    /// The options that set the episode length, for an error message.
    pub(crate) source: String,
}

impl Loaded {
    /// The name, the scenario, the steps of an episode and their source.
    pub(crate) fn into_parts(self) -> (String, ValidScenario, u128, String) {
        (self.name, self.scenario, self.steps, self.source)
    }
}

/// The scenario the options ask for: the file or preset, then `--dv`,
/// `--dv-reading` and `--dt`, checked once. An error names the option its value
/// came from.
pub(crate) fn load_scenario(choice: &ScenarioChoice) -> Result<Loaded, Failure> {
    let (name, origin, mut scenario) = match (&choice.scenario, choice.preset) {
        (Some(path), _) => {
            let origin = format!("--scenario {}", path.display());
            let scenario = Scenario::load(path).map_err(|e| {
                let text = sk_facl::Report(&e).to_string();
                // An I/O error names the file already.
                if text.starts_with(&path.display().to_string()) {
                    format!("--scenario {text}")
                } else {
                    format!("{origin}: {text}")
                }
            })?;
            (path.display().to_string(), origin, scenario)
        }
        (None, preset) => {
            let preset = preset.unwrap_or(Preset::Case2);
            let name = match preset {
                Preset::Case1 => "case1",
                Preset::Case2 => "case2",
                Preset::Case3 => "case3",
                Preset::Duel => "duel",
            };
            (
                name.to_owned(),
                format!("--preset {name}"),
                Scenario::preset(name)?,
            )
        }
    };
    if choice.dv.is_some() || choice.dv_reading.is_some() {
        let reading = match choice.dv_reading {
            Some(Reading::Actuation) => DvReading::Actuation,
            Some(Reading::EstimateOwn) => DvReading::EstimateOwn,
            Some(Reading::EstimateEvader) => DvReading::EstimateEvader,
            None => scenario.delta_v.reading,
        };
        let fraction = choice.dv.unwrap_or(scenario.delta_v.fraction);
        scenario = scenario.with_speed_error(reading, fraction);
    }
    if let Some(dt) = choice.dt {
        scenario = scenario.with_dt(dt);
    }
    let scenario = scenario
        .check()
        .map_err(|e| format!("{}: {e}", blame(&e, choice, &origin)))?;
    let source = match choice.dt {
        Some(dt) => format!("--dt {dt}"),
        None => origin,
    };
    let steps = scenario.num_steps() as u128;
    Ok(Loaded {
        name,
        scenario,
        steps,
        source,
    })
}

/// Steps per episode of `scenario`, after the scenario's own check (which refuses
/// more than [`MAX_EPISODE_STEPS`]: an episode of 10^12 steps would run for days and
/// its recorded trajectory would not fit in memory); `source` names where the
/// scenario came from.
pub(crate) fn episode_steps(scenario: &Scenario, source: &str) -> Result<u128, Failure> {
    let valid = scenario
        .check()
        .map_err(|e| Failure::from(format!("{source}: {e}")))?;
    Ok(valid.num_steps() as u128)
}

/// The options a failed scenario check is due to: `--dt` for the step and the
/// episode length, `--dv` / `--dv-reading` for the speed error and the speeds it
/// resolves to, when given; otherwise the file or preset (`origin`).
pub(crate) fn blame(
    error: &skfacl_pursuit_game::Error,
    choice: &ScenarioChoice,
    origin: &str,
) -> String {
    use skfacl_pursuit_game::Error as E;
    let field = match error {
        E::NotFinite { field, .. }
        | E::NotPositive { field, .. }
        | E::Negative { field, .. }
        | E::OutOfRange { field, .. } => field.as_str(),
        E::HorizonShorterThanStep { .. } | E::TooManySteps { .. } => "dt",
        _ => "",
    };
    let mut speed_options = Vec::new();
    if let Some(dv) = choice.dv {
        speed_options.push(format!("--dv {dv}"));
    }
    if let Some(reading) = choice.dv_reading
        && let Some(value) = reading.to_possible_value()
    {
        speed_options.push(format!("--dv-reading {}", value.get_name()));
    }
    match (field, choice.dt, choice.dv) {
        ("dt", Some(dt), _) => format!("--dt {dt}"),
        ("delta_v.fraction", _, Some(dv)) => format!("--dv {dv}"),
        (f, _, _) if f.ends_with("_speed") && !speed_options.is_empty() => {
            format!("{origin} with {}", speed_options.join(" "))
        }
        _ => origin.to_owned(),
    }
}

pub(crate) fn run_scenario(a: &ScenarioArgs) -> Result<(), Failure> {
    let scenario = match a.preset {
        Preset::Case1 => Scenario::case1(),
        Preset::Case2 => Scenario::case2(),
        Preset::Case3 => Scenario::case3(),
        Preset::Duel => Scenario::duel(),
    };
    let text = scenario.to_toml()?;
    match &a.out {
        Some(path) => {
            check_output_file("--out", path)?;
            write_text("--out", path, &text)
        }
        None => out(&text),
    }
}
