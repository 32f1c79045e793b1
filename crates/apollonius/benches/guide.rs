//! Cost of one commanded heading for each guide law, and of the geometry helpers.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use skfacl_apollonius::{
    Apollonius, Engagement, Error, Fixed, GuideLaw, ParallelNavigation, ProportionalNavigation,
    PurePursuit,
};

#[path = "../tests/scenes.rs"]
mod scenes;
use scenes::section_5_1 as intercept_scene;

/// The same scene with the evader running directly away (escape branch).
fn escape_scene() -> Engagement {
    let e = intercept_scene();
    Engagement {
        evader_heading: e.line_of_sight(),
        ..e
    }
}

fn laws(c: &mut Criterion) {
    let hit = intercept_scene();
    let run = escape_scene();
    let apollonius = Apollonius::default();
    let pn = ProportionalNavigation::new(3.0).unwrap();
    let fixed = Fixed::zero();
    let hybrid = |e: &Engagement| -> Result<f64, Error> {
        if e.can_intercept()? {
            apollonius.heading(e)
        } else {
            PurePursuit.heading(e)
        }
    };

    let mut group = c.benchmark_group("guide_law");
    group.bench_function("apollonius/intercept", |b| {
        b.iter(|| apollonius.heading(black_box(&hit)))
    });
    group.bench_function("apollonius/escape", |b| {
        b.iter(|| apollonius.heading(black_box(&run)))
    });
    group.bench_function("pure_pursuit", |b| {
        b.iter(|| PurePursuit.heading(black_box(&hit)))
    });
    group.bench_function("parallel_navigation", |b| {
        b.iter(|| ParallelNavigation.heading(black_box(&hit)))
    });
    group.bench_function("proportional_navigation", |b| {
        b.iter(|| pn.heading(black_box(&hit)))
    });
    group.bench_function("fixed", |b| b.iter(|| fixed.heading(black_box(&hit))));
    group.bench_function("closure_hybrid", |b| {
        b.iter(|| hybrid.heading(black_box(&hit)))
    });
    group.finish();

    let mut group = c.benchmark_group("geometry");
    group.bench_function("intercept", |b| b.iter(|| black_box(&hit).intercept()));
    group.bench_function("apollonius_circle", |b| {
        b.iter(|| black_box(&hit).apollonius_circle())
    });
    group.bench_function("capture_cone_contains", |b| {
        b.iter(|| black_box(&hit).can_intercept())
    });
    group.finish();
}

criterion_group!(benches, laws);
criterion_main!(benches);
