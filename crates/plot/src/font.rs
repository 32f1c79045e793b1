//! The bundled font: DejaVu Sans, registered as plotters' `sans-serif` so that PNG
//! text renders without a system font library.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::Error;

/// DejaVu Sans, bundled so that PNG text renders without system fonts. Its
/// licence ships beside it (`assets/fonts/DejaVu-LICENSE.txt`).
const DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
/// Registers the bundled DejaVu Sans as plotters' `sans-serif` font (once per
/// process; later calls are free). [`render`](crate::render) calls it; call it yourself only if
/// you draw with plotters directly.
///
/// # Errors
/// [`Error::Font`] if the bundled font does not parse (a corrupt build).
pub fn register_bundled_font() -> Result<(), Error> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if registered {
        Ok(())
    } else {
        Err(Error::Font {
            name: "DejaVuSans.ttf",
        })
    }
}
