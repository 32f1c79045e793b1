//! Divergence detection and rejected transitions.

use skfacl_facl::{Action, Error, Facl, FaclParams, Learner, Quantity, Transition};
use skfacl_fuzzy::RuleGrid;

use crate::strategies::{assert_short_actor, bits};

fn fast() -> skfacl_facl::FaclValidParams {
    FaclParams::default()
        .with_critic_rate(0.9)
        .with_actor_rate(0.9)
        .with_gamma(1.0)
        .check()
        .unwrap()
}

#[test]
fn a_huge_reward_stops_learning_with_the_parameters_intact() {
    let mut facl = Facl::new(RuleGrid::uniform(&[(-1.0, 1.0); 2], 3).unwrap(), fast());
    let s = [0.3, -0.6];
    let action = Action {
        greedy: 0.0,
        explored: 0.5,
    };
    let transition = Transition::new(&s, action, 1e307, &s, false);
    let mut error = None;
    for _ in 0..1_000 {
        let (actor, critic) = (bits(facl.actor()), bits(facl.critic()));
        match facl.learn(&transition) {
            Ok(delta) => assert!(delta.is_finite()),
            Err(e) => {
                assert_eq!(
                    bits(facl.actor()),
                    actor,
                    "actor changed by a failed update"
                );
                assert_eq!(
                    bits(facl.critic()),
                    critic,
                    "critic changed by a failed update"
                );
                error = Some(e);
                break;
            }
        }
    }
    let error = error.expect("gamma = 1 and r = 1e307 must overflow");
    match &error {
        Error::Diverged {
            quantity,
            value,
            index,
        } => {
            assert!(!value.is_finite());
            match quantity {
                Quantity::TdError => assert_eq!(*index, None),
                Quantity::ActorConsequent | Quantity::CriticConsequent => assert!(index.is_some()),
                other => panic!("{other:?}"),
            }
        }
        other => panic!("{other:?}"),
    }
    assert!(error.to_string().contains("not applied"), "{error}");
    assert!(
        facl.actor()
            .iter()
            .chain(facl.critic())
            .all(|x| x.is_finite())
    );
    // Learning goes on from the intact parameters once the input is sane again.
    assert!(
        facl.learn(&Transition::new(&s, action, 0.0, &s, true))
            .is_ok()
    );
}

#[test]
fn an_overflowing_td_error_is_named() {
    let grid = RuleGrid::uniform(&[(-1.0, 1.0)], 3).unwrap();
    let mut facl = Facl::with_consequents(grid, fast(), &[0.0; 3], &[-1e308, 0.0, 1e308]).unwrap();
    // V(s) = -1e308 at s = -1, V(s') = 1e308 at s' = 1: delta = 3e308 overflows.
    let err = facl
        .learn(&Transition::new(
            &[-1.0],
            Action::greedy(0.0),
            1e308,
            &[1.0],
            false,
        ))
        .unwrap_err();
    match err {
        Error::Diverged {
            quantity: Quantity::TdError,
            index: None,
            value,
        } => assert_eq!(value, f64::INFINITY),
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("TD error"));
    assert_eq!(facl.critic(), &[-1e308, 0.0, 1e308]);
}

#[test]
fn non_finite_rewards_and_actions_are_rejected_before_anything_changes() {
    let mut facl = Facl::paper();
    let s = [1.0, 0.0, 0.0];
    for reward in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match facl.learn(&Transition::new(&s, Action::greedy(0.0), reward, &s, false)) {
            Err(Error::InvalidReward { value }) => assert_eq!(value.to_bits(), reward.to_bits()),
            other => panic!("{other:?}"),
        }
    }
    let bad = [
        (
            Action {
                greedy: f64::NAN,
                explored: 0.0,
            },
            "greedy",
        ),
        (
            Action {
                greedy: 0.0,
                explored: f64::INFINITY,
            },
            "explored",
        ),
        (
            Action {
                greedy: -f64::MAX,
                explored: f64::MAX,
            },
            "explored - greedy",
        ),
    ];
    for (action, field) in bad {
        match facl.learn(&Transition::new(&s, action, 1.0, &s, false)) {
            Err(Error::InvalidAction { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{other:?}"),
        }
    }
    assert!(facl.actor().iter().chain(facl.critic()).all(|&x| x == 0.0));
}

#[test]
fn consequents_are_checked_when_set() {
    let mut facl = Facl::paper();
    assert_short_actor(facl.set_actor(&[0.0; 26]));
    let mut critic = vec![0.5; 27];
    critic[4] = f64::NAN;
    match facl.set_critic(&critic) {
        Err(Error::NonFiniteConsequent {
            what: "critic",
            index: 4,
            value,
        }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    assert!(facl.critic().iter().all(|&x| x == 0.0));
}

#[test]
fn infinite_state_components_saturate() {
    let grid = RuleGrid::uniform(&[(-1.0, 1.0)], 3).unwrap();
    let mut facl = Facl::with_consequents(grid, fast(), &[1.0, 2.0, 3.0], &[0.0; 3]).unwrap();
    assert_eq!(facl.greedy(&[f64::INFINITY]).unwrap(), 3.0);
    assert_eq!(facl.greedy(&[f64::NEG_INFINITY]).unwrap(), 1.0);
    assert_eq!(facl.greedy(&[5.0]).unwrap(), 3.0);
}
