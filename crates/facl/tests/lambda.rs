//! FACL(lambda): against `Facl` at `gamma lambda = 0` (bit for bit), against a dense
//! second derivation of the trace equations, on a delayed-reward task that one-step
//! FACL does not learn in the same budget, determinism, bad inputs and policy files.

use approx::assert_relative_eq;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{
    Action, Error, Facl, FaclLambdaParams, FaclParams, FaclValidParams, Learner, TraceKind,
    Transition,
};
use skfacl_fuzzy::{FuzzyInference, RuleGrid};

use crate::strategies::{Setup, bits, consequent_bits, params, setup};

fn trace_kind() -> impl Strategy<Value = TraceKind> {
    prop_oneof![Just(TraceKind::Accumulating), Just(TraceKind::Replacing)]
}

/// Any kind, `None` (one-step FACL) included.
fn any_trace_kind() -> impl Strategy<Value = TraceKind> {
    prop_oneof![Just(TraceKind::None), trace_kind()]
}

/// `one_step` with traces.
fn traced(one_step: FaclValidParams, lambda: f64, trace: TraceKind) -> FaclValidParams {
    one_step
        .params()
        .with_lambda(lambda)
        .with_trace(trace)
        .check()
        .unwrap()
}

/// A random state of `k` components: mostly inside the strategies' partitions, some
/// outside (saturated).
fn random_state(rng: &mut ChaCha8Rng, k: usize) -> Vec<f64> {
    (0..k).map(|_| rng.random_range(-8.0..16.0)).collect()
}

/// Drives `learner` through `steps` random transitions (a terminal one now and
/// then, with a new episode after it) and returns the TD errors' bits.
fn drive<L: Learner>(learner: &mut L, k: usize, seed: u64, steps: usize) -> Vec<u64>
where
    L::Error: std::fmt::Debug,
{
    let mut world = ChaCha8Rng::seed_from_u64(seed);
    let mut policy = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let mut s = random_state(&mut world, k);
    let mut deltas = Vec::with_capacity(steps);
    for _ in 0..steps {
        let next = random_state(&mut world, k);
        let terminal = world.random_bool(0.1);
        let action = learner.act(&s, &mut policy).unwrap();
        let reward = world.random_range(-2.0..2.0);
        let delta = learner
            .learn(&Transition::new(&s, action, reward, &next, terminal))
            .unwrap();
        deltas.push(delta.to_bits());
        if terminal {
            learner.start_episode();
            s = random_state(&mut world, k);
        } else {
            s = next;
        }
    }
    deltas
}

