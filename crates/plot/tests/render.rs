//! Rendering every kind of figure to files.

use std::fs;

use skfacl_plot::{Figure, LineStyle, Panel, Series, render, render_rgb, render_svg};

use crate::common::{PNG_SIGNATURE, assorted, learning, png_size, sweep, trajectories};

fn check_files(figure: &Figure, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join(name);
    let [svg_path, png_path] = render(figure, &stem).unwrap();
    assert_eq!(svg_path, dir.path().join(format!("{name}.svg")));
    assert_eq!(png_path, dir.path().join(format!("{name}.png")));

    let svg = fs::read_to_string(&svg_path).unwrap();
    assert!(
        svg.starts_with("<svg"),
        "{name}: {}",
        &svg[..40.min(svg.len())]
    );
    assert!(
        svg.contains(&figure.title),
        "{name}: title missing from the SVG"
    );
    for panel in &figure.panels {
        assert!(
            svg.contains(&panel.title),
            "{name}: caption {:?} missing",
            panel.title
        );
    }

    let png = fs::read(&png_path).unwrap();
    assert!(png.starts_with(&PNG_SIGNATURE));
    let expected = figure.canvas_size().unwrap();
    assert_eq!(png_size(&png), expected, "{name}");
    assert_eq!(
        expected.0,
        figure.panel_size.0 * figure.columns.min(figure.panels.len()) as u32
    );

    // Nothing but the two files: no temporary file is left behind.
    let mut names: Vec<String> = fs::read_dir(dir.path())
        .unwrap()
        .map(|entry| entry.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, [format!("{name}.png"), format!("{name}.svg")]);
}

#[test]
fn trajectory_figures_render() {
    let figure = trajectories();
    check_files(&figure, "trajectories");
    let svg = render_svg(&figure).unwrap();
    for text in ["P0", "P1", "E0", "E0 turns", "start", "(d) t = 0-119 s"] {
        assert!(svg.contains(text), "{text:?} missing");
    }
}

#[test]
fn learning_curves_render() {
    check_files(&learning(), "learning");
    let svg = render_svg(&learning()).unwrap();
    // Decade ticks of the log axis: 3010 down to about 10 covers 10, 100, 1000.
    for label in [">10<", ">100<", ">1000<"] {
        assert!(svg.replace('\n', "").contains(label), "{label} missing");
    }
}

#[test]
fn sweep_plots_render() {
    check_files(&sweep(), "sweep");
}

#[test]
fn assorted_figures_render_and_note_empty_panels() {
    check_files(&assorted(), "assorted");
    let svg = render_svg(&assorted()).unwrap();
    assert!(svg.contains("no finite data"));
    assert_eq!(svg.matches("no finite data").count(), 1);
}

#[test]
fn output_is_deterministic() {
    let figure = trajectories();
    assert_eq!(render_svg(&figure).unwrap(), render_svg(&figure).unwrap());
    let dir = tempfile::tempdir().unwrap();
    let first = render(&figure, &dir.path().join("a")).unwrap();
    let second = render(&figure, &dir.path().join("b")).unwrap();
    for (a, b) in first.iter().zip(&second) {
        assert_eq!(
            fs::read(a).unwrap(),
            fs::read(b).unwrap(),
            "{}",
            a.display()
        );
    }
}

#[test]
fn rendering_replaces_existing_files() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("fig");
    fs::write(dir.path().join("fig.svg"), "old").unwrap();
    fs::write(dir.path().join("fig.png"), "old").unwrap();
    let [svg, png] = render(&sweep(), &stem).unwrap();
    assert!(fs::read_to_string(svg).unwrap().starts_with("<svg"));
    assert!(fs::read(png).unwrap().starts_with(&PNG_SIGNATURE));
}

/// Number of dark pixels in rows `rows` of an RGB buffer `width` wide.
fn dark_pixels(rgb: &[u8], width: u32, rows: std::ops::Range<u32>) -> usize {
    let row_bytes = width as usize * 3;
    rgb[rows.start as usize * row_bytes..rows.end as usize * row_bytes]
        .chunks(3)
        .filter(|p| p.iter().all(|&c| c < 128))
        .count()
}

#[test]
fn bitmap_text_is_rasterised_with_the_bundled_font() {
    // The same figure with and without a title: only the title band differs, and
    // it holds the glyphs' dark pixels.
    let mut titled = sweep();
    titled.title = "Title text WWWW".to_owned();
    let mut untitled = titled.clone();
    untitled.title.clear();
    let (rgb, (width, height)) = render_rgb(&titled).unwrap();
    let (plain, (plain_width, plain_height)) = render_rgb(&untitled).unwrap();
    assert_eq!(width, plain_width);
    let band = height - plain_height;
    assert!(band > 10, "title band of {band} px");
    assert!(
        dark_pixels(&rgb, width, 0..band) > 100,
        "no glyph pixels in the title band"
    );
    // Below the band the images agree.
    assert_eq!(&rgb[(band * width * 3) as usize..], &plain[..]);
    // A panel caption is text too: caption pixels appear in an empty panel.
    let mut captioned = Figure::new("", vec![Panel::new("Caption", "", "")], 1, (300, 200));
    let (with_caption, _) = render_rgb(&captioned).unwrap();
    captioned.panels[0].title.clear();
    let (without_caption, _) = render_rgb(&captioned).unwrap();
    assert_ne!(with_caption, without_caption);
}

