//! Writing one figure to both backends (`<stem>.svg`, `<stem>.png`).

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::PlotError;
use crate::font;

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Size in pixels (SVG user units).
    fn size(&self) -> (u32, u32);
    /// Draw on `root`, which is already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// `<stem>.<ext>` (the stem may itself contain dots).
pub(crate) fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s = OsString::from(stem.as_os_str());
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Draw `fig` into `<stem>.svg` and `<stem>.png`.
pub(crate) fn write<F: Figure>(fig: &F, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    font::ensure()?;
    if let Some(d) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(PlotError::io("create", d))?;
    }
    let (svg, png) = (with_ext(stem, "svg"), with_ext(stem, "png"));
    let draw_err = |path: &Path| {
        let path = path.to_path_buf();
        move |message: String| PlotError::Draw { path, message }
    };
    {
        let root = SVGBackend::new(&svg, fig.size()).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| e.to_string())
            .map_err(draw_err(&svg))?;
        crate::rich::svg_metrics(|| fig.draw(&root)).map_err(draw_err(&svg))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(draw_err(&svg))?;
    }
    {
        let root = BitMapBackend::new(&png, fig.size()).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| e.to_string())
            .map_err(draw_err(&png))?;
        fig.draw(&root).map_err(draw_err(&png))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(draw_err(&png))?;
    }
    Ok(vec![svg, png])
}
