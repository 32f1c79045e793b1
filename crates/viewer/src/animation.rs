//! The page's playback as an animated GIF, for documents: frames drawn with
//! plotters' bitmap backend and the bundled font, colours mapped to one fixed
//! palette, and every frame after the first stored as its changed rectangle only
//! (unchanged pixels transparent), which keeps the file small. The same input gives
//! the same bytes.

use plotters::prelude::*;

use crate::Error;
use crate::episode::Episode;

/// The size and pace of an animation.
#[derive(Debug, Clone, PartialEq)]
pub struct GifOptions {
    /// Frame width (pixels).
    pub width: u32,
    /// Frame height (pixels).
    pub height: u32,
    /// Number of frames, evenly spread over the longest episode.
    pub frames: usize,
    /// Delay between frames (hundredths of a second); the last frame stays 2 s.
    pub delay: u16,
    /// The caption's first words (the time follows).
    pub title: String,
}

impl Default for GifOptions {
    fn default() -> Self {
        Self {
            width: 480,
            height: 400,
            frames: 60,
            delay: 8,
            title: String::new(),
        }
    }
}

const WHITE_RGB: (u8, u8, u8) = (255, 255, 255);
const EVADER: (u8, u8, u8) = (214, 39, 40);
const PURSUERS: [(u8, u8, u8); 6] = [
    (31, 119, 180),
    (44, 160, 44),
    (148, 103, 189),
    (140, 86, 75),
    (23, 190, 207),
    (188, 189, 34),
];

/// The fixed palette: white, greys, the agents' colours and their blends with
/// white (what antialiased text and thin lines produce). Index 0 is transparent.
fn palette() -> Vec<(u8, u8, u8)> {
    let mut colours = vec![(255, 0, 255), WHITE_RGB];
    for g in [0u8, 40, 80, 120, 160, 200, 230] {
        colours.push((g, g, g));
    }
    let blend = |c: (u8, u8, u8), w: f64| {
        let mix = |a: u8| (f64::from(a) * (1.0 - w) + 255.0 * w).round() as u8;
        (mix(c.0), mix(c.1), mix(c.2))
    };
    for c in std::iter::once(EVADER).chain(PURSUERS) {
        for w in [0.0, 0.35, 0.6, 0.82] {
            colours.push(blend(c, w));
        }
    }
    colours
}

fn nearest(palette: &[(u8, u8, u8)], r: u8, g: u8, b: u8) -> u8 {
    let mut best = (u32::MAX, 1u8);
    for (i, c) in palette.iter().enumerate().skip(1) {
        let d = |a: u8, b: u8| (i32::from(a) - i32::from(b)).unsigned_abs().pow(2);
        let dist = d(c.0, r) + d(c.1, g) + d(c.2, b);
        if dist < best.0 {
            // The palette has fewer than 256 entries.
            best = (dist, i as u8);
        }
    }
    best.1
}

/// Renders `episodes` (drawn together, as on the page) to an animated GIF.
///
/// # Errors
/// [`Error::Animation`] if there is nothing to draw, the options are out of range,
/// or drawing or encoding fails.
pub fn render_gif(episodes: &[Episode], options: &GifOptions) -> Result<Vec<u8>, Error> {
    let fail = |m: String| Error::Animation(m);
    if episodes.iter().all(Episode::is_empty) {
        return Err(fail("no episode to animate".into()));
    }
    if !(64..=2000).contains(&options.width) || !(64..=2000).contains(&options.height) {
        return Err(fail(format!(
            "frame size {}x{}: each side must be 64 to 2000 pixels",
            options.width, options.height
        )));
    }
    if !(1..=1000).contains(&options.frames) {
        return Err(fail(format!("{} frames: 1 to 1000", options.frames)));
    }
    skfacl_plot::register_bundled_font().map_err(|e| fail(e.to_string()))?;
    let palette = palette();
    let flat: Vec<u8> = palette.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
    let (w, h) = (options.width, options.height);
    let longest = episodes
        .iter()
        .filter(|e| !e.is_empty())
        .map(|e| e.times[e.len() - 1])
        .fold(f64::NEG_INFINITY, f64::max);
    let view = View::new(episodes, w, h);
    let mut out = Vec::new();
    {
        let width = u16::try_from(w).map_err(|e| fail(e.to_string()))?;
        let height = u16::try_from(h).map_err(|e| fail(e.to_string()))?;
        let mut encoder =
            gif::Encoder::new(&mut out, width, height, &flat).map_err(|e| fail(e.to_string()))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| fail(e.to_string()))?;
        let mut previous: Option<Vec<u8>> = None;
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        for f in 0..options.frames {
            let t = if options.frames == 1 {
                longest
            } else {
                longest * f as f64 / (options.frames - 1) as f64
            };
            draw_frame(&mut rgb, &view, episodes, t, options).map_err(fail)?;
            let indexed: Vec<u8> = rgb
                .chunks_exact(3)
                .map(|p| nearest(&palette, p[0], p[1], p[2]))
                .collect();
            let mut frame = match &previous {
                None => gif::Frame {
                    width,
                    height,
                    buffer: std::borrow::Cow::Borrowed(&indexed),
                    ..gif::Frame::default()
                },
                Some(prev) => changed_rectangle(prev, &indexed, width, height),
            };
            frame.delay = if f + 1 == options.frames {
                200
            } else {
                options.delay
            };
            frame.dispose = gif::DisposalMethod::Keep;
            encoder
                .write_frame(&frame)
                .map_err(|e| fail(e.to_string()))?;
            drop(frame);
            previous = Some(indexed);
        }
    }
    Ok(out)
}