#[test]
fn equal_aspect_spaces_ticks_equally() {
    // A wide, flat track: with equal aspect, 1000 units span the same pixels on
    // both axes. Read the tick label positions back from the SVG.
    let mut panel = Panel::new("", "x", "y");
    panel.equal_aspect = true;
    panel
        .series
        .push(Series::line("flat", vec![(0.0, 0.0), (4000.0, 600.0)], 1));
    let svg = render_svg(&Figure::new("", vec![panel], 1, (600, 500))).unwrap();
    let texts = svg_texts(&svg);
    let position = |label: &str, anchor: &str| -> (i32, i32) {
        texts
            .iter()
            .find(|t| t.3 == label && t.2 == anchor)
            .map(|t| (t.0, t.1))
            .unwrap_or_else(|| panic!("no {anchor} label {label}: {texts:?}"))
    };
    // x labels are centred under their tick; y labels right-aligned beside theirs.
    let (x0, _) = position("0", "middle");
    let (x2000, _) = position("2000", "middle");
    let (_, y_low) = position("-1000", "end");
    let (_, y_high) = position("1000", "end");
    let x_px = x2000 - x0;
    let y_px = y_low - y_high;
    assert!(
        (x_px - y_px).abs() <= 2,
        "2000 units: {x_px} px in x, {y_px} px in y"
    );
}

/// `(x, y, text-anchor, text)` of every `<text>` element of a plotters SVG.
fn svg_texts(svg: &str) -> Vec<(i32, i32, String, String)> {
    let flat = svg.replace('\n', "");
    flat.split("<text")
        .skip(1)
        .map(|element| {
            let (tag, rest) = element.split_once('>').unwrap();
            let text = rest.split("</text>").next().unwrap().to_owned();
            let attr = |name: &str| -> String {
                let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
                tag[at..].split('"').next().unwrap().to_owned()
            };
            (
                attr("x").parse().unwrap(),
                attr("y").parse().unwrap(),
                attr("text-anchor"),
                text,
            )
        })
        .collect()
}

/// Rows holding a pixel of exactly `color`.
fn rows_with(rgb: &[u8], width: u32, color: (u8, u8, u8)) -> Vec<u32> {
    rgb.chunks(width as usize * 3)
        .enumerate()
        .filter(|(_, row)| row.chunks(3).any(|p| (p[0], p[1], p[2]) == color))
        .map(|(y, _)| y as u32)
        .collect()
}

#[test]
fn noisy_lines_stay_within_their_data_in_the_png() {
    // A zigzag between y = 0 and y = 10 (a noisy learning curve) against two flat
    // lines at 0 and 10, on fixed axes: the zigzag must cover no row the flat
    // lines do not bound (plotters' wide joins would spike far beyond).
    let panel_with = |series: Vec<Series>| {
        let mut panel = Panel::new("", "", "");
        panel.x_range = Some((-10.0, 2010.0));
        panel.y_range = Some((-40.0, 50.0));
        panel.series = series;
        Figure::new("", vec![panel], 1, (500, 400))
    };
    let zigzag: Vec<(f64, f64)> = (0..2000)
        .map(|i| (f64::from(i), if i % 2 == 0 { 0.0 } else { 10.0 }))
        .collect();
    let flat = vec![
        Series::line("", vec![(0.0, 0.0), (1999.0, 0.0)], 1),
        Series::line("", vec![(0.0, 10.0), (1999.0, 10.0)], 1),
    ];
    let color = skfacl_plot::palette_color(1);
    let (rgb, (width, _)) = render_rgb(&panel_with(vec![Series::line("", zigzag, 1)])).unwrap();
    let (bounds, _) = render_rgb(&panel_with(flat)).unwrap();
    let noisy = rows_with(&rgb, width, color);
    let bounded = rows_with(&bounds, width, color);
    assert!(!noisy.is_empty() && !bounded.is_empty());
    let (top, bottom) = (bounded[0], bounded[bounded.len() - 1]);
    assert!(
        noisy[0] + 1 >= top && noisy[noisy.len() - 1] <= bottom + 1,
        "zigzag rows {}..={} outside the flat lines' {top}..={bottom}",
        noisy[0],
        noisy[noisy.len() - 1]
    );
}

