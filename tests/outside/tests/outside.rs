//! Every part of this crate trained and evaluated through the facade, and every
//! part's own error brought back and matched.

use skfacl::fuzzy::Error as FuzzyError;
use skfacl::prelude::*;
use skfacl::rand::SeedableRng;
use skfacl::rand_chacha::ChaCha8Rng;
use skfacl::sk::{
    Error, GuardParams, Mode, Report, SkFacl, TrainConfig, evaluate, train, train_guarded,
};
use skfacl_outside::aim::{AimAhead, AimError};
use skfacl_outside::crew::{Crew, CrewError, crew, fuzzy_seat};
use skfacl_outside::harbour::{Harbour, HarbourError, TUGS};
use skfacl_outside::ramp::{FisError, RampFis};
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

/// The crew of `crew(inputs, table)`, checked against the feature map.
fn crew_agent(inputs: usize, table: TableLearner) -> std::result::Result<CrewAgent, Error> {
    let team: Crew = crew(inputs, table).map_err(Error::InvalidFacl)?;
    SkFacl::try_new(aim(), team, RangeBearing, Closing::default(), 7)
}

fn mixed(table: TableLearner) -> Result<CrewAgent> {
    Ok(crew_agent(3, table)?)
}

#[test]
fn the_mixed_crew_trains_through_the_facade() -> Result {
    let mut harbour = Harbour::new();
    let mut agent = mixed(TableLearner::new(3))?;
    let before = evaluate(&mut agent, &mut harbour, 0, Mode::Greedy)?;
    let report = train(&mut agent, &mut harbour, &config(), |_| {})?;
    assert_eq!(report.curve.miss.len(), TUGS);
    for curve in &report.curve.miss {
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
            .miss)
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
    match e.learner_error::<CrewError>() {
        Some((1, CrewError::Table(TableError::Budget { updates: 25 }))) => {}
        _ => panic!("not the table seat's budget: {e:?}"),
    }
    assert_eq!(
        Report(&e).to_string(),
        "learner of agent 1: update budget of 25 spent"
    );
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
    let mut agent = SkFacl::try_new(aim(), learners, RangeBearing, Closing::default(), 3)?;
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
    let nan = [0.0, f64::NAN, 0.0];
    let not_a_number = FisError::NotANumber { index: 1 };
    assert_eq!(fis.highs(&nan), Err(not_a_number.clone()));
    // Fired through the trait, the system's own error comes back typed.
    let e = fis.fire(&nan, &mut firing).err().ok_or("NaN is refused")?;
    assert_eq!(e.custom_ref::<FisError>(), Some(&not_a_number));
    // Inside the facade's learner too, in the learner's error.
    let mut facl = fuzzy_seat(3)?;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let e = facl.act(&nan, &mut rng).err().ok_or("NaN is refused")?;
    assert_eq!(
        e.fuzzy().and_then(FuzzyError::custom_ref::<FisError>),
        Some(&not_a_number)
    );
    assert!(facl.act(&[0.2, 0.1, -0.3], &mut rng)?.explored.is_finite());
    Ok(())
}

#[test]
fn the_fuzzy_systems_own_error_comes_back_from_the_trainer() -> Result {
    // Two inputs for three features: unchecked, the system refuses the first state.
    let seats = vec![fuzzy_seat(2)?; TUGS];
    let mut agent = SkFacl::new(aim(), seats.clone(), RangeBearing, Closing::default(), 7);
    let e = evaluate(&mut agent, &mut Harbour::new(), 0, Mode::Greedy)
        .err()
        .ok_or("two inputs cannot read three features")?;
    assert_eq!(
        e.learner_error::<FisError>(),
        Some((
            0,
            &FisError::Arity {
                expected: 2,
                got: 3
            }
        ))
    );
    assert_eq!(
        Report(&e).to_string(),
        "learner of agent 0: state could not be fuzzified: expected 2 inputs, got 3"
    );
    // In the crew, the fuzzy seat's error is the crew's, and the system's inside it.
    let team: Crew = crew(2, TableLearner::new(3))?;
    let mut agent = SkFacl::new(aim(), team, RangeBearing, Closing::default(), 7);
    let e = evaluate(&mut agent, &mut Harbour::new(), 0, Mode::Greedy)
        .err()
        .ok_or("two inputs cannot read three features")?;
    match e.learner_error::<CrewError>() {
        Some((0, CrewError::Fuzzy(seat))) => assert_eq!(
            seat.fuzzy().and_then(FuzzyError::custom_ref::<FisError>),
            Some(&FisError::Arity {
                expected: 2,
                got: 3
            })
        ),
        _ => panic!("not the fuzzy seat's system: {e:?}"),
    }
    // Checked, the composition refuses it before any episode.
    let e = SkFacl::try_new(aim(), seats, RangeBearing, Closing::default(), 7)
        .err()
        .ok_or("two inputs cannot read three features")?;
    assert!(
        matches!(
            e,
            Error::DimensionMismatch {
                agent: 0,
                features: 3,
                learner: 2
            }
        ),
        "{e:?}"
    );
    Ok(())
}

