//! Invariants: partition of unity, sparsity, convexity, sparse = dense, continuity.

use crate::strategies::{finite_input, grid_and_inputs, partition};
use proptest::prelude::*;
use skfacl_fuzzy::{FuzzyInference, RuleGrid};

proptest! {
    #[test]
    fn memberships_form_a_partition_of_unity(p in partition(), x in finite_input()) {
        let mu = p.memberships(x).expect("finite input");
        let total: f64 = mu.iter().sum();
        prop_assert!((total - 1.0).abs() <= 1e-12, "sum = {total}");
        prop_assert!(mu.iter().filter(|&&m| m != 0.0).count() <= 2);
        prop_assert!(mu.iter().all(|&m| (0.0..=1.0).contains(&m)));
    }

    #[test]
    fn active_sets_agree_with_the_triangles(p in partition(), x in -60.0..60.0f64) {
        // The fast lookup and the explicit triangle functions are two derivations.
        let mu = p.memberships(x).expect("finite input");
        for (i, &m) in mu.iter().enumerate() {
            let t = p.triangle(i).expect("in range").membership(x);
            prop_assert!((t - m).abs() <= 1e-9, "set {i}: triangle {t}, partition {m}");
        }
    }

    #[test]
    fn out_of_range_inputs_saturate_to_the_nearest_set(p in partition(), d in 0.0..1e6f64) {
        let below = p.memberships(p.lo() - d).expect("finite");
        let above = p.memberships(p.hi() + d).expect("finite");
        prop_assert_eq!(below[0], 1.0);
        prop_assert_eq!(above[p.len() - 1], 1.0);
    }

    #[test]
    fn fired_strengths_sum_to_one_and_are_sparse((grid, x) in grid_and_inputs()) {
        let mut firing = grid.new_firing();
        grid.fire(&x, &mut firing).expect("valid inputs");
        let total: f64 = firing.rules().iter().map(|&(_, s)| s).sum();
        prop_assert!((total - 1.0).abs() <= 1e-12, "sum = {total}");
        prop_assert!(firing.len() <= 1 << grid.num_inputs());
        prop_assert!(firing.len() <= grid.max_fired());
        let mut seen: Vec<usize> = firing.rules().iter().map(|&(l, _)| l).collect();
        seen.sort_unstable();
        seen.dedup();
        prop_assert_eq!(seen.len(), firing.len(), "a rule fired twice");
    }

    #[test]
    fn sparse_firing_equals_the_dense_reference((grid, x) in grid_and_inputs()) {
        let mut firing = grid.new_firing();
        grid.fire(&x, &mut firing).expect("valid inputs");
        let dense = grid.fire_dense(&x).expect("valid inputs");
        let mut sparse = vec![0.0; grid.num_rules()];
        for &(l, s) in firing.rules() {
            sparse[l] += s;
        }
        for (l, (a, b)) in sparse.iter().zip(&dense).enumerate() {
            prop_assert!((a - b).abs() <= 1e-12, "rule {l}: sparse {a}, dense {b}");
        }
    }

    #[test]
    fn tsk_output_is_a_convex_combination(
        (grid, x) in grid_and_inputs(),
        seed in any::<u64>(),
    ) {
        let w: Vec<f64> = (0..grid.num_rules())
            .map(|l| ((l as u64).wrapping_mul(seed | 1) % 1000) as f64 / 100.0 - 5.0)
            .collect();
        let mut firing = grid.new_firing();
        grid.fire(&x, &mut firing).expect("valid inputs");
        let y = firing.output(&w).expect("right length");
        let lo = w.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        prop_assert!(y >= lo - 1e-9 && y <= hi + 1e-9, "{lo} <= {y} <= {hi}");
    }

    #[test]
    fn firing_is_continuous(
        (grid, x) in grid_and_inputs(),
        input in 0usize..5,
        h in -1e-7..1e-7f64,
    ) {
        let input = input % grid.num_inputs();
        let mut y = x.clone();
        y[input] += h;
        let a = grid.fire_dense(&x).expect("valid");
        let b = grid.fire_dense(&y).expect("valid");
        // Memberships are Lipschitz with constant 1 / (smallest gap between peaks).
        let gap = grid.inputs()[input]
            .peaks()
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let bound = 2.0 * h.abs() / gap + 1e-12;
        for (l, (p, q)) in a.iter().zip(&b).enumerate() {
            prop_assert!((p - q).abs() <= bound, "rule {l}: {p} vs {q}, bound {bound}");
        }
    }

    #[test]
    fn rule_index_and_sets_are_inverse((grid, _x) in grid_and_inputs(), pick in any::<usize>()) {
        let rule = pick % grid.num_rules();
        let sets = grid.rule_sets(rule).expect("in range");
        prop_assert_eq!(grid.rule_index(&sets).expect("in range"), rule);
        prop_assert_eq!(grid.rule_labels(rule).expect("in range").len(), grid.num_inputs());
    }
}

#[test]
fn firing_buffer_does_not_grow_after_creation() {
    let grid = RuleGrid::uniform(&[(-1.0, 1.0); 4], 5).expect("valid");
    let mut firing = grid.new_firing();
    let capacity = firing.rules().as_ptr();
    for i in 0..100 {
        let x = f64::from(i) / 50.0 - 1.0;
        grid.fire(&[x, -x, x * 0.3, 0.7], &mut firing)
            .expect("valid");
    }
    // Same backing storage: the buffer was never reallocated.
    assert_eq!(firing.rules().as_ptr(), capacity);
}
