//! Unit tests of the layout arithmetic.

use super::ticks::{format_fixed, nice_step};
use super::*;
use proptest::prelude::*;

#[test]
fn dashes_run_on_across_vertices_in_pixels() {
    let rect = Rect {
        x: interval(0.0, 100.0),
        y: interval(0.0, 1.0),
    };
    let line = [(0.0, 0.5), (50.0, 0.5), (100.0, 0.5)];
    let pixel = |p| rect.to_pixel(p, (100, 10));
    let pieces = dashes(&line, pixel, (9.0, 5.0));
    let starts: Vec<f64> = pieces.iter().map(|p| p[0].0).collect();
    let ends: Vec<f64> = pieces.iter().map(|p| p[p.len() - 1].0).collect();
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert_eq!(pieces.len(), 8);
    assert!(close(
        &starts,
        &[0.0, 14.0, 28.0, 42.0, 56.0, 70.0, 84.0, 98.0]
    ));
    assert!(close(
        &ends,
        &[9.0, 23.0, 37.0, 51.0, 65.0, 79.0, 93.0, 100.0]
    ));
    // The dash over the vertex keeps it.
    assert_eq!(pieces[3].len(), 3);
    assert_eq!(pieces[3][1], (50.0, 0.5));
    // Lengths are pixels, not data units: the same line over a taller range of
    // y takes the same pattern.
    let tall = Rect {
        x: interval(0.0, 100.0),
        y: interval(0.0, 1000.0),
    };
    let steep = [(0.0, 0.0), (0.0, 1000.0)];
    let pieces = dashes(&steep, |p| tall.to_pixel(p, (100, 28)), (9.0, 5.0));
    assert_eq!(pieces.len(), 2);
    assert!((pieces[1][0].1 - 1000.0 * 14.0 / 28.0).abs() < 1e-9);
    // Repeated points are skipped; a bad pattern leaves the line whole.
    assert_eq!(
        dashes(&[(1.0, 0.5), (1.0, 0.5)], pixel, (9.0, 5.0)).len(),
        0
    );
    assert_eq!(dashes(&line, pixel, (0.0, 5.0)), vec![line.to_vec()]);
    // No gaps is a solid line (a zero gap would never advance along it).
    assert_eq!(dashes(&line, pixel, (9.0, 0.0)), vec![line.to_vec()]);
    // A segment far longer than any canvas is drawn solid, in bounded time and
    // memory, whatever the precision left in its length.
    let far = [(0.0, 0.0), (1e12, 0.0), (1e12 + 30.0, 0.0)];
    let pieces = dashes(&far, |p| p, (9.0, 5.0));
    assert_eq!(pieces[0], vec![(0.0, 0.0), (1e12, 0.0)]);
    assert!(pieces.len() <= 4, "{pieces:?}");
}

fn interval(lo: f64, hi: f64) -> Interval {
    Interval { lo, hi }
}

#[test]
fn padded_adds_five_percent_each_side() {
    let i = Interval::padded(0.0, 100.0);
    assert!(
        (i.lo + 5.0).abs() < 1e-12 && (i.hi - 105.0).abs() < 1e-12,
        "{i:?}"
    );
}

#[test]
fn degenerate_spans_widen_around_the_value() {
    let one = Interval::padded(200.0, 200.0);
    assert!(
        (one.lo - 190.0).abs() < 1e-9 && (one.hi - 210.0).abs() < 1e-9,
        "{one:?}"
    );
    let zero = Interval::padded(0.0, 0.0);
    assert_eq!((zero.lo, zero.hi), (-1.0, 1.0));
    let negative = Interval::padded(-4.0, -4.0);
    assert!(negative.lo < -4.0 && negative.hi > -4.0);
}

#[test]
fn padded_survives_the_extremes() {
    let i = Interval::padded(-MAX_MAGNITUDE, MAX_MAGNITUDE);
    assert!(i.lo.is_finite() && i.hi.is_finite() && i.lo < -MAX_MAGNITUDE);
}

#[test]
fn equalize_widens_the_axis_with_fewer_units_per_pixel() {
    // 100 units over 400 px in x, 10 units over 200 px in y: y must grow to 50.
    let (mut x, mut y) = (interval(0.0, 100.0), interval(0.0, 10.0));
    equalize(&mut x, &mut y, true, true, (400, 200));
    assert_eq!(x, interval(0.0, 100.0));
    assert!(
        (y.span() - 50.0).abs() < 1e-9 && (y.lo + 20.0).abs() < 1e-9,
        "{y:?}"
    );
    // The other way round, x grows.
    let (mut x, mut y) = (interval(0.0, 1.0), interval(0.0, 10.0));
    equalize(&mut x, &mut y, true, true, (400, 200));
    assert!((x.span() - 20.0).abs() < 1e-9, "{x:?}");
}