#[test]
fn a_crew_that_cannot_read_the_features_is_refused() {
    // Each seat tells its input count through the box: the fuzzy seat's, then the
    // table seat's, is refused.
    for (inputs, table, agent, learner) in [(2, 3, 0, 2), (3, 4, 1, 4)] {
        match crew_agent(inputs, TableLearner::new(table)) {
            Err(Error::DimensionMismatch {
                agent: who,
                features: 3,
                learner: reads,
            }) => assert_eq!((who, reads), (agent, learner)),
            Err(e) => panic!("not a dimension mismatch: {e:?}"),
            Ok(_) => panic!("a crew of {inputs} and {table} inputs was accepted"),
        }
    }
}

#[test]
fn the_mixed_crew_is_guarded_through_its_saved_state() -> Result {
    let guard = GuardParams {
        every: 10,
        episodes: 2,
        ..GuardParams::default()
    };
    let mut plain = mixed(TableLearner::new(3))?;
    let unguarded = train(&mut plain, &mut Harbour::new(), &config(), |_| {})?;
    let mut agent = mixed(TableLearner::new(3))?;
    let (report, decision) =
        train_guarded(&mut agent, &mut Harbour::new(), &config(), &guard, |_| {})?;
    // The guard validates on its own streams: training is the unguarded one.
    assert_eq!(report, unguarded);
    for tug in 0..TUGS {
        let trained = plain.learner(tug).and_then(|l| l.state());
        assert_eq!(decision.trained.get(tug), trained.as_ref());
        let (deployed, reference) = (decision.deployed[tug], decision.reference[tug]);
        assert!(deployed.0 <= reference.0 && deployed.1 <= reference.1);
    }
    assert_eq!(decision.checks.len(), EPISODES / 10);
    Ok(())
}

#[test]
fn the_environments_own_error_comes_back() -> Result {
    let mut harbour = Harbour::new().with_storm_at(5);
    let mut agent = mixed(TableLearner::new(3))?;
    let e = train(&mut agent, &mut harbour, &config(), |_| {})
        .err()
        .ok_or("the storm stops training")?;
    assert_eq!(
        e.environment_error::<HarbourError>(),
        Some(&HarbourError::Storm { step: 5 })
    );
    assert_eq!(
        Report(&e).to_string(),
        "environment: a storm closed the harbour at step 5"
    );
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
    let mut agent = SkFacl::try_new(
        small,
        crew(3, TableLearner::new(3))?,
        RangeBearing,
        Closing::default(),
        7,
    )?;
    let e = evaluate(&mut agent, &mut Harbour::new(), 0, Mode::Greedy)
        .err()
        .ok_or("the law refuses outside the harbour")?;
    let outside = AimError::OutsideHarbour {
        x: 0.0,
        y: -10.0,
        radius: 5.0,
    };
    assert_eq!(e.guide_error::<AimError>(), Some((0, &outside)));
    assert_eq!(
        Report(&e).to_string(),
        "guide law, agent 0: tug at (0, -10) is outside the harbour (radius 5 m)"
    );
    // Asked directly, the law's own error needs no unboxing.
    let mut harbour = Harbour::new();
    let sight = harbour.reset(0)?;
    assert_eq!(small.aim(&sight.engagement(0)), Err(outside));
    Ok(())
}
