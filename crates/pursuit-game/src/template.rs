//! The scenario template of [`Scenario::to_toml`]: the TOML that serde writes, with
//! every key explained above it and every optional key that is not set shown
//! commented out, with its default or an example.
//!
//! The values are serde's own text, so the template always parses back to the
//! scenario; the comments are written from the values the code uses (defaults,
//! limits, the Case 3 evader), so they cannot drift from them. A comment never
//! repeats a `key = value` line of the file, so editing the first occurrence of a
//! value always edits the value itself.

use std::fmt::Write as _;

use serde::Serialize;

use crate::error::Error;
use crate::evader::{
    BehaviourSpec, HeadingChange, RandomEvaderParams, SmartEvaderParams, TurnRule,
};
use crate::rules::{CaptureCheck, DEFAULT_DT, DEFAULT_HORIZON, MAX_EPISODE_STEPS, StartNoise};
use crate::scenario::Scenario;
use crate::speeds::{DvReading, ModelError};

const INTRO: &str = "\
# skfacl pursuit-game scenario (TOML). Positions in one length unit of your choice,
# speeds in units/s, times in s, angles in rad counter-clockwise from +x. Unknown keys
# are rejected. Each key is explained above it; optional keys that are not set are
# shown commented out, with their default or an example.

";

/// The start noise the template offers, commented out.
const START_NOISE_EXAMPLE: StartNoise = StartNoise {
    position: 100.0,
    heading: 0.1,
};

/// `value` as inline TOML in field order, e.g. `{ kind = "swerve", angle = 1.2 }`.
pub(crate) fn inline<T: Serialize>(value: &T) -> Result<String, Error> {
    let mut text = String::new();
    value.serialize(toml::ser::ValueSerializer::new(&mut text))?;
    Ok(text)
}

