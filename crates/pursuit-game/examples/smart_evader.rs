//! Case 3: the smart evader against two simple guidance laws.
//!
//! Runs the `case3` preset (Delta v = 30 %, actuation reading) with the pursuers
//! flying (a) pure pursuit and (b) an Apollonius-like intercept (collision course
//! when one exists for the pursuer's *believed* speeds, else aim at where the evader
//! will be one step later, as in eq. 23), and prints when the evader turned and how
//! close each pursuer came.
//!
//! ```text
//! cargo run -p skfacl-pursuit-game --example smart_evader [-- DV_FRACTION]
//! ```
#![allow(
    clippy::disallowed_methods,
    reason = "inputs are generated with std's math; the code measured uses skfacl-lanes"
)]

use skfacl_pursuit_game::{
    DvReading, Environment, Observation, PursuitGame, Scenario, ValidScenario,
};

fn pure_pursuit(obs: &Observation, actions: &mut [f64]) {
    for (a, p) in actions.iter_mut().zip(&obs.pursuers) {
        let los = obs.evader.position - p.position;
        *a = los.y.atan2(los.x);
    }
}

fn intercept(obs: &Observation, actions: &mut [f64]) {
    let (s, c) = obs.evader.heading.sin_cos();
    for (a, p) in actions.iter_mut().zip(&obs.pursuers) {
        let los = obs.evader.position - p.position;
        let u = los / los.norm();
        let ve = nalgebra::Vector2::new(c, s) * p.believed_evader_speed;
        let along = ve.dot(&u);
        let perp = ve - u * along;
        let vp = p.believed_speed;
        let heading = if perp.norm() <= vp && (vp * vp - perp.norm_squared()).sqrt() > along {
            let v = perp + u * (vp * vp - perp.norm_squared()).sqrt();
            v.y.atan2(v.x)
        } else {
            let aim = los + ve * obs.dt;
            aim.y.atan2(aim.x)
        };
        *a = heading;
    }
}

fn run(
    scenario: &ValidScenario,
    law: fn(&Observation, &mut [f64]),
) -> Result<PursuitGame, skfacl_pursuit_game::Error> {
    let mut game = PursuitGame::new(scenario.clone())?;
    game.set_recording(true);
    game.reset(0)?;
    let mut actions = vec![0.0; game.num_actions()];
    loop {
        law(game.observation(), &mut actions);
        if game.step(&actions)?.done() {
            return Ok(game);
        }
    }
}

fn main() -> Result<(), skfacl_pursuit_game::Error> {
    let dv: f64 = match std::env::args().nth(1) {
        Some(a) => a.parse().unwrap_or(0.3),
        None => 0.3,
    };
    let scenario = Scenario::case3()
        .with_speed_error(DvReading::Actuation, dv)
        .check()?;
    println!(
        "Case 3 (the preset's start and speeds), Delta v = {:.1} % of v_p read as an actuation error",
        dv * 100.0
    );
    println!("evader: {}\n", scenario.evader.behaviour);
    for (name, law) in [
        ("pure pursuit", pure_pursuit as fn(&Observation, &mut [f64])),
        ("intercept", intercept),
    ] {
        let game = run(&scenario, law)?;
        let turns: Vec<String> = game
            .trajectory()
            .map(|t| t.evader_turn_times())
            .unwrap_or_default()
            .iter()
            .map(|t| format!("{t} s"))
            .collect();
        let turns = if turns.is_empty() {
            "never".to_owned()
        } else {
            format!("at t = {}", turns.join(" and "))
        };
        println!("{name}: the evader turned {turns}");
        for (i, m) in game.metrics().pursuers.iter().enumerate() {
            println!(
                "  P{i}: closest {:.1} at t = {} s (sampled), {:.1} at t = {:.2} s (exact)",
                m.min_distance, m.time_of_min, m.min_distance_exact, m.time_of_min_exact
            );
        }
    }
    Ok(())
}