#[test]
fn equalize_leaves_fixed_axes_alone() {
    let (mut x, mut y) = (interval(0.0, 100.0), interval(0.0, 10.0));
    equalize(&mut x, &mut y, true, false, (400, 200));
    assert_eq!((x, y), (interval(0.0, 100.0), interval(0.0, 10.0)));
}

#[test]
fn nice_steps_follow_1_2_2_5_5() {
    for (span, target, step, last_digit) in [
        (10.0, 5, 2.0, 0),
        (1.0, 4, 0.25, -2),
        (100.0, 4, 25.0, 0),
        (7.0, 1, 10.0, 1),
        (0.03, 6, 0.005, -3),
        (1e7, 4, 2.5e6, 5),
    ] {
        let (got_step, got_last) = nice_step(span, target);
        assert!(
            (got_step - step).abs() < 1e-12 * step,
            "{span}/{target}: {got_step}"
        );
        assert_eq!(got_last, last_digit, "{span}/{target}");
    }
}

#[test]
fn linear_ticks_label_multiples_of_the_step() {
    let ticks = linear_ticks(interval(-3.2, 10.7), 6);
    let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(labels, ["-2.5", "0.0", "2.5", "5.0", "7.5", "10.0"]);
    assert_eq!(ticks.major[1].0.to_bits(), 0.0f64.to_bits());
    assert_eq!(ticks.minor.len(), 11); // -2.5 to 10.0 by 1.25
}

#[test]
fn large_and_tiny_values_use_scientific_labels() {
    let big = linear_ticks(interval(0.0, 5e7), 5);
    assert_eq!(big.major[1].1, "1e7");
    let tiny = linear_ticks(interval(0.0, 5e-6), 5);
    assert_eq!(tiny.major[1].1, "1e-6");
    let quarter = linear_ticks(interval(0.0, 1e7), 4);
    let labels: Vec<&str> = quarter.major.iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(labels, ["0", "2.5e6", "5.0e6", "7.5e6", "1.00e7"]);
    let close = linear_ticks(interval(2_000_000.0, 2_000_010.0), 5);
    assert_eq!(close.major[0].1, "2.000000e6");
    assert_eq!(close.major[1].1, "2.000002e6");
}

#[test]
fn log_ticks_use_decades_when_there_are_two() {
    let ticks = log_ticks(interval(0.5, 3.2), 8);
    let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(labels, ["10", "100", "1000"]);
    // m x 10^k (m = 2..9) inside [10^0.5, 10^3.2] = [3.16, 1585]: 4..9, 20..90,
    // 200..900, and none of 2000..9000.
    assert_eq!(ticks.minor.len(), 6 + 8 + 8);
    let wide = log_ticks(interval(-12.0, 12.0), 6);
    assert_eq!(wide.major.len(), 5); // every 5th of 25 decades
    assert!(wide.minor.is_empty());
}

#[test]
fn log_ticks_fall_back_to_linear_values_inside_one_decade() {
    let ticks = log_ticks(interval(19.9f64.log10(), 80.1f64.log10()), 7);
    let labels: Vec<&str> = ticks.major.iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(labels, ["20", "30", "40", "50", "60", "70", "80"]);
    for (position, label) in &ticks.major {
        let value: f64 = label.parse().unwrap();
        assert!((position - value.log10()).abs() < 1e-12);
    }
}

#[test]
fn values_format_without_spurious_digits() {
    assert_eq!(format_value(1000.0000001), "1000");
    assert_eq!(format_value(0.30000000000000004), "0.3");
    assert_eq!(format_value(12.3456), "12.3");
    assert_eq!(format_value(1e-5), "1e-5");
    assert_eq!(format_value(2.5e7), "2.5e7");
    assert_eq!(format_fixed(-0.0001, 1), "0.0");
}

#[test]
fn clip_keeps_the_inside_part() {
    let rect = Rect {
        x: interval(0.0, 10.0),
        y: interval(0.0, 10.0),
    };
    assert_eq!(
        rect.clip((1.0, 1.0), (2.0, 2.0)),
        Some(((1.0, 1.0), (2.0, 2.0)))
    );
    assert_eq!(
        rect.clip((-5.0, 5.0), (15.0, 5.0)),
        Some(((0.0, 5.0), (10.0, 5.0)))
    );
    assert_eq!(rect.clip((-5.0, -5.0), (-1.0, 20.0)), None);
    assert_eq!(rect.clip((11.0, 11.0), (11.0, 11.0)), None);
}

