//! TEMPORARY STUB of the plot API (replaced by the real module from branch `plot`).
#![allow(missing_docs, unused_variables)]
use std::path::{Path, PathBuf};

pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
}
pub struct Marker {
    pub x: f64,
    pub label: String,
}
#[derive(Default)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
    pub log_x: bool,
}
#[derive(Default)]
pub struct ContourMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub z_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<Vec<f64>>,
    pub log_x: bool,
    pub log_y: bool,
    pub levels: Option<Vec<f64>>,
}
#[derive(Debug, thiserror::Error)]
#[error("plot stub")]
pub struct PlotError;
pub fn line_chart(chart: &LineChart, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let p = stem.with_extension("png");
    std::fs::write(&p, b"stub").map_err(|_| PlotError)?;
    Ok(vec![stem.with_extension("svg"), p])
}
pub fn contour_map(map: &ContourMap, stem: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let p = stem.with_extension("png");
    std::fs::write(&p, b"stub").map_err(|_| PlotError)?;
    Ok(vec![stem.with_extension("svg"), p])
}