/// The pixels that changed from `prev` to `next`, in their bounding rectangle,
/// with the unchanged ones transparent (index 0).
fn changed_rectangle(prev: &[u8], next: &[u8], width: u16, height: u16) -> gif::Frame<'static> {
    let w = usize::from(width);
    let (mut x0, mut y0, mut x1, mut y1) = (w, usize::from(height), 0, 0);
    for (i, (a, b)) in prev.iter().zip(next).enumerate() {
        if a != b {
            let (x, y) = (i % w, i / w);
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        // Nothing changed: one transparent pixel.
        (x0, y0, x1, y1) = (0, 0, 0, 0);
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buffer.push(if prev[i] == next[i] { 0 } else { next[i] });
        }
    }
    // The rectangle lies inside the frame, whose sides fit in u16.
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        transparent: Some(0),
        buffer: std::borrow::Cow::Owned(buffer),
        ..gif::Frame::default()
    }
}

/// World to pixel coordinates: every episode's points fit, equal scales.
struct View {
    x0: f64,
    y0: f64,
    scale: f64,
    ox: f64,
    oy: f64,
    height: f64,
}

impl View {
    fn new(episodes: &[Episode], w: u32, h: u32) -> Self {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for e in episodes {
            let tracks = std::iter::once(&e.evader).chain(e.pursuers.iter().map(|p| &p.track));
            for t in tracks {
                for (&x, &y) in t.x.iter().zip(&t.y) {
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                }
            }
            if let Some(g) = e.goal {
                (x0, x1) = (x0.min(g.x - g.radius), x1.max(g.x + g.radius));
                (y0, y1) = (y0.min(g.y - g.radius), y1.max(g.y + g.radius));
            }
        }
        let span = (x1 - x0).max(y1 - y0).max(1e-9);
        let pad = 0.06 * span;
        let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
        // 30 pixels at the top for the caption.
        let (w, h) = (f64::from(w), f64::from(h) - 30.0);
        let scale = (w / (x1 - x0)).min(h / (y1 - y0));
        Self {
            x0,
            y0,
            scale,
            ox: (w - scale * (x1 - x0)) / 2.0,
            oy: (h - scale * (y1 - y0)) / 2.0,
            height: h + 30.0,
        }
    }

    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        (
            (self.ox + (x - self.x0) * self.scale).round() as i32,
            (self.height - self.oy - (y - self.y0) * self.scale).round() as i32,
        )
    }
}

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn draw_frame(
    buffer: &mut [u8],
    view: &View,
    episodes: &[Episode],
    t: f64,
    options: &GifOptions,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let root =
        BitMapBackend::with_buffer(buffer, (options.width, options.height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let caption = if options.title.is_empty() {
        format!("t = {t:.1} s")
    } else {
        format!("{}   t = {t:.1} s", options.title)
    };
    root.draw(&Text::new(
        caption,
        (8, 6),
        ("sans-serif", 16).into_font().color(&BLACK),
    ))
    .map_err(|e| err(&e))?;
    let arrow = 0.05 * f64::from(options.width.min(options.height));
    for (j, e) in episodes.iter().enumerate() {
        if e.is_empty() {
            continue;
        }
        let k = e.times.partition_point(|&s| s <= t).saturating_sub(1);
        if let Some(g) = e.goal {
            let centre = view.px(g.x, g.y);
            let r = (g.radius * view.scale).round().max(2.0) as i32;
            root.draw(&Circle::new(
                centre,
                r,
                rgb((44, 160, 44)).mix(0.25).filled(),
            ))
            .map_err(|e| err(&e))?;
        }
        let stride = e.len().div_ceil(2000).max(1);
        let path = |track: &crate::episode::Track| -> Vec<(i32, i32)> {
            let mut pts: Vec<(i32, i32)> = (0..k)
                .step_by(stride)
                .map(|q| view.px(track.x[q], track.y[q]))
                .collect();
            pts.push(view.px(track.x[k], track.y[k]));
            pts
        };
        // The second and later episodes: thinner, lighter lines.
        let (width, shade) = if j == 0 { (2, 0.0) } else { (1, 0.35) };
        let colour = |c: (u8, u8, u8)| {
            let mix = |a: u8| (f64::from(a) * (1.0 - shade) + 255.0 * shade).round() as u8;
            rgb((mix(c.0), mix(c.1), mix(c.2)))
        };
        let heading = |x: f64, y: f64, h: f64, c: RGBColor| -> Result<(), String> {
            let (sx, sy) = view.px(x, y);
            let tip = (
                sx + (arrow * h.cos()).round() as i32,
                sy - (arrow * h.sin()).round() as i32,
            );
            root.draw(&PathElement::new(vec![(sx, sy), tip], c.stroke_width(2)))
                .map_err(|e| err(&e))?;
            root.draw(&Circle::new((sx, sy), 3, c.filled()))
                .map_err(|e| err(&e))
        };
        root.draw(&PathElement::new(
            path(&e.evader),
            colour(EVADER).stroke_width(width),
        ))
        .map_err(|e| err(&e))?;
        for (i, p) in e.pursuers.iter().enumerate() {
            let c = colour(PURSUERS[i % PURSUERS.len()]);
            root.draw(&PathElement::new(path(&p.track), c.stroke_width(width)))
                .map_err(|e| err(&e))?;
        }
        let (ex, ey) = (e.evader.x[k], e.evader.y[k]);
        for (i, p) in e.pursuers.iter().enumerate() {
            let c = colour(PURSUERS[i % PURSUERS.len()]);
            let (px, py) = (p.track.x[k], p.track.y[k]);
            if let (Some(vp), Some(ve)) = (p.track.speed, e.evader.speed)
                && vp < ve
                && j == 0
            {
                let l2 = (vp / ve).powi(2);
                // Eq. (14): the circle of points the pursuer reaches no later than
                // the evader, around the pursuer.
                let (cx, cy) = ((px - l2 * ex) / (1.0 - l2), (py - l2 * ey) / (1.0 - l2));
                let r = l2.sqrt() * (ex - px).hypot(ey - py) / (1.0 - l2) * view.scale;
                if r < 4.0 * f64::from(options.width) {
                    root.draw(&Circle::new(view.px(cx, cy), r.round() as i32, c.mix(0.5)))
                        .map_err(|e| err(&e))?;
                }
            }
            heading(px, py, p.track.heading[k], c)?;
        }
        heading(ex, ey, e.evader.heading[k], colour(EVADER))?;
        let legend = format!("{}{}", if j == 0 { "" } else { "lighter: " }, e.label);
        let y = options.height as i32 - 18 * (episodes.len() - j) as i32;
        root.draw(&Text::new(
            legend,
            (8, y),
            ("sans-serif", 13).into_font().color(&colour((40, 40, 40))),
        ))
        .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::{PursuerTrack, Track};

    fn episode(n: usize) -> Episode {
        let line = |x0: f64, vx: f64, y0: f64, vy: f64, speed: f64| Track {
            x: (0..n).map(|k| x0 + vx * k as f64).collect(),
            y: (0..n).map(|k| y0 + vy * k as f64).collect(),
            heading: vec![vy.atan2(vx); n],
            speed: Some(speed),
        };
        Episode {
            label: "test".into(),
            times: (0..n).map(|k| k as f64).collect(),
            evader: line(0.0, 5.0, 0.0, 0.0, 5.0),
            pursuers: vec![PursuerTrack {
                track: line(50.0, -2.0, 40.0, -3.0, 13f64.sqrt()),
                ..PursuerTrack::default()
            }],
            capture_distance: None,
            goal: None,
        }
    }

    /// The default options but the number of frames.
    fn frames(frames: usize) -> GifOptions {
        GifOptions {
            frames,
            ..GifOptions::default()
        }
    }

    #[test]
    fn a_gif_is_deterministic_animated_and_of_the_asked_size() {
        let options = frames(5);
        let a = render_gif(&[episode(30)], &options).unwrap();
        let b = render_gif(&[episode(30)], &options).unwrap();
        assert_eq!(a, b);
        assert_eq!(&a[..6], b"GIF89a");
        assert_eq!(u16::from_le_bytes([a[6], a[7]]), 480);
        assert_eq!(u16::from_le_bytes([a[8], a[9]]), 400);
        // Decoded, the frames differ (the agents move).
        let mut decoder = gif::DecodeOptions::new();
        decoder.set_color_output(gif::ColorOutput::Indexed);
        let mut reader = decoder.read_info(&a[..]).unwrap();
        let mut frames = 0;
        while let Some(frame) = reader.read_next_frame().unwrap() {
            frames += 1;
            assert!(frame.width > 0);
        }
        assert_eq!(frames, 5);
    }

    #[test]
    fn bad_options_are_refused_by_name() {
        let options = frames(0);
        let e = render_gif(&[episode(3)], &options).unwrap_err();
        assert!(e.to_string().contains("0 frames"), "{e}");
        let e = render_gif(&[], &GifOptions::default()).unwrap_err();
        assert!(e.to_string().contains("no episode"), "{e}");
    }
}
