//! Trains FACL on the paper's 3 x 3 grid for a toy heading-correction task, prints
//! the actor as a rule table and round-trips it through a policy file.
//!
//! The state is `(distance, angle difference, angle rate)` as in the paper; the best
//! correction is `-0.5 * angle` (turn half-way towards the target), scored
//! `-(a' - best)^2`, so the learned consequents should read as "positive angle ->
//! negative correction".
//!
//! ```text
//! cargo run -p skfacl-facl --example rule_table [policy.json]
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclParams, Learner, Transition};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = FaclParams::default()
        .with_critic_rate(0.2)
        .with_actor_rate(0.1)
        .with_sigma(0.1)
        .check()?;
    let mut facl = Facl::new(Facl::paper_grid(), params);
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let random_state = |rng: &mut ChaCha8Rng| {
        [
            rng.random_range(-12.0..12.0),
            rng.random_range(-1.2..1.2),
            rng.random_range(-1.2..1.2),
        ]
    };
    let mut state = random_state(&mut rng);
    for _ in 0..200_000 {
        let action = facl.act(&state, &mut rng)?;
        let best = -0.5 * state[1];
        let miss = action.explored - best;
        let reward = -miss * miss;
        let next = random_state(&mut rng);
        facl.learn(&Transition::new(&state, action, reward, &next, false))?;
        state = next;
    }
    println!(
        "FACL on the paper's 27-rule grid after 200000 steps of the toy task (critic rate \
         0.2, actor rate 0.1, sigma 0.1; not the pursuit game's configuration). The best \
         correction is -0.5 x angle, so a positive angle should read as a negative \
         consequent:"
    );
    print!("{}", facl.rule_table());

    let path = match std::env::args().nth(1) {
        Some(path) => std::path::PathBuf::from(path),
        None => std::env::temp_dir().join("skfacl-facl-example-policy.json"),
    };
    facl.save(&path)?;
    let loaded = Facl::load_expecting(&path, &Facl::paper_grid(), None)?;
    assert_eq!(loaded.actor(), facl.actor());
    println!("saved and reloaded {}", path.display());
    Ok(())
}
