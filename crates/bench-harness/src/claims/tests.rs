use super::ClaimsOptions;
use super::key::ClaimsKey;
use super::result::Generalisation;
use crate::Error;
use crate::sweep::Sweep;
use sk_facl::{FaclBase, Method};

#[test]
fn keys_read_back_and_the_job_list_follows_the_options() {
    let options = ClaimsOptions {
        seeds: 2,
        episodes: 10,
        long_episodes: 20,
        eval_every: 5,
        held_out: 3,
        ..ClaimsOptions::full()
    };
    let jobs = options.jobs().unwrap();
    assert_eq!(jobs.len(), 2 + 2 * 4 + 4);
    for job in &jobs {
        assert_eq!(job.key.to_string().parse::<ClaimsKey>(), Ok(job.key));
    }
    assert_eq!(jobs[3].key.to_string(), "claims-acceleration-facl-los-s0");
    let last = &jobs[jobs.len() - 1].spec;
    assert_eq!(last.plan.evaluations, vec![1_000_000, 1_000_001, 1_000_002]);
    assert!("claims-stability-facl-los-s0".parse::<ClaimsKey>().is_err());
    let bad = ClaimsOptions {
        eval_every: 3,
        ..options
    };
    assert!(matches!(
        bad.jobs(),
        Err(Error::InvalidOption {
            field: "eval_every",
            ..
        })
    ));
}

#[test]
fn generalisation_reads_back_from_its_json_array() {
    let g = Generalisation {
        method: Method::Facl(FaclBase::Absolute),
        mean: 1.5,
        worst: 3.0,
        mean_exact: 0.5,
        worst_exact: 1.0,
    };
    let json = serde_json::to_string(&g).unwrap();
    assert_eq!(json, r#"["facl-abs",1.5,3.0,0.5,1.0]"#);
    assert_eq!(serde_json::from_str::<Generalisation>(&json).unwrap(), g);
}
