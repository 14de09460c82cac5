//! From a figure to bytes (PNG or SVG). Every figure draws through one generic function, so a
//! chart, a bar chart, an X–Y plot and a schematic come out the same in both formats. Nothing
//! here touches a file: the caller writes the bytes (the CLI through its one writer).

use crate::raster::Raster;
use crate::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The largest side and area a figure may have: beyond them a PNG would be hundreds of
/// megabytes of pixels, which no caller means.
pub const MAX_SIDE: u32 = 16_000;
pub const MAX_PIXELS: u64 = 100_000_000;

/// What a figure is rendered as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    /// The format a file's extension names (`.png` or `.svg`, any case).
    pub fn from_path(path: &Path) -> Result<Format, PlotError> {
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(PlotError::UnknownFormat { path: path.to_path_buf() }),
        }
    }
}

/// A figure that draws itself on any plotters backend.
pub(crate) trait Figure {
    /// Whether there is anything to draw; an empty figure is an error, not a blank page.
    fn is_empty(&self) -> bool;
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Refuses sizes that are zero or that would allocate an absurd bitmap.
pub fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE || width as u64 * height as u64 > MAX_PIXELS {
        return Err(PlotError::TooLarge { width, height });
    }
    Ok(())
}

pub(crate) fn render(fig: &impl Figure, format: Format, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    check_size(width, height)?;
    if fig.is_empty() {
        return Err(PlotError::Empty);
    }
    crate::font::register_font();
    match format {
        Format::Png => {
            let mut rgb = vec![0u8; width as usize * height as usize * 3];
            {
                let root = Raster::new(BitMapBackend::with_buffer(&mut rgb, (width, height))).into_drawing_area();
                fig.draw(&root).map_err(PlotError::Draw)?;
                root.present().map_err(|e| PlotError::Draw(e.to_string()))?;
            }
            encode_png(&rgb, width, height)
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
                fig.draw(&root).map_err(PlotError::Draw)?;
                root.present().map_err(|e| PlotError::Draw(e.to_string()))?;
            }
            Ok(svg.into_bytes())
        }
    }
}

fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::with_capacity(rgb.len() / 8);
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Charts are mostly flat paper and thin lines: adaptive filtering and the default
    // compression make them about five times smaller than raw. The strongest took Figure 4's
    // chart from 51.2 to 51.0 kB for 15–20 ms more, most of a whole `run` command
    // (BENCHMARKS.md); the fastest made it 125 kB.
    encoder.set_compression(png::Compression::Default);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let fail = |e: png::EncodingError| PlotError::Draw(format!("PNG encoding: {e}"));
    let mut writer = encoder.write_header().map_err(fail)?;
    writer.write_image_data(rgb).map_err(fail)?;
    writer.finish().map_err(fail)?;
    Ok(out)
}
