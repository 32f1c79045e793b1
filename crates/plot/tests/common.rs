//! Shared figures and PNG header reading.

use skfacl_plot::{
    AgentTrack, Annotation, Figure, LineStyle, Marker, Panel, Series, learning_curves, sweep_plot,
    trajectory_stages,
};

/// The 8-byte PNG signature.
pub const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Width and height from a PNG's IHDR chunk (the first chunk, right after the
/// signature: length, "IHDR", width, height, all big-endian).
pub fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(
        bytes.len() > 24,
        "too short for a PNG: {} bytes",
        bytes.len()
    );
    assert_eq!(&bytes[..8], &PNG_SIGNATURE);
    assert_eq!(&bytes[12..16], b"IHDR");
    let word =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    (word(16), word(20))
}

fn spiral(n: usize, scale: f64, phase: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let t = k as f64 * 0.05 + phase;
            (scale * t * t.cos(), scale * t * t.sin())
        })
        .collect()
}

pub fn trajectories() -> Figure {
    trajectory_stages(
        "Trajectories",
        &[
            AgentTrack::new("P0", spiral(120, 100.0, 0.0), false),
            AgentTrack::new("P1", spiral(120, 80.0, 2.0), false),
            AgentTrack::new("E0", spiral(120, 60.0, 4.0), true).with_event(70, "E0 turns"),
        ],
        &[30, 60, 90, 119],
    )
}

pub fn learning() -> Figure {
    let curve = |rate: f64| -> Vec<(f64, f64)> {
        (0..300)
            .map(|e| (f64::from(e), 10.0 + 3000.0 * (-rate * f64::from(e)).exp()))
            .collect()
    };
    learning_curves(
        "Learning curves",
        &[
            Series::line("SK-FACL", curve(0.05), 1),
            Series::line("FACL", curve(0.005), 3),
        ],
    )
}

pub fn sweep() -> Figure {
    let mean: Vec<(f64, f64)> = (0..=6)
        .map(|k| (5.0 * f64::from(k), 34.0 + 30.0 * f64::from(k)))
        .collect();
    let ranges = mean.iter().map(|&(x, y)| (x, y, y + 40.0)).collect();
    sweep_plot(
        "Sweep",
        "dv (%)",
        "minimum distance",
        &[
            Series::line("knowledge control", mean, 1)
                .with_marker(Marker::Circle)
                .with_ranges(ranges),
            Series::scatter("SK-FACL", vec![(30.0, 31.8)], 0, Marker::Square)
                .with_ranges(vec![(30.0, 1.1, 63.7)]),
        ],
    )
}

/// A hand-built figure with every marker, annotations with text, a log panel
/// and a panel with nothing drawable.
pub fn assorted() -> Figure {
    let markers = [
        Marker::None,
        Marker::Circle,
        Marker::Triangle,
        Marker::Cross,
        Marker::Square,
    ];
    let mut linear = Panel::new("markers", "x", "y");
    for (i, marker) in markers.into_iter().enumerate() {
        let y = i as f64;
        linear.series.push(Series {
            label: format!("{marker:?}"),
            points: vec![(0.0, y), (1.0, y + 0.5), (f64::NAN, 0.0), (2.0, y)],
            color: i + 1,
            line: i % 2 == 0,
            line_style: [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted][i % 3],
            marker,
            ranges: vec![(1.0, y, y + 0.4)],
        });
    }
    linear
        .annotations
        .push(Annotation::marker((1.5, 4.5), Marker::Cross, 0).with_text("note"));
    let mut log = Panel::new("log", "episode", "distance");
    log.log_y = true;
    log.series.push(Series::line(
        "curve",
        vec![(0.0, 1000.0), (1.0, 0.0), (2.0, 10.0), (3.0, 1.0)],
        2,
    ));
    let mut empty = Panel::new("empty", "x", "y");
    empty
        .series
        .push(Series::line("nothing", vec![(f64::NAN, f64::INFINITY)], 1));
    Figure::new("Assorted", vec![linear, log, empty], 2, (420, 320))
}
