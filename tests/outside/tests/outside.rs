//! Every part of this crate trained and evaluated through the facade, and every
//! part's own error brought back and matched.

use skfacl::apollonius::Error as GuideError;
use skfacl::facl::Error as FaclError;
use skfacl::fuzzy::Error as FuzzyError;
use skfacl::prelude::*;
use skfacl::rand::SeedableRng;
use skfacl::rand_chacha::ChaCha8Rng;
use skfacl::sk::{
    EnvironmentError, Error, LearnerError, Mode, SkFacl, TrainConfig, evaluate, train,
};
use skfacl_outside::aim::{AimAhead, AimError};
use skfacl_outside::crew::{Crew, CrewError, crew, fuzzy_seat};
use skfacl_outside::harbour::{Harbour, HarbourError, TUGS};
use skfacl_outside::ramp::RampFis;
use skfacl_outside::senses::{Closing, RangeBearing};
use skfacl_outside::table::{TableError, TableLearner};

type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

const EPISODES: usize = 30;

fn aim() -> AimAhead {
    AimAhead {
        lead: 5.0,
        radius: 1_000.0,
    }
}

fn config() -> TrainConfig {
    TrainConfig {
        episodes: EPISODES,
        eval_every: Some(10),
        ..TrainConfig::default()
    }
}

/// The trainer's agent over the mixed crew.
type CrewAgent = SkFacl<AimAhead, Box<dyn Learner<Error = CrewError>>, RangeBearing, Closing>;

fn mixed(table: TableLearner) -> Result<CrewAgent> {
    let team: Crew = crew(3, table)?;
    Ok(SkFacl::new(
        aim(),
        team,
        RangeBearing,
        Closing::default(),
        7,
    ))
}

/// The learner error of a failed run, unboxed to the crew's own type.
fn crew_error(e: &Error) -> Option<(usize, &CrewError)> {
    match e {
        Error::Learner {
            agent,
            // DOWNCAST: sk::Error::Learner carries a user learner's error as
            // LearnerError::Other(Box<dyn Error>), so the crew's type is downcast.
            source: LearnerError::Other(boxed),
        } => boxed.downcast_ref::<CrewError>().map(|c| (*agent, c)),
        _ => None,
    }
}

#[test]
fn the_mixed_crew_trains_through_the_facade() -> Result {
    let mut harbour = Harbour::new();
    let mut agent = mixed(TableLearner::new(3))?;
    let before = evaluate(&mut agent, &mut harbour, 0, Mode::Greedy)?;
    let report = train(&mut agent, &mut harbour, &config(), |_| {})?;
    assert_eq!(report.curve.min_distance.len(), TUGS);
    for curve in &report.curve.min_distance {
        assert_eq!(curve.len(), EPISODES);
        assert!(curve.iter().all(|d| d.is_finite() && *d >= 0.0));
    }
    assert!(report.steps >= EPISODES);
    // Before training and after every 10 episodes.
    assert_eq!(report.evaluations.len(), EPISODES / 10 + 1);
    let after = evaluate(&mut agent, &mut harbour, 0, Mode::Greedy)?;
    // Learning moved both seats' policies: the greedy episode is not the untrained one.
    assert_ne!(before, after);
    assert!(
        before
            .distances
            .iter()
            .zip(&after.distances)
            .all(|(b, a)| (b - a).abs() > 0.0)
    );
    Ok(())
}

#[test]
fn the_same_seed_trains_the_same_crew() -> Result {
    let run = || -> Result<Vec<Vec<f64>>> {
        let mut agent = mixed(TableLearner::new(3))?;
        Ok(train(&mut agent, &mut Harbour::new(), &config(), |_| {})?
            .curve
            .min_distance)
    };
    assert_eq!(run()?, run()?);
    Ok(())
}

#[test]
fn the_table_learners_own_error_comes_back() -> Result {
    let mut agent = mixed(TableLearner::new(3).with_budget(25))?;
    let e = train(&mut agent, &mut Harbour::new(), &config(), |_| {})
        .err()
        .ok_or("the budget of 25 updates stops training")?;
    match crew_error(&e) {
        Some((1, CrewError::Table(TableError::Budget { updates: 25 }))) => {}
        _ => panic!("not the table seat's budget: {e:?}"),
    }
    // Called directly, the learner's own error needs no unboxing.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert_eq!(
        TableLearner::new(3).act(&[1.0], &mut rng),
        Err(TableError::Dimension {
            expected: 3,
            got: 1
        })
    );
    Ok(())
}