#[test]
fn best_corner_avoids_the_data() {
    // Data crowding the upper right of a 400 x 300 area.
    let pixels: Vec<(f64, f64)> = (0..50)
        .map(|i| (350.0 + f64::from(i % 5), 10.0 + f64::from(i)))
        .collect();
    let (corner, covered) = best_corner(&pixels, (100, 40), (400, 300), 4.0);
    assert_eq!((corner, covered), (Corner::UpperLeft, 0));
    let (corner, _) = best_corner(&[], (100, 40), (400, 300), 4.0);
    assert_eq!(corner, Corner::UpperRight);
}

#[test]
fn headroom_keeps_the_data_below_the_clearance() {
    let y = interval(0.0, 10.0);
    let raised = headroom(y, 10.0, 50.0, 200, 0.3).unwrap();
    let (_, top_px) = Rect {
        x: interval(0.0, 1.0),
        y: raised,
    }
    .to_pixel((0.0, 10.0), (1, 200));
    assert!((top_px - 50.0).abs() < 1e-9, "{top_px}");
    assert_eq!(headroom(y, 10.0, 70.0, 200, 0.3), None);
}

fn unit() -> Rect {
    Rect {
        x: interval(0.0, 1.0),
        y: interval(0.0, 1.0),
    }
}

#[test]
fn clipping_splits_a_run_that_leaves_and_returns() {
    let run = [(0.2, 0.5), (1.5, 0.5), (1.5, 0.8), (0.5, 0.8), (0.5, 0.9)];
    let lines = clipped_polylines(&run, unit());
    assert_eq!(
        lines,
        vec![
            vec![(0.2, 0.5), (1.0, 0.5)],
            vec![(1.0, 0.8), (0.5, 0.8), (0.5, 0.9)]
        ]
    );
    // Out and back through the same edge point stays one polyline.
    let bounce = [(0.2, 0.5), (1.5, 0.5), (0.5, 0.5)];
    assert_eq!(clipped_polylines(&bounce, unit()).len(), 1);
    assert!(clipped_polylines(&[(2.0, 2.0)], unit()).is_empty());
    assert_eq!(
        clipped_polylines(&[(0.5, 0.5)], unit()),
        vec![vec![(0.5, 0.5)]]
    );
}

#[test]
fn sharp_turns_split_the_line_and_smooth_ones_do_not() {
    let rect = Rect {
        x: interval(0.0, 100.0),
        y: interval(0.0, 100.0),
    };
    let arc: Vec<(f64, f64)> = (0..=30)
        .map(|k| {
            let t = f64::from(k) * 0.1;
            (50.0 + 40.0 * t.cos(), 50.0 + 40.0 * t.sin())
        })
        .collect();
    assert_eq!(split_sharp_turns(&arc, rect, (100, 100)), vec![arc.clone()]);
    let zigzag = [(0.0, 0.0), (10.0, 50.0), (20.0, 0.0), (30.0, 50.0)];
    let pieces = split_sharp_turns(&zigzag, rect, (100, 100));
    assert_eq!(
        pieces,
        vec![
            vec![(0.0, 0.0), (10.0, 50.0)],
            vec![(10.0, 50.0), (20.0, 0.0)],
            vec![(20.0, 0.0), (30.0, 50.0)]
        ]
    );
    // A right angle (90 degrees) splits; a 45 degree bend does not.
    let bend = [(0.0, 0.0), (10.0, 0.0), (20.0, 10.0)];
    assert_eq!(split_sharp_turns(&bend, rect, (100, 100)).len(), 1);
    let corner = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)];
    assert_eq!(split_sharp_turns(&corner, rect, (100, 100)).len(), 2);
    // Repeated points do not count as turns.
    let repeated = [(0.0, 0.0), (10.0, 0.0), (10.0, 0.0), (20.0, 0.0)];
    assert_eq!(split_sharp_turns(&repeated, rect, (100, 100)).len(), 1);
}

