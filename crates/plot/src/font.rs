//! The one font: DejaVu Sans, embedded and registered once, so no system font or library is
//! needed (the raster text path reads the same bytes).

use plotters::style::FontStyle;
use std::sync::Once;

static FONT: Once = Once::new();

/// DejaVu Sans, embedded: no system font or library is needed.
pub(crate) const FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded DejaVu Sans as the `sans-serif` family, once per process.
pub(crate) fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = FONT_BYTES;
        // The font is embedded and known good; a failure here would leave text undrawn, not
        // crash, so it is ignored.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}