#[test]
fn a_legend_with_no_free_corner_goes_beside_the_plot() {
    // Eight labelled zigzags filling the whole plot on fixed x axis 0..100.
    let mut panel = Panel::new("", "x", "y");
    panel.x_range = Some((0.0, 100.0));
    for series in 0..8 {
        let points = (0..=100)
            .map(|i| (f64::from(i), if (i + series) % 2 == 0 { 0.0 } else { 10.0 }))
            .collect();
        panel.series.push(Series::line(
            format!("series {series}"),
            points,
            series as usize,
        ));
    }
    let svg = render_svg(&Figure::new("", vec![panel], 1, (760, 480))).unwrap();
    let texts = svg_texts(&svg);
    let axis_end = texts
        .iter()
        .find(|t| t.3 == "100" && t.2 == "middle")
        .map(|t| t.0)
        .unwrap();
    let labels: Vec<_> = texts
        .iter()
        .filter(|t| t.3.starts_with("series "))
        .collect();
    assert_eq!(labels.len(), 8);
    assert!(
        labels.iter().all(|t| t.0 > axis_end),
        "legend labels at {:?}, axis ends at {axis_end}",
        labels.iter().map(|t| t.0).collect::<Vec<_>>()
    );
    // The labels stay on the canvas.
    assert!(labels.iter().all(|t| t.0 < 760));
}

#[test]
fn long_titles_shrink_to_fit() {
    let font_size = |title: &str| -> f64 {
        let mut figure = sweep();
        figure.title = title.to_owned();
        let svg = render_svg(&figure).unwrap().replace('\n', "");
        let end = svg.find(&format!(">{title}</text>")).unwrap();
        let tag = &svg[svg[..end].rfind("<text").unwrap()..end];
        let at = tag.find("font-size=\"").unwrap() + 11;
        tag[at..].split('"').next().unwrap().parse().unwrap()
    };
    let title = "A very long figure title ".repeat(4);
    let short = font_size("Short");
    let long = font_size(&title);
    assert!(long < short, "{long} vs {short}");
    // At the reduced size (plotters' SVG writes size / 1.24) the title fits the
    // 700 px canvas less its 10 px padding on each side.
    use plotters::style::IntoFont;
    skfacl_plot::register_bundled_font().unwrap();
    let (width, _) = ("sans-serif", long * 1.24)
        .into_font()
        .box_size(&title)
        .unwrap();
    assert!(width <= 680, "{width} px at {long}");
}

/// Pixels of exactly `color`.
fn pixels_of(rgb: &[u8], color: (u8, u8, u8)) -> usize {
    rgb.chunks(3)
        .filter(|p| (p[0], p[1], p[2]) == color)
        .count()
}

#[test]
fn dashed_and_dotted_lines_leave_gaps_and_show_them_in_the_legend() {
    // The same horizontal line, solid, dashed and dotted, each alone in a panel.
    let drawn = |style: LineStyle, label: &str| {
        let mut panel = Panel::new("", "", "");
        panel.x_range = Some((0.0, 100.0));
        panel.y_range = Some((0.0, 1.0));
        panel.series =
            vec![Series::line(label, vec![(0.0, 0.5), (100.0, 0.5)], 2).with_line_style(style)];
        let (rgb, _) = render_rgb(&Figure::new("", vec![panel], 1, (600, 460))).unwrap();
        pixels_of(&rgb, skfacl_plot::palette_color(2))
    };
    let solid = drawn(LineStyle::Solid, "");
    let dashed = drawn(LineStyle::Dashed, "");
    let dotted = drawn(LineStyle::Dotted, "");
    // 9 on, 5 off: about 9/14 of the solid line; 2 on, 4 off: about a third.
    let share = |n: usize| n as f64 / solid as f64;
    assert!(solid > 500, "{solid}");
    assert!((0.55..0.75).contains(&share(dashed)), "{}", share(dashed));
    assert!((0.2..0.45).contains(&share(dotted)), "{}", share(dotted));
    // The legend key is broken the same way: labelled, the dashed series gains
    // fewer pixels than the solid one does.
    let solid_key = drawn(LineStyle::Solid, "key") - solid;
    let dashed_key = drawn(LineStyle::Dashed, "key") - dashed;
    assert!(
        0 < dashed_key && dashed_key < solid_key,
        "{dashed_key} {solid_key}"
    );
    // In the SVG a dashed line is several paths, a solid one is one.
    let svg = |style| {
        let mut panel = Panel::new("", "", "");
        panel.series =
            vec![Series::line("", vec![(0.0, 0.0), (10.0, 0.0)], 2).with_line_style(style)];
        render_svg(&Figure::new("", vec![panel], 1, (600, 460))).unwrap()
    };
    let lines = |text: String| text.matches("<polyline").count();
    assert!(lines(svg(LineStyle::Dashed)) > lines(svg(LineStyle::Solid)) + 10);
}