#[test]
fn decimation_keeps_the_extremes_of_each_column() {
    let rect = Rect {
        x: interval(0.0, 10.0),
        y: interval(-2.0, 2.0),
    };
    // 1000 points over 10 columns of 1 px each.
    let line: Vec<(f64, f64)> = (0..1000)
        .map(|i| {
            let x = f64::from(i) / 100.0;
            (x, (x * 7.0).sin())
        })
        .collect();
    let kept = decimate(&line, rect, (10, 100));
    assert!(kept.len() <= 40 && kept.len() >= 20, "{}", kept.len());
    assert_eq!(kept.first(), line.first());
    assert_eq!(kept.last(), line.last());
    for col in 0..10 {
        let in_column = |p: &&(f64, f64)| (p.0.floor() as i32) == col;
        let max = |points: Vec<&(f64, f64)>| points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = |points: Vec<&(f64, f64)>| points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        let all: Vec<_> = line.iter().filter(in_column).collect();
        let some: Vec<_> = kept.iter().filter(in_column).collect();
        assert_eq!(
            max(all.clone()).to_bits(),
            max(some.clone()).to_bits(),
            "column {col}"
        );
        assert_eq!(min(all).to_bits(), min(some).to_bits(), "column {col}");
    }
    // One point per column: nothing to drop.
    let sparse: Vec<(f64, f64)> = (0..10).map(|i| (f64::from(i) + 0.5, 0.0)).collect();
    assert_eq!(decimate(&sparse, rect, (10, 100)), sparse);
}

proptest! {
    #[test]
    fn decimation_is_an_ordered_subset(
        ys in prop::collection::vec(-5f64..5.0, 0..300), width in 1u32..50,
    ) {
        let line: Vec<(f64, f64)> = ys.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect();
        let rect = Rect { x: interval(-1.0, 301.0), y: interval(-6.0, 6.0) };
        let kept = decimate(&line, rect, (width, 100));
        let mut cursor = 0;
        for point in &kept {
            let found = line[cursor..].iter().position(|p| p == point);
            prop_assert!(found.is_some());
            cursor += found.unwrap_or(0) + 1;
        }
        prop_assert_eq!(kept.first(), line.first());
        prop_assert_eq!(kept.last(), line.last());
    }

    #[test]
    fn padded_contains_the_data(a in -1e12f64..1e12, b in -1e12f64..1e12) {
        let (min, max) = (a.min(b), a.max(b));
        let i = Interval::padded(min, max);
        prop_assert!(i.lo < min && i.hi > max);
        prop_assert!(Interval::is_resolvable(i.lo, i.hi));
    }

    #[test]
    fn equalize_gives_equal_units_per_pixel(
        xs in 1e-3f64..1e6, ys in 1e-3f64..1e6, w in 50u32..2000, h in 50u32..2000,
    ) {
        let (mut x, mut y) = (interval(0.0, xs), interval(0.0, ys));
        equalize(&mut x, &mut y, true, true, (w, h));
        let (ux, uy) = (x.span() / f64::from(w), y.span() / f64::from(h));
        prop_assert!((ux - uy).abs() <= 1e-9 * ux.max(uy));
        prop_assert!(x.span() >= xs * (1.0 - 1e-12) && y.span() >= ys * (1.0 - 1e-12));
    }

    #[test]
    fn linear_ticks_are_inside_sorted_and_few(
        lo in -1e9f64..1e9, span in 1e-6f64..1e9, target in 2usize..12,
    ) {
        let i = interval(lo, lo + span);
        prop_assume!(Interval::is_resolvable(i.lo, i.hi));
        let ticks = linear_ticks(i, target);
        prop_assert!(!ticks.major.is_empty());
        prop_assert!(ticks.major.len() <= 2 * target + 1);
        prop_assert!(ticks.major.iter().all(|(v, _)| i.contains(*v)));
        prop_assert!(ticks.major.windows(2).all(|w| w[0].0 < w[1].0));
        prop_assert!(ticks.major.windows(2).all(|w| w[0].1 != w[1].1), "{:?}", ticks.major);
    }

    #[test]
    fn log_ticks_are_inside_and_labelled(lo in -20f64..20.0, span in 0.05f64..40.0) {
        let i = interval(lo, lo + span);
        let ticks = log_ticks(i, 6);
        prop_assert!(ticks.major.iter().all(|(v, _)| i.contains(*v)));
        prop_assert!(ticks.major.windows(2).all(|w| w[0].0 < w[1].0));
        prop_assert!(ticks.major.iter().all(|(_, l)| !l.is_empty()));
    }

    #[test]
    fn clipped_segments_stay_inside(
        a in (-20f64..20.0, -20f64..20.0), b in (-20f64..20.0, -20f64..20.0),
    ) {
        let rect = Rect { x: interval(-5.0, 5.0), y: interval(-5.0, 5.0) };
        if let Some((p, q)) = rect.clip(a, b) {
            let inside = |(x, y): (f64, f64)| x.abs() <= 5.0 + 1e-9 && y.abs() <= 5.0 + 1e-9;
            prop_assert!(inside(p) && inside(q));
        }
        if rect.contains(a) && rect.contains(b) {
            prop_assert_eq!(rect.clip(a, b), Some((a, b)));
        }
    }
}
