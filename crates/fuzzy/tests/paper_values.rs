//! Hand-computed values for the paper's partitions (section 4.2): s1 in [-10, 10],
//! s2 and s3 in [-1, 1], three sets each; 27 rules, 8 firing.

use approx::assert_relative_eq;
use skfacl_fuzzy::{Error, FuzzyInference, Partition, RuleGrid, Triangle};

fn paper_grid() -> RuleGrid {
    RuleGrid::new(vec![
        Partition::uniform(-10.0, 10.0, 3)
            .and_then(|p| p.with_labels(["negative far", "close", "positive far"]))
            .expect("valid")
            .named("distance"),
        Partition::uniform(-1.0, 1.0, 3)
            .expect("valid")
            .named("angle"),
        Partition::uniform(-1.0, 1.0, 3)
            .expect("valid")
            .named("rate"),
    ])
    .expect("valid")
}

#[test]
fn distance_partition_by_hand() {
    let p = Partition::uniform(-10.0, 10.0, 3).expect("valid");
    assert_eq!(p.peaks(), [-10.0, 0.0, 10.0]);
    // x = 2.5 lies a quarter of the way from "close" (0) to "positive far" (10).
    assert_eq!(p.memberships(2.5).expect("finite"), [0.0, 0.75, 0.25]);
    assert_eq!(p.memberships(-4.0).expect("finite"), [0.4, 0.6, 0.0]);
    assert_eq!(p.memberships(0.0).expect("finite"), [0.0, 1.0, 0.0]);
    // Out of range: the nearest set has membership 1 (paper, section 4.2).
    assert_eq!(p.memberships(-37.0).expect("finite"), [1.0, 0.0, 0.0]);
    assert_eq!(
        p.memberships(f64::INFINITY).expect("finite"),
        [0.0, 0.0, 1.0]
    );
}

#[test]
fn paper_grid_fires_eight_of_27_rules_with_hand_computed_strengths() {
    let grid = paper_grid();
    assert_eq!(grid.num_rules(), 27);
    let mut firing = grid.new_firing();
    // s1 = 2.5 -> close 0.75, positive far 0.25
    // s2 = -0.3 -> negative 0.3, zero 0.7
    // s3 = 0.5 -> zero 0.5, positive 0.5
    grid.fire(&[2.5, -0.3, 0.5], &mut firing).expect("valid");
    assert_eq!(firing.len(), 8);
    let mut dense = [0.0; 27];
    for &(l, s) in firing.rules() {
        dense[l] = s;
    }
    // Rule index = 9 i1 + 3 i2 + i3.
    let expect = |i1: usize, i2: usize, i3: usize, s: f64| {
        assert_relative_eq!(dense[9 * i1 + 3 * i2 + i3], s, max_relative = 1e-12);
    };
    expect(1, 0, 1, 0.75 * 0.3 * 0.5);
    expect(1, 0, 2, 0.75 * 0.3 * 0.5);
    expect(1, 1, 1, 0.75 * 0.7 * 0.5);
    expect(1, 1, 2, 0.75 * 0.7 * 0.5);
    expect(2, 0, 1, 0.25 * 0.3 * 0.5);
    expect(2, 0, 2, 0.25 * 0.3 * 0.5);
    expect(2, 1, 1, 0.25 * 0.7 * 0.5);
    expect(2, 1, 2, 0.25 * 0.7 * 0.5);

    let w: Vec<f64> = (0..27).map(f64::from).collect();
    let by_hand: f64 = dense.iter().enumerate().map(|(l, s)| s * l as f64).sum();
    assert_relative_eq!(
        firing.output(&w).expect("27"),
        by_hand,
        max_relative = 1e-12
    );
}

