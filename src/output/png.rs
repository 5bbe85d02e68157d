//! The figure library: every picture is drawn once onto a [`canvas::Canvas`] and written
//! both as PNG (`tiny-skia`, twice the logical resolution) and as SVG beside it, text
//! from the embedded DejaVu Sans font (`assets/fonts/`), so a figure renders the same on
//! any machine, with or without system fonts, and the same inputs give the same bytes.

pub mod canvas;
pub mod colormap;
pub mod contour;
pub mod disk;
pub mod figure;
pub mod heatmap;
pub mod legend;
pub mod line_chart;
pub mod marks;
pub mod pareto;
pub mod place;
pub mod power_curve;
pub mod raster;
pub mod svg;
pub mod text;
pub mod ticks;
pub mod xy;

#[cfg(test)]
mod tests;
