//! The embedded font: DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`),
//! registered with plotters' `ab_glyph` text renderer for the families the charts use, so PNG
//! text never depends on fonts installed on the machine.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::error::PlotError;

/// DejaVu Sans 2.37 (Book), from Debian's `fonts-dejavu-core`, unmodified.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The family every chart uses.
pub(crate) const FAMILY: &str = "sans-serif";

/// Register the font once per process (later calls are free).
pub(crate) fn ensure() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        ["sans-serif", "serif", "monospace"].iter().all(|family| {
            plotters::style::register_font(family, FontStyle::Normal, DEJAVU_SANS).is_ok()
        })
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Format {
            path: "assets/DejaVuSans.ttf (embedded)".into(),
            reason: "the embedded font does not parse".into(),
        })
    }
}