/// The trace equations written out densely over every rule, with no active set,
/// cut-off or one-step special case: the second derivation the learner is checked
/// against.
struct Dense {
    grid: RuleGrid,
    params: FaclValidParams,
    actor: Vec<f64>,
    critic: Vec<f64>,
    actor_trace: Vec<f64>,
    critic_trace: Vec<f64>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Dense {
    fn learn(&mut self, t: &Transition<'_>) -> f64 {
        let p = self.params;
        let phi = self.grid.fire_dense(t.state).unwrap();
        let v_next = if t.terminal {
            0.0
        } else {
            dot(&self.grid.fire_dense(t.next_state).unwrap(), &self.critic)
        };
        let delta = t.reward + p.gamma() * v_next - dot(&phi, &self.critic);
        let eps = t.action.exploration();
        let d = self.params.gamma() * self.params.lambda();
        for (l, &phi) in phi.iter().enumerate() {
            let (zc, za) = (&mut self.critic_trace[l], &mut self.actor_trace[l]);
            match self.params.trace() {
                TraceKind::None => {
                    *zc = phi;
                    *za = eps * phi;
                }
                TraceKind::Accumulating => {
                    *zc = d * *zc + phi;
                    *za = d * *za + eps * phi;
                }
                TraceKind::Replacing => {
                    if phi > 0.0 && phi >= d * *zc {
                        *zc = phi;
                        *za = eps * phi;
                    } else {
                        *zc *= d;
                        *za *= d;
                    }
                }
            }
            self.critic[l] += p.critic_rate() * delta * *zc;
            self.actor[l] += p.actor_rate() * delta * *za;
        }
        if t.terminal {
            self.clear();
        }
        delta
    }

    fn clear(&mut self) {
        self.actor_trace.iter_mut().for_each(|z| *z = 0.0);
        self.critic_trace.iter_mut().for_each(|z| *z = 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// `gamma lambda = 0` (either factor zero) is one-step FACL, bit for bit: the
    /// same TD errors and the same consequents after the same random transitions.
    #[test]
    fn zero_decay_is_facl_bit_for_bit(
        setup in setup(),
        one_step in params(),
        trace in trace_kind(),
        zero_gamma in any::<bool>(),
        lambda in 0.0..=1.0f64,
        seed in any::<u64>(),
    ) {
        let (one_step, lambda) = if zero_gamma {
            (FaclParams { gamma: 0.0, ..*one_step.params() }.check().unwrap(), lambda)
        } else {
            (one_step, 0.0)
        };
        let k = setup.grid.num_inputs();
        let mut facl = setup.learner(one_step);
        let mut traced = setup.learner(traced(one_step, lambda, trace));
        let a = drive(&mut facl, k, seed, 40);
        let b = drive(&mut traced, k, seed, 40);
        prop_assert_eq!(a, b);
        prop_assert_eq!(consequent_bits(&facl), consequent_bits(&traced));
    }

    /// Forty random steps (with episode ends) agree with the dense equations.
    #[test]
    fn steps_match_the_dense_trace_equations(
        setup in setup(),
        one_step in params(),
        trace in any_trace_kind(),
        lambda in 0.0..=1.0f64,
        seed in any::<u64>(),
    ) {
        let params = traced(one_step, lambda, trace);
        let mut traced = setup.learner(params);
        let Setup { grid, actor, critic, .. } = setup;
        let k = grid.num_inputs();
        let rules = grid.num_rules();
        let mut dense = Dense {
            grid,
            params,
            actor,
            critic,
            actor_trace: vec![0.0; rules],
            critic_trace: vec![0.0; rules],
        };
        let mut world = ChaCha8Rng::seed_from_u64(seed);
        let mut s = random_state(&mut world, k);
        for _ in 0..40 {
            let next = random_state(&mut world, k);
            let terminal = world.random_bool(0.1);
            let greedy = world.random_range(-1.0..1.0);
            let action = Action { greedy, explored: greedy + world.random_range(-0.5..0.5) };
            let reward = world.random_range(-2.0..2.0);
            let t = Transition::new(&s, action, reward, &next, terminal);
            let got = traced.learn(&t).unwrap();
            let want = dense.learn(&t);
            assert_relative_eq!(got, want, epsilon = 1e-9, max_relative = 1e-9);
            s = if terminal { random_state(&mut world, k) } else { next };
        }
        let (actor_traces, critic_traces) = (traced.actor_traces(), traced.critic_traces());
        if trace == TraceKind::None {
            // One-step FACL keeps no traces: the dense ones are just the last step's
            // gradients.
            prop_assert!(actor_traces.iter().chain(&critic_traces).all(|&z| z == 0.0));
            dense.clear();
        }
        for (got, want) in [
            (traced.actor(), &dense.actor[..]),
            (traced.critic(), &dense.critic[..]),
            (&actor_traces[..], &dense.actor_trace[..]),
            (&critic_traces[..], &dense.critic_trace[..]),
        ] {
            for (g, w) in got.iter().zip(want.iter()) {
                assert_relative_eq!(*g, *w, epsilon = 1e-9, max_relative = 1e-9);
            }
        }
    }
}

// --- A delayed reward --------------------------------------------------------------

/// Steps per episode.
const STEPS: usize = 20;
/// The mean action the terminal reward asks for.
const TARGET: f64 = 0.5;
/// "Converged": the greedy episode's mean action within this of `TARGET`. The
/// untrained actor (all zero) is `TARGET` = 0.5 away.
const TOLERANCE: f64 = 0.05;

/// A Markov task whose only reward comes at the end: the state is (time, position),
/// `tau = t / T` and `x_t = (a'_0 + ... + a'_{t-1}) / T`, so the terminal reward
/// `-|x_T - TARGET|` judges the mean of all `T = 20` actions. One-step FACL can only
/// credit an early action once its critic has learned how `V` rises with `x` at
/// every time; the traces carry the final TD error straight back to every action.
struct Delayed {
    x: f64,
    t: usize,
}

impl Delayed {
    fn grid() -> RuleGrid {
        RuleGrid::uniform(&[(0.0, 1.0), (-1.0, 1.0)], 3).unwrap()
    }

    fn state(&self) -> [f64; 2] {
        [self.t as f64 / STEPS as f64, self.x]
    }

    fn episode<L: Learner>(learner: &mut L, rng: &mut ChaCha8Rng)
    where
        L::Error: std::fmt::Debug,
    {
        learner.start_episode();
        let mut task = Delayed { x: 0.0, t: 0 };
        while task.t < STEPS {
            let s = task.state();
            let action = learner.act(&s, rng).unwrap();
            task.x += action.explored / STEPS as f64;
            task.t += 1;
            let terminal = task.t == STEPS;
            let reward = if terminal {
                -(task.x - TARGET).abs()
            } else {
                0.0
            };
            learner
                .learn(&Transition::new(
                    &s,
                    action,
                    reward,
                    &task.state(),
                    terminal,
                ))
                .unwrap();
        }
    }

    /// `|x_T - TARGET|` for the greedy policy (no exploration).
    fn greedy_error(facl: &Facl) -> f64 {
        let mut facl = facl.clone();
        let mut task = Delayed { x: 0.0, t: 0 };
        while task.t < STEPS {
            task.x += facl.greedy(&task.state()).unwrap() / STEPS as f64;
            task.t += 1;
        }
        (task.x - TARGET).abs()
    }
}

/// Rates and exploration of the delayed task; `gamma = 1` (an episodic task with
/// one reward), so the only difference between the learners below is `lambda`.
fn delayed_params(lambda: f64, trace: TraceKind) -> FaclValidParams {
    FaclLambdaParams::default()
        .with_facl(
            FaclParams::default()
                .with_critic_rate(0.2)
                .with_actor_rate(0.2)
                .with_sigma(0.2)
                .with_gamma(1.0),
        )
        .with_lambda(lambda)
        .with_trace(trace)
        .check()
        .unwrap()
}

fn train_delayed(params: FaclValidParams, seed: u64, episodes: usize) -> f64 {
    let mut learner = Facl::new(Delayed::grid(), params);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..episodes {
        Delayed::episode(&mut learner, &mut rng);
    }
    Delayed::greedy_error(&learner)
}

/// Measured at 500 episodes (10,000 steps), seeds 0..8: lambda = 0.95 within
/// 0.002–0.013, one-step (lambda = 0) 0.145–0.94 away. The bounds leave about a
/// factor 3 on either side.
#[test]
fn traces_learn_a_delayed_reward_that_one_step_facl_does_not_in_the_same_budget() {
    let episodes = 500;
    for seed in 0..6 {
        let with_traces = train_delayed(
            delayed_params(0.95, TraceKind::Accumulating),
            seed,
            episodes,
        );
        let one_step = train_delayed(delayed_params(0.0, TraceKind::Accumulating), seed, episodes);
        assert!(
            with_traces < TOLERANCE,
            "seed {seed}: FACL(0.95) misses the target by {with_traces}"
        );
        assert!(
            one_step > TOLERANCE,
            "seed {seed}: one-step FACL already within {one_step}: the task is too easy"
        );
    }
}

/// Replacing traces learn the same task, more slowly: the states change slowly, so a
/// rule fires for many steps in a row and keeps only the exploration of its latest
/// dominant visit. Measured at 2,000 episodes, lambda = 0.95, seeds 0..6: 0.021–0.029;
/// at 500 episodes still 0.26–0.34.
#[test]
fn replacing_traces_learn_the_delayed_reward_too() {
    for seed in 0..6 {
        let error = train_delayed(delayed_params(0.95, TraceKind::Replacing), seed, 2_000);
        assert!(error < 2.0 * TOLERANCE, "seed {seed}: misses by {error}");
    }
}

#[test]
fn the_delayed_task_starts_far_from_the_target() {
    // The bound above is not met by doing nothing: the zero actor is 0.5 away, and a
    // few episodes do not get close.
    let params = delayed_params(0.95, TraceKind::Accumulating);
    assert_eq!(
        Delayed::greedy_error(&Facl::new(Delayed::grid(), params)),
        TARGET
    );
    assert!(train_delayed(params, 0, 20) > 4.0 * TOLERANCE);
}

// --- Determinism, inputs, policy files ----------------------------------------------

fn paper_lambda(trace: TraceKind) -> Facl {
    let params = FaclLambdaParams::default()
        .with_facl(
            FaclParams::default()
                .with_critic_rate(0.05)
                .with_actor_rate(0.05)
                .with_sigma(0.1)
                .with_gamma(0.99),
        )
        .with_lambda(0.9)
        .with_trace(trace)
        .check()
        .unwrap();
    Facl::new(Facl::paper_grid(), params)
}

/// A smooth closing-in trajectory on the paper's grid; episodes of 50 steps.
fn drive_paper(learner: &mut Facl, seed: u64, steps: usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = [9.0, 0.5, -0.3];
    for i in 0..steps {
        let action = learner.act(&s, &mut rng).unwrap();
        let next = [
            s[0] - 0.4,
            s[1] + 0.1 * action.explored,
            action.explored - s[1],
        ];
        let terminal = i % 50 == 49;
        let reward = if terminal { -s[1].abs() } else { 0.0 };
        learner
            .learn(&Transition::new(&s, action, reward, &next, terminal))
            .unwrap();
        s = if terminal { [9.0, 0.5, -0.3] } else { next };
    }
}

#[test]
fn same_seed_same_bits_other_seed_other_bits() {
    for trace in [TraceKind::Accumulating, TraceKind::Replacing] {
        let mut runs: Vec<Facl> = (0..3).map(|_| paper_lambda(trace)).collect();
        for (run, seed) in runs.iter_mut().zip([11, 11, 12]) {
            drive_paper(run, seed, 1_000);
        }
        assert_eq!(bits(runs[0].actor()), bits(runs[1].actor()));
        assert_eq!(bits(runs[0].critic()), bits(runs[1].critic()));
        assert_eq!(bits(&runs[0].actor_traces()), bits(&runs[1].actor_traces()));
        assert_ne!(bits(runs[0].actor()), bits(runs[2].actor()));
    }
}

#[test]
fn accumulating_and_replacing_differ_once_rules_are_revisited() {
    let mut accumulating = paper_lambda(TraceKind::Accumulating);
    let mut replacing = paper_lambda(TraceKind::Replacing);
    drive_paper(&mut accumulating, 3, 200);
    drive_paper(&mut replacing, 3, 200);
    assert_ne!(bits(accumulating.critic()), bits(replacing.critic()));
    // Max replacing never lets a critic trace exceed the strongest firing (<= 1).
    drive_paper(&mut replacing, 4, 30);
    assert!(
        replacing
            .critic_traces()
            .iter()
            .all(|&z| (0.0..=1.0).contains(&z))
    );
    drive_paper(&mut accumulating, 4, 30);
    assert!(accumulating.critic_traces().iter().any(|&z| z > 1.0));
}

#[test]
fn bad_transitions_are_rejected_and_change_nothing() {
    let mut learner = paper_lambda(TraceKind::Accumulating);
    drive_paper(&mut learner, 5, 30);
    let snapshot = |l: &Facl| {
        (
            bits(l.actor()),
            bits(l.critic()),
            bits(&l.actor_traces()),
            bits(&l.critic_traces()),
        )
    };
    let before = snapshot(&learner);
    let s = [1.0, 0.1, 0.0];
    let ok = Action::greedy(0.1);
    let cases: [(Transition<'_>, &str); 5] = [
        (
            Transition::new(&[f64::NAN, 0.0, 0.0], ok, 0.0, &s, false),
            "state",
        ),
        (
            Transition::new(&s, ok, 0.0, &[0.0, f64::NAN, 0.0], false),
            "next_state",
        ),
        (Transition::new(&s, ok, f64::NAN, &s, false), "reward"),
        (
            Transition::new(
                &s,
                Action {
                    greedy: 0.0,
                    explored: f64::INFINITY,
                },
                0.0,
                &s,
                false,
            ),
            "explored",
        ),
        (
            Transition::new(
                &s,
                Action {
                    greedy: -f64::MAX,
                    explored: f64::MAX,
                },
                0.0,
                &s,
                false,
            ),
            "explored - greedy",
        ),
    ];
    for (t, what) in cases {
        let err = learner.learn(&t).unwrap_err();
        let matches = match &err {
            Error::State { which, .. } => *which == what,
            Error::InvalidReward { value } => what == "reward" && value.is_nan(),
            Error::InvalidAction { field, .. } => *field == what,
            _ => false,
        };
        assert!(matches, "{what}: {err:?}");
        assert_eq!(snapshot(&learner), before, "{what} changed the learner");
    }
}

#[test]
fn a_saved_policy_continues_bit_for_bit_after_an_episode_boundary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("policy.json");
    let mut learner = paper_lambda(TraceKind::Accumulating);
    drive_paper(&mut learner, 8, 100);
    learner.start_episode();
    learner.save(&path).unwrap();
    // The trace settings are stored with the other hyperparameters.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(json["params"]["trace"], "accumulating");
    assert_eq!(json["params"]["lambda"], 0.9);

    let mut resumed = Facl::load_expecting(&path, &Facl::paper_grid(), None).unwrap();
    assert_eq!(bits(resumed.actor()), bits(learner.actor()));
    assert_eq!(resumed.params(), learner.params());
    drive_paper(&mut learner, 9, 300);
    drive_paper(&mut resumed, 9, 300);
    assert_eq!(bits(resumed.actor()), bits(learner.actor()));
    assert_eq!(bits(resumed.critic()), bits(learner.critic()));
    assert_eq!(resumed.rule_table(), learner.rule_table());
}

#[test]
fn traces_can_be_switched_on_for_a_trained_learner() {
    let mut learner = Facl::with_consequents(
        Facl::paper_grid(),
        FaclValidParams::default(),
        &[0.25; 27],
        &[1.0; 27],
    )
    .unwrap();
    let params = FaclLambdaParams::default()
        .with_facl(FaclParams::default().with_sigma(0.3))
        .with_lambda(0.7)
        .check()
        .unwrap();
    learner.set_params(params);
    assert_eq!(learner.params(), &params);
    assert_eq!(learner.params().trace(), TraceKind::Accumulating);
    assert_eq!(learner.actor(), &[0.25; 27]);
    assert_eq!(learner.greedy(&[0.0, 0.0, 0.0]).unwrap(), 0.25);
    assert_eq!(learner.value(&[5.0, 0.5, -0.5]).unwrap(), 1.0);
    assert!(learner.critic_traces().iter().all(|&z| z == 0.0));
    drive_paper(&mut learner, 2, 10);
    assert!(learner.live_traces() > 0);
    let annealed = FaclParams::default()
        .with_sigma(0.0)
        .with_lambda(0.7)
        .with_trace(TraceKind::Replacing)
        .check()
        .unwrap();
    learner.set_params(annealed);
    assert_eq!(learner.params().sigma(), 0.0);
    assert_eq!(learner.live_traces(), 0);
    let (_, actor, _) = learner.into_parts();
    assert_eq!(actor.len(), 27);
}
