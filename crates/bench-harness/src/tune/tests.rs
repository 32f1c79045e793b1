use super::ablation::{AblationKey, AblationOptions};
use super::score::{PursuerScore, SeedScore, candidate_result};
use super::search::{TuneKey, best};
use super::{TuneOptions, TuneResult};
use crate::sweep::Sweep;
use sk_facl::{LearningConfig, Method};
use skfacl_pursuit_game::Scenario;

fn options() -> TuneOptions {
    TuneOptions {
        methods: vec![Method::SkFacl, Method::Facl(sk_facl::FaclBase::Absolute)],
        trials: 2,
        episodes: 40,
        seeds: 2,
        seed: 0,
        scenario: Scenario::case2(),
    }
}

#[test]
fn keys_read_back_and_every_candidate_gets_every_seed() {
    let jobs = options().jobs().unwrap();
    assert_eq!(jobs.len(), 2 * 4 * 2);
    for job in &jobs {
        assert_eq!(job.key.to_string().parse::<TuneKey>(), Ok(job.key));
        let t = job.spec.plan.training.unwrap();
        assert_eq!((t.episodes, t.eval_every), (40, Some(2)));
    }
    assert_eq!(jobs[3].key.to_string(), "tune-sk-facl-c1-s1");
    let ablation = AblationOptions {
        episodes: 5,
        seeds: 1,
        scenario: Scenario::case2(),
    };
    for job in ablation.jobs().unwrap() {
        assert_eq!(job.key.to_string().parse::<AblationKey>(), Ok(job.key));
    }
    assert!("tune-kc-c1".parse::<TuneKey>().is_err());
    assert!("ablation-1-s01".parse::<AblationKey>().is_err());
}

#[test]
fn a_diverged_seed_scores_infinity_and_reads_back_from_json() {
    let finished = SeedScore::Finished {
        pursuers: vec![
            PursuerScore {
                min_distance: 2.0,
                min_distance_exact: 1.0,
                worst_tail: 4.0,
            },
            PursuerScore {
                min_distance: 6.0,
                min_distance_exact: 3.0,
                worst_tail: 8.0,
            },
        ],
    };
    let config = LearningConfig::project_default();
    let r = candidate_result(Method::SkFacl, 1, config, [&finished]);
    assert_eq!(
        (r.score, r.mean_final, r.mean_final_exact, r.worst_final),
        (6.0, 4.0, 2.0, 6.0)
    );
    let diverged = SeedScore::Diverged {
        reason: "diverged".into(),
    };
    let bad = candidate_result(Method::SkFacl, 2, config, [&finished, &diverged]);
    assert!(bad.score.is_infinite() && bad.score > 0.0);
    let json = serde_json::to_string(&[&r, &bad]).unwrap();
    assert!(json.contains("\"score\":null"), "{json}");
    let back: Vec<TuneResult> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, vec![r.clone(), bad.clone()]);
    assert_eq!(best(&back, Method::SkFacl), Some(&r));
    assert_eq!(best(&back, Method::KnowledgeControl), None);
}