#[test]
fn a_team_of_table_learners_learns() -> Result {
    let learners = vec![TableLearner::new(3); TUGS];
    let mut agent = SkFacl::new(aim(), learners, RangeBearing, Closing::default(), 3);
    let report = train(&mut agent, &mut Harbour::new(), &config(), |_| {})?;
    for tug in 0..TUGS {
        let learner = agent.learner(tug).ok_or("one learner per tug")?;
        // One update per training step of the tug (evaluations learn nothing).
        assert!(learner.updates > 0 && learner.updates <= report.steps);
        assert!(learner.actor.iter().any(|&w| w != 0.0));
    }
    Ok(())
}

#[test]
fn the_fuzzy_system_partitions_unity_inside_facl() -> Result {
    let fis = RampFis::new(3);
    let mut firing = fis.new_firing();
    for state in [
        [0.0, 0.0, 0.0],
        [-1.0, 0.5, 2.0],
        [0.3, -0.7, f64::INFINITY],
    ] {
        fis.fire(&state, &mut firing)?;
        let total: f64 = firing.rules().iter().map(|(_, strength)| strength).sum();
        assert!((total - 1.0).abs() < 1e-12, "{state:?}: {total}");
    }
    assert_eq!(
        fis.highs(&[0.0, f64::NAN, 0.0]),
        Err(skfacl_outside::ramp::FisError::NotANumber { index: 1 })
    );
    // Inside the facade's learner the system's error arrives as the nearest
    // fuzzy variant (see the DOWNCAST note in `ramp`).
    let mut facl = fuzzy_seat(3)?;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    match facl.act(&[0.0, f64::NAN, 0.0], &mut rng) {
        Err(FaclError::State {
            source: FuzzyError::NanInput { index: 1 },
            ..
        }) => {}
        other => panic!("not the NaN input: {other:?}"),
    }
    assert!(facl.act(&[0.2, 0.1, -0.3], &mut rng)?.explored.is_finite());
    Ok(())
}

#[test]
fn the_environments_own_error_comes_back() -> Result {
    let mut harbour = Harbour::new().with_storm_at(5);
    let mut agent = mixed(TableLearner::new(3))?;
    let e = train(&mut agent, &mut harbour, &config(), |_| {})
        .err()
        .ok_or("the storm stops training")?;
    match &e {
        // DOWNCAST: sk::Error::Environment carries a user environment's error as
        // EnvironmentError::Other(Box<dyn Error>).
        Error::Environment(EnvironmentError::Other(boxed)) => assert_eq!(
            boxed.downcast_ref::<HarbourError>(),
            Some(&HarbourError::Storm { step: 5 })
        ),
        _ => panic!("not the storm: {e:?}"),
    }
    // Stepped directly, the environment's own error needs no unboxing.
    harbour.reset(0)?;
    assert_eq!(
        harbour.step(&[0.0]).err(),
        Some(HarbourError::ActionCount {
            expected: TUGS,
            got: 1
        })
    );
    Ok(())
}

#[test]
fn the_guide_laws_own_error_comes_back() -> Result {
    // The tugs start 10 m from the harbour's centre.
    let small = AimAhead {
        lead: 5.0,
        radius: 5.0,
    };
    let mut agent = SkFacl::new(
        small,
        crew(3, TableLearner::new(3))?,
        RangeBearing,
        Closing::default(),
        7,
    );
    let e = evaluate(&mut agent, &mut Harbour::new(), 0, Mode::Greedy)
        .err()
        .ok_or("the law refuses outside the harbour")?;
    let outside = AimError::OutsideHarbour {
        x: 0.0,
        y: -10.0,
        radius: 5.0,
    };
    match &e {
        // DOWNCAST: GuideLaw::heading returns skfacl::apollonius::Error; the law's
        // own `AimError` comes back only as Error::Law's name and message.
        Error::Guide {
            agent: 0,
            source: GuideError::Law { law, message },
        } => {
            assert_eq!(*law, AimAhead::NAME);
            assert_eq!(*message, outside.to_string());
        }
        _ => panic!("not the law's refusal: {e:?}"),
    }
    // Asked directly, the law's own error needs no unboxing.
    let mut harbour = Harbour::new();
    let sight = harbour.reset(0)?;
    assert_eq!(small.aim(&sight.engagement(0)), Err(outside));
    Ok(())
}