#[test]
fn rules_print_with_their_labels() {
    let grid = paper_grid();
    let rule = grid.rule_index(&[1, 0, 2]).expect("in range");
    assert_eq!(rule, 11);
    assert_eq!(
        grid.describe_rule(rule, 0.031).expect("in range"),
        "IF distance is close AND angle is negative AND rate is positive THEN 0.031000"
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let grid = paper_grid();
    let mut firing = grid.new_firing();
    assert_eq!(
        grid.fire(&[0.0, f64::NAN, 0.0], &mut firing),
        Err(Error::NanInput { index: 1 })
    );
    assert_eq!(
        grid.fire(&[0.0, 0.0], &mut firing),
        Err(Error::InputCount {
            expected: 3,
            got: 2
        })
    );
    assert_eq!(
        Partition::uniform(1.0, 1.0, 3).map(|_| ()),
        Err(Error::InvalidRange { lo: 1.0, hi: 1.0 })
    );
    assert!(matches!(
        Partition::uniform(f64::NAN, 1.0, 3),
        Err(Error::InvalidRange { .. })
    ));
    assert!(matches!(
        Partition::uniform(0.0, f64::INFINITY, 3),
        Err(Error::InvalidRange { .. })
    ));
    assert_eq!(
        Partition::uniform(0.0, 1.0, 1).map(|_| ()),
        Err(Error::TooFewSets { n: 1 })
    );
    assert_eq!(
        Partition::from_peaks(vec![0.0, 1.0, 1.0]).map(|_| ()),
        Err(Error::InvalidPeak {
            index: 2,
            value: 1.0
        })
    );
    assert!(matches!(
        Partition::uniform(0.0, 1.0, 3).and_then(|p| p.with_labels(["a", "b"])),
        Err(Error::LabelCount {
            expected: 3,
            got: 2
        })
    ));
    assert_eq!(RuleGrid::new(vec![]).map(|_| ()), Err(Error::NoInputs));
    assert!(matches!(
        Triangle::new(1.0, 0.0, 2.0),
        Err(Error::InvalidTriangle { .. })
    ));
    assert!(matches!(
        Triangle::new(0.0, f64::NAN, 2.0),
        Err(Error::InvalidTriangle { .. })
    ));
    grid.fire(&[0.0, 0.0, 0.0], &mut firing).expect("valid");
    assert_eq!(
        firing.output(&[1.0; 26]),
        Err(Error::ConsequentLength {
            expected: 27,
            got: 26
        })
    );
    assert_eq!(
        grid.rule_labels(27).map(|_| ()),
        Err(Error::RuleIndex {
            index: 27,
            rules: 27
        })
    );
    assert_eq!(
        grid.rule_index(&[0, 3, 0]),
        Err(Error::SetIndex {
            input: 1,
            set: 3,
            sets: 3
        })
    );
}

#[test]
fn triangles_by_hand() {
    let t = Triangle::new(0.0, 2.0, 3.0).expect("valid");
    assert_eq!(t.membership(1.0), 0.5);
    assert_eq!(t.membership(2.5), 0.5);
    assert_eq!(t.membership(-1.0), 0.0);
    assert_eq!(t.membership(4.0), 0.0);
    assert_eq!(t.membership(f64::NAN), 0.0);
    let right = Triangle::right_shoulder(0.0, 1.0).expect("valid");
    assert_eq!(right.membership(0.25), 0.25);
    assert_eq!(right.membership(1e300), 1.0);
}

#[cfg(feature = "serde")]
#[test]
fn grids_round_trip_and_invalid_specs_are_rejected() {
    let grid = paper_grid();
    let json = serde_json::to_string(&grid).expect("serialise");
    let back: RuleGrid = serde_json::from_str(&json).expect("deserialise");
    assert_eq!(back, grid);
    let bad = json.replacen("-10.0", "20.0", 1);
    assert!(serde_json::from_str::<RuleGrid>(&bad).is_err());
}

#[test]
fn a_nan_names_its_input_and_empties_the_buffer_for_every_grid_size() {
    // 1 to 4 inputs take the unrolled paths, 5 and 6 the general loop.
    for k in 1..=6 {
        let grid = RuleGrid::uniform(&vec![(-1.0, 1.0); k], 3).expect("valid grid");
        let mut firing = grid.new_firing();
        for bad in 0..k {
            grid.fire(&vec![0.3; k], &mut firing).expect("finite input");
            assert_eq!(firing.len(), 1 << k);
            let mut x = vec![0.3; k];
            x[bad] = f64::NAN;
            assert_eq!(
                grid.fire(&x, &mut firing),
                Err(Error::NanInput { index: bad }),
                "{k} inputs, NaN at {bad}"
            );
            assert!(firing.is_empty(), "{k} inputs: stale rules after an error");
        }
    }
}
