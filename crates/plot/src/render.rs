//! Rendering a figure: to SVG and PNG files ([`render`](crate::render)), or to memory
//! ([`render_svg`], [`render_rgb`]).

use std::path::{Path, PathBuf};

use plotters::prelude::{BitMapBackend, DrawingBackend, IntoDrawingArea, SVGBackend};

use crate::Error;
use crate::draw;
use crate::figure::Figure;
use crate::font::register_bundled_font;
use crate::plan::Plan;

/// Renders `figure` to `<stem>.svg` and `<stem>.png` and returns both paths, in
/// that order. The suffixes are appended to the stem's file name
/// (`out/fig9.case1` gives `out/fig9.case1.svg`); the directory must exist.
///
/// Both images are drawn in memory first, so a drawing error touches no file;
/// each file is then replaced atomically, so no half-written file ever remains.
///
/// # Errors
/// - [`Error::NoPanels`], [`Error::ZeroColumns`], [`Error::PanelSize`],
///   [`Error::CanvasTooLarge`], [`Error::AxisRange`]: the figure is invalid.
/// - [`Error::InvalidStem`]: `stem` names no file.
/// - [`Error::Io`]: a file could not be written (the SVG may already have been
///   replaced when the PNG fails).
/// - [`Error::Draw`], [`Error::Font`]: plotters failed.
pub fn render(figure: &Figure, stem: &Path) -> Result<[PathBuf; 2], Error> {
    let svg_path = with_suffix(stem, "svg")?;
    let png_path = with_suffix(stem, "png")?;
    let svg = render_svg(figure)?;
    let (rgb, (width, height)) = render_rgb(figure)?;
    skfacl_io::write_atomic(&svg_path, svg.as_bytes()).map_err(|source| Error::Io {
        path: svg_path.clone(),
        source,
    })?;
    skfacl_io::write_atomic_with(&png_path, |temp| {
        // Create the file ourselves first, so that a missing or read-only
        // directory is reported as the I/O error it is.
        std::fs::File::create(temp)?;
        let mut backend = BitMapBackend::new(temp, (width, height));
        backend
            .blit_bitmap((0, 0), (width, height), &rgb)
            .and_then(|()| backend.present())
            .map_err(|error| std::io::Error::other(error.to_string()))
    })
    .map_err(|source| Error::Io {
        path: png_path.clone(),
        source,
    })?;
    Ok([svg_path, png_path])
}

/// Renders `figure` to an SVG document in memory.
///
/// # Errors
/// As [`render`](crate::render), except for file errors.
pub fn render_svg(figure: &Figure) -> Result<String, Error> {
    register_bundled_font()?;
    let plan = Plan::new(figure)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, plan.canvas).into_drawing_area();
        draw::figure(&root, figure, &plan, draw::Target::Svg).map_err(draw_error("SVG", figure))?;
    }
    Ok(svg)
}

/// Renders `figure` to an RGB buffer (3 bytes per pixel, row-major) and returns
/// it with the canvas size.
///
/// # Errors
/// As [`render`](crate::render), except for file errors.
pub fn render_rgb(figure: &Figure) -> Result<(Vec<u8>, (u32, u32)), Error> {
    register_bundled_font()?;
    let plan = Plan::new(figure)?;
    let (width, height) = plan.canvas;
    // Bounded by MAX_CANVAS_PIXELS, checked in Plan::new.
    let mut rgb = vec![0; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, plan.canvas).into_drawing_area();
        draw::figure(&root, figure, &plan, draw::Target::Bitmap)
            .map_err(draw_error("PNG", figure))?;
    }
    Ok((rgb, plan.canvas))
}

/// The [`Error::Draw`] for a plotters failure drawing `figure` as `format`.
fn draw_error<'a, E: std::fmt::Display>(
    format: &'static str,
    figure: &'a Figure,
) -> impl FnOnce(E) -> Error + 'a {
    move |error| Error::Draw {
        format,
        title: figure.title.clone(),
        message: error.to_string(),
    }
}

/// `stem` with `.suffix` appended to its file name.
fn with_suffix(stem: &Path, suffix: &str) -> Result<PathBuf, Error> {
    let name = stem.file_name().ok_or_else(|| Error::InvalidStem {
        stem: stem.to_path_buf(),
    })?;
    let mut name = name.to_os_string();
    name.push(".");
    name.push(suffix);
    Ok(stem.with_file_name(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_are_appended_to_the_file_name() {
        let path = with_suffix(Path::new("out/fig9.case1"), "svg").unwrap();
        assert_eq!(path, Path::new("out/fig9.case1.svg"));
        assert!(matches!(
            with_suffix(Path::new(".."), "svg"),
            Err(Error::InvalidStem { .. })
        ));
    }
}
