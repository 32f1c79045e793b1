//! Bad input gives a typed error (naming the field or path), never a panic, and
//! never leaves a file behind.

use std::fs;
use std::path::Path;

use skfacl_plot::{
    Error, Figure, MAX_PANEL_SIDE, MIN_PANEL_SIDE, Panel, Series, render, render_svg,
};

use crate::common::sweep;

fn entries(dir: &Path) -> Vec<String> {
    skfacl_io::sorted_entry_names(dir).unwrap()
}

#[test]
fn a_figure_without_panels_is_an_error() {
    let figure = Figure::new("nothing", Vec::new(), 1, (400, 300));
    let dir = tempfile::tempdir().unwrap();
    let error = render(&figure, &dir.path().join("f")).unwrap_err();
    assert!(
        matches!(&error, Error::NoPanels { title } if title == "nothing"),
        "{error}"
    );
    assert!(error.to_string().contains("figure.panels"));
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn zero_columns_is_an_error() {
    let mut figure = sweep();
    figure.columns = 0;
    let error = render_svg(&figure).unwrap_err();
    assert!(
        matches!(error, Error::ZeroColumns { columns: 0 }),
        "{error}"
    );
    assert!(error.to_string().contains("figure.columns = 0"));
}

#[test]
fn panel_sizes_outside_the_limits_are_errors() {
    for size in [
        (0, 300),
        (400, 0),
        (0, 0),
        (MIN_PANEL_SIDE - 1, 300),
        (400, MAX_PANEL_SIDE + 1),
    ] {
        let mut figure = sweep();
        figure.panel_size = size;
        let error = render_svg(&figure).unwrap_err();
        assert!(
            matches!(error, Error::PanelSize { width, height, .. } if (width, height) == size),
            "{size:?}: {error}"
        );
        assert!(error.to_string().contains("figure.panel_size"));
    }
    let mut figure = sweep();
    figure.panel_size = (MIN_PANEL_SIDE, MIN_PANEL_SIDE);
    assert!(render_svg(&figure).is_ok());
}

#[test]
fn a_huge_canvas_is_an_error_not_an_allocation() {
    let mut figure = sweep();
    figure.panels = vec![Panel::default(); 64];
    figure.columns = 8;
    figure.panel_size = (MAX_PANEL_SIDE, MAX_PANEL_SIDE);
    let error = figure.canvas_size().unwrap_err();
    assert!(
        matches!(error, Error::CanvasTooLarge { width: 65536, .. }),
        "{error}"
    );
}

#[test]
fn bad_explicit_ranges_are_errors_naming_the_panel() {
    let mut figure = sweep();
    figure.panels.push(Panel {
        x_range: Some((5.0, 5.0)),
        ..Panel::default()
    });
    let error = render_svg(&figure).unwrap_err();
    assert!(
        matches!(
            error,
            Error::AxisRange {
                panel: 1,
                axis: "x_range",
                ..
            }
        ),
        "{error}"
    );
    assert!(
        error.to_string().contains("panels[1].x_range = (5, 5)"),
        "{error}"
    );
    figure.panels[1] = Panel {
        log_y: true,
        y_range: Some((0.0, 10.0)),
        ..Panel::default()
    };
    let error = render_svg(&figure).unwrap_err();
    assert!(error.to_string().contains("log axis"), "{error}");
}

#[test]
fn a_missing_directory_is_an_io_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("no").join("such").join("dir").join("fig");
    let error = render(&sweep(), &stem).unwrap_err();
    match &error {
        Error::Io { path, source } => {
            assert_eq!(path, &stem.with_file_name("fig.svg"));
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected Error::Io, got {other:?}"),
    }
    // The message names the file; the reason is the source, printed once by a
    // reporter that follows the chain.
    let svg = stem.with_file_name("fig.svg");
    assert_eq!(
        error.to_string(),
        format!("cannot write `{}`", svg.display())
    );
    assert!(std::error::Error::source(&error).is_some());
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn a_file_in_place_of_the_directory_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("plain"), "not a directory").unwrap();
    let error = render(&sweep(), &dir.path().join("plain").join("fig")).unwrap_err();
    assert!(matches!(error, Error::Io { .. }), "{error}");
    assert_eq!(entries(dir.path()), ["plain"]);
}

#[test]
fn a_failed_rename_removes_the_temporary_file() {
    // A directory where the PNG should go: the SVG is written, the PNG's rename
    // fails, and its temporary file is cleaned up.
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("fig.png")).unwrap();
    let error = render(&sweep(), &dir.path().join("fig")).unwrap_err();
    match &error {
        Error::Io { path, .. } => assert_eq!(path, &dir.path().join("fig.png")),
        other => panic!("expected Error::Io, got {other:?}"),
    }
    assert_eq!(entries(dir.path()), ["fig.png", "fig.svg"]);
    assert!(
        fs::read_dir(dir.path().join("fig.png"))
            .unwrap()
            .next()
            .is_none()
    );
}

#[test]
fn a_stem_without_file_name_is_an_error() {
    let error = render(&sweep(), Path::new("..")).unwrap_err();
    assert!(matches!(error, Error::InvalidStem { .. }), "{error}");
}

#[test]
fn non_finite_and_out_of_domain_data_render() {
    // Every point is NaN, infinite, beyond 1e150, or non-positive on a log axis.
    let bad = vec![
        (f64::NAN, 1.0),
        (1.0, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NAN),
        (1e300, 1.0),
    ];
    for log_y in [false, true] {
        let mut panel = Panel::new("bad", "x", "y");
        panel.log_y = log_y;
        let mut points = bad.clone();
        let mut ranges = vec![(f64::NAN, 0.0, 1.0), (1.0, f64::INFINITY, 1.0)];
        if log_y {
            points.extend([(1.0, -0.0), (2.0, -5.0)]);
            ranges.push((1.0, -2.0, -1.0));
        }
        panel
            .series
            .push(Series::line("bad", points, 1).with_ranges(ranges));
        let svg = render_svg(&Figure::new("bad data", vec![panel], 1, (300, 240))).unwrap();
        assert!(svg.contains("no finite data"), "log_y = {log_y}");
    }
}

#[test]
fn degenerate_data_render() {
    let cases: [Vec<(f64, f64)>; 4] = [
        vec![(3.0, 4.0)],
        vec![(2.0, 2.0), (2.0, 2.0), (2.0, 2.0)],
        vec![(0.0, 0.0)],
        vec![(-1e150, 1e150), (1e150, -1e150)],
    ];
    for points in cases {
        for equal_aspect in [false, true] {
            let mut panel = Panel::new("", "x", "y");
            panel.equal_aspect = equal_aspect;
            panel.series.push(Series::line("s", points.clone(), 1));
            let figure = Figure::new("", vec![panel], 1, (300, 240));
            let svg = render_svg(&figure).unwrap_or_else(|e| panic!("{points:?}: {e}"));
            assert!(!svg.contains("no finite data"), "{points:?}");
        }
    }
}