/// The annotated template of `scenario` (see the module docs).
pub(crate) fn template(scenario: &Scenario) -> Result<String, Error> {
    let body = toml::to_string(scenario)?;
    let docs = Docs::new()?;
    let mut out = String::from(INTRO);
    let mut table = String::new();
    let mut pursuer = 0usize;
    // A blank line of serde's text is written once what closes the table before it
    // is, so that each comment stays with the table it explains.
    let mut blank = false;
    let mut changes_seen = false;
    for line in body.lines() {
        if line.is_empty() {
            blank = true;
            continue;
        }
        if let Some(header) = line.strip_prefix('[') {
            let name = header.trim_matches(|c| c == '[' || c == ']').to_owned();
            out.push_str(&docs.closing(&table, &name, scenario, pursuer)?);
            if name == "pursuers" {
                pursuer += 1;
            }
            table = name;
            if std::mem::take(&mut blank) {
                out.push('\n');
            }
            if let Some(doc) = docs.table(&table, pursuer, changes_seen) {
                comment(&mut out, &doc);
            }
            changes_seen |= table == "evader.behaviour.changes";
        } else {
            if std::mem::take(&mut blank) {
                out.push('\n');
            }
            if let Some((key, _)) = line.split_once(" = ")
                && let Some(doc) = docs.key(&table, key)
            {
                comment(&mut out, &doc);
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out.push_str(&docs.closing(&table, "", scenario, pursuer)?);
    Ok(out)
}

/// Appends `text` as comment lines, wrapped at 88 columns.
fn comment(out: &mut String, text: &str) {
    for paragraph in text.split('\n') {
        let mut line = String::from("#");
        for word in paragraph.split(' ') {
            if line.len() > 1 && line.len() + 1 + word.len() > 88 {
                out.push_str(&line);
                out.push('\n');
                line = String::from("#");
            }
            line.push(' ');
            line.push_str(word);
        }
        out.push_str(&line);
        out.push('\n');
    }
}

/// Everything the comments quote, written from the code's own values.
struct Docs {
    dt: String,
    horizon: String,
    limit: String,
    check: String,
    sampled: String,
    continuous: String,
    readings: [String; 3],
    smart: SmartEvaderParams,
    swerve_angle: String,
}

impl Docs {
    fn new() -> Result<Self, Error> {
        let readings = [
            inline(&DvReading::Actuation)?,
            inline(&DvReading::EstimateOwn)?,
            inline(&DvReading::EstimateEvader)?,
        ];
        let smart = SmartEvaderParams::default();
        let swerve_angle = match smart.turn {
            TurnRule::Swerve { angle } => inline(&angle)?,
            TurnRule::Flee => String::new(),
        };
        Ok(Self {
            dt: inline(&DEFAULT_DT)?,
            horizon: inline(&DEFAULT_HORIZON)?,
            limit: format!("{:.0e}", MAX_EPISODE_STEPS as f64),
            check: inline(&CaptureCheck::default())?,
            sampled: inline(&CaptureCheck::Sampled)?,
            continuous: inline(&CaptureCheck::Continuous)?,
            readings,
            smart,
            swerve_angle,
        })
    }

    /// The comment above the header of `table` (`pursuer` counts the `[[pursuers]]`
    /// tables so far; only the first one is explained).
    fn table(&self, table: &str, pursuer: usize, first_change_seen: bool) -> Option<String> {
        let [actuation, own, evader] = &self.readings;
        Some(match table {
            "delta_v" => format!(
                "The named speed error Delta v of every pursuer without a model_error of its \
                 own. Optional; without it, no error. reading: {actuation} (the pursuer \
                 moves at (1 - dv) v_p but believes v_p), {own} (moves at v_p, believes \
                 (1 + dv) v_p) or {evader} (believes the evader's speed is v_e - dv v_p); \
                 \"estimate-own\" and \"estimate-evader\" are accepted too. Default {actuation}."
            ),
            "start_noise" => "Uniform start offsets drawn by reset(seed): per axis within \
                              +-position, in heading within +-heading (rad); both >= 0, \
                              default 0. Optional; without it every episode starts the same."
                .to_owned(),
            "evader" => "The evader E0 (required): start position [x, y], heading (rad) and \
                         speed v_e > 0."
                .to_owned(),
            "evader.behaviour" => "How the evader steers. Optional, default \"straight\". \
                 kind: \"straight\" keeps its start heading (Cases 1 and 2), \"scripted\" \
                 changes heading at given times, \"smart\" turns away from a pursuer that \
                 comes close (Case 3); the smart evader swerves by an angle, or its turn is \
                 of kind \"flee\" (straight away from the nearest pursuer, no angle). \
                 \"random\" draws one of the three per episode from the reset seed (straight, \
                 1-3 scripted turns, or a smart evader with a random trigger distance and \
                 swerve angle)."
                .to_owned(),
            "evader.behaviour.changes" if !first_change_seen => "The scripted heading \
                 changes, one table each: from time (s, >= 0, increasing) on, fly heading \
                 (rad). Without any, the evader flies straight."
                .to_owned(),
            "evader.behaviour.turn" => format!(
                "How the smart evader turns: \"swerve\" rotates its heading by angle (rad, \
                 > 0) away from the nearest pursuer, \"flee\" heads straight away from it (no \
                 angle). Default: swerve by {} (pi / 3).",
                self.swerve_angle
            ),
            "pursuers" if pursuer == 1 => "One table per pursuer P0, P1, ... (at least one): \
                 start position [x, y], heading (rad) and nominal speed v_p > 0, the speed \
                 the paper quotes (see delta_v and model_error for what it really moves at \
                 and believes)."
                .to_owned(),
            "pursuers.model_error" | "pursuers.model_error.actuation" => {
                "This pursuer's own speed error, in place of delta_v: \
                 true speed = actuation applied to v_p, believed own speed = own_estimate \
                 applied to v_p, believed evader speed = evader_estimate applied to v_e, each \
                 factor * speed + offset. Every part and field is optional, the identity by \
                 default (factor 1, offset 0)."
                    .to_owned()
            }
            _ => return None,
        })
    }

    /// The comment above `key` in `table`.
    fn key(&self, table: &str, key: &str) -> Option<String> {
        let smart = &self.smart;
        Some(match (table, key) {
            ("", "dt") => format!("Time step (s), > 0. Optional, default {}.", self.dt),
            ("", "horizon") => format!(
                "Episode length (s), >= dt and at most {} steps (horizon / dt). Optional, \
                 default {}.",
                self.limit, self.horizon
            ),
            ("", "capture_distance") => "A pursuer this close captures the evader and ends \
                 the episode. Optional; without it every episode runs to the horizon."
                .to_owned(),
            ("", "capture_check") => format!(
                "How a capture is detected: {} (the distance at each step instant) or {} \
                 (the closest approach within each step). Optional, default {}.",
                self.sampled, self.continuous, self.check
            ),
            ("evader.behaviour", "trigger_distance") => format!(
                "Turns when the nearest pursuer is this close, > 0. Optional, default {}.",
                inline(&smart.trigger_distance).ok()?
            ),
            ("evader.behaviour", "max_turns") => format!(
                "At most this many turns per episode. Optional, default {}.",
                smart.max_turns
            ),
            ("evader.behaviour", "cooldown") => format!(
                "At least this long (s) between two turns, >= 0. Optional, default {}.",
                inline(&smart.cooldown).ok()?
            ),
            _ => return None,
        })
    }

    /// What goes at the end of `table`, before the header of `next` (`""` at the end
    /// of the file): the optional keys of `table` that are not set, commented out,
    /// and the inline alternatives of a table that `next` opens.
    fn closing(
        &self,
        table: &str,
        next: &str,
        scenario: &Scenario,
        pursuer: usize,
    ) -> Result<String, Error> {
        let mut out = String::new();
        match table {
            "" => {
                if scenario.capture_distance.is_none() {
                    comment(
                        &mut out,
                        &self.key("", "capture_distance").unwrap_or_default(),
                    );
                    out.push_str("# capture_distance = 10.0\n");
                }
                if scenario.start_noise.is_none() {
                    comment(
                        &mut out,
                        self.table("start_noise", 0, false)
                            .unwrap_or_default()
                            .trim(),
                    );
                    // An example: zeros would repeat the `heading = 0.0` of an agent.
                    let _ = writeln!(out, "# start_noise = {}", inline(&START_NOISE_EXAMPLE)?);
                }
            }
            // Offered while no pursuer has one (the file then shows its form), so
            // that its `factor = 1.0` never repeats a line of the file.
            "pursuers"
                if pursuer == 1
                    && next != "pursuers.model_error"
                    && scenario.pursuers.iter().all(|p| p.model_error.is_none()) =>
            {
                comment(
                    &mut out,
                    self.table("pursuers.model_error", 1, false)
                        .unwrap_or_default()
                        .trim(),
                );
                let _ = writeln!(out, "# model_error = {}", inline(&ModelError::default())?);
            }
            _ => {}
        }
        // In place of the behaviour table (or its turn), the other kinds inline.
        let alternatives = match next {
            "evader.behaviour" => {
                let scripted = BehaviourSpec::Scripted {
                    changes: vec![HeadingChange {
                        time: 50.0,
                        heading: 1.5,
                    }],
                };
                let mut kinds = vec![BehaviourSpec::Straight, scripted];
                kinds.push(BehaviourSpec::Smart(self.smart));
                kinds.push(BehaviourSpec::Random(RandomEvaderParams::default()));
                let current = &scenario.evader.behaviour;
                let others: Vec<String> = kinds
                    .iter()
                    .filter(|k| std::mem::discriminant(*k) != std::mem::discriminant(current))
                    .map(|k| match k {
                        // Every key of the random evader is optional: its defaults.
                        BehaviourSpec::Random(_) => {
                            Ok(String::from("# behaviour = { kind = \"random\" }"))
                        }
                        _ => inline(k).map(|text| format!("# behaviour = {text}")),
                    })
                    .collect::<Result<_, _>>()?;
                let lead = if matches!(current, BehaviourSpec::Smart(_)) {
                    "Or, in place of the [evader.behaviour] table below, one of:"
                } else {
                    "Or, in place of the [evader.behaviour] table below, one of (the smart \
                     and the random evader's values are their defaults):"
                };
                Some((lead, others))
            }
            "evader.behaviour.turn" => {
                let other = match scenario.evader.behaviour {
                    BehaviourSpec::Smart(SmartEvaderParams {
                        turn: TurnRule::Swerve { .. },
                        ..
                    }) => TurnRule::Flee,
                    _ => self.smart.turn,
                };
                Some((
                    "Or, in place of the [evader.behaviour.turn] table below:",
                    vec![format!("# turn = {}", inline(&other)?)],
                ))
            }
            _ => None,
        };
        if let Some((lead, lines)) = alternatives {
            comment(&mut out, lead);
            for line in lines {
                out.push_str(&line);
                out.push('\n');
            }
        }
        Ok(out)
    }
}
