use super::StudyOptions;
use super::key::StudyKey;
use super::reading::eq25_readings;
use crate::Error;
use crate::sweep::Sweep;

#[test]
fn keys_read_back_and_follow_the_options() {
    let options = StudyOptions {
        checkpoints: vec![4, 6],
        seeds: 2,
    };
    let jobs = options.jobs().unwrap();
    assert_eq!(jobs.len(), 1 + 8 * 3 * 2);
    for job in &jobs {
        assert_eq!(job.key.to_string().parse::<StudyKey>(), Ok(job.key));
        if let Some(t) = job.spec.plan.training {
            // Trained to the last checkpoint, evaluated at every multiple of 2.
            assert_eq!((t.episodes, t.eval_every), (6, Some(2)));
        }
    }
    assert_eq!(
        jobs[1].key.to_string(),
        "eq25-corrected-exp-bonus-every-step-sk-facl-s0"
    );
    assert_eq!(
        eq25_readings()[7].name(),
        "printed/linear-bonus/episode-end"
    );
    assert!("eq25-corrected-sk-facl-s0".parse::<StudyKey>().is_err());
    let none = StudyOptions {
        checkpoints: vec![0],
        seeds: 1,
    };
    assert!(matches!(
        none.jobs(),
        Err(Error::InvalidOption {
            field: "checkpoints",
            ..
        })
    ));
}
