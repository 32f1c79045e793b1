//! Property tests: any data, any flags, never a panic; the output always has the
//! planned size.

use proptest::prelude::*;
use skfacl_plot::{
    Annotation, Error, Figure, LineStyle, Marker, Panel, Series, render_rgb, render_svg,
};

/// Any f64, weighted towards the troublesome ones.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e4f64..1e4,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(1e-300),
        1 => Just(-1e149),
        1 => Just(1e200),
        1 => any::<f64>(),
    ]
}

fn marker() -> impl Strategy<Value = Marker> {
    prop_oneof![
        Just(Marker::None),
        Just(Marker::Circle),
        Just(Marker::Triangle),
        Just(Marker::Cross),
        Just(Marker::Square),
    ]
}

fn series() -> impl Strategy<Value = Series> {
    (
        "[a-zA-Z0-9 Δ]{0,12}",
        prop::collection::vec((value(), value()), 0..12),
        0usize..40,
        any::<bool>(),
        marker(),
        prop::collection::vec((value(), value(), value()), 0..3),
        prop_oneof![
            Just(LineStyle::Solid),
            Just(LineStyle::Dashed),
            Just(LineStyle::Dotted)
        ],
    )
        .prop_map(
            |(label, points, color, line, marker, ranges, line_style)| Series {
                label,
                points,
                color,
                line,
                line_style,
                marker,
                ranges,
            },
        )
}

fn panel() -> impl Strategy<Value = Panel> {
    (
        prop::collection::vec(series(), 0..4),
        prop::collection::vec(
            ((value(), value()), marker(), 0usize..20, any::<bool>()),
            0..3,
        ),
        any::<bool>(),
        any::<bool>(),
        prop::option::of((value(), value())),
    )
        .prop_map(
            |(series, annotations, equal_aspect, log_y, x_range)| Panel {
                title: "p".to_owned(),
                x_label: "x".to_owned(),
                y_label: "y".to_owned(),
                series,
                annotations: annotations
                    .into_iter()
                    .map(|(at, marker, color, text)| Annotation {
                        at,
                        marker,
                        color,
                        text: text.then(|| "note".to_owned()),
                    })
                    .collect(),
                equal_aspect,
                log_y,
                x_range,
                ..Panel::default()
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn any_data_renders_or_reports_a_bad_range(
        panels in prop::collection::vec(panel(), 1..3),
        columns in 1usize..3,
    ) {
        let figure = Figure::new("props", panels, columns, (200, 170));
        match render_svg(&figure) {
            Ok(svg) => {
                prop_assert!(svg.starts_with("<svg"));
                let (rgb, (w, h)) = render_rgb(&figure).unwrap();
                prop_assert_eq!((w, h), figure.canvas_size().unwrap());
                prop_assert_eq!(rgb.len(), w as usize * h as usize * 3);
            }
            // The only figure-level error random data can cause is a bad explicit
            // range, and only when one was given.
            Err(Error::AxisRange { panel, axis, .. }) => {
                prop_assert_eq!(axis, "x_range");
                prop_assert!(figure.panels[panel].x_range.is_some());
            }
            Err(other) => prop_assert!(false, "unexpected error: {other}"),
        }
    }
}
