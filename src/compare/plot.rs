//! The comparison's learning curves as a PNG: each algorithm's median score against exploring
//! episodes with its interquartile band, drawn by plotters into an RGB buffer and encoded by png.
//! Text uses the DejaVu Sans font shipped in `assets/fonts` (embedded; no system fonts needed).

use std::io::BufWriter;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::compare::CompareTable;
use crate::error::{Error, Result};
use crate::files::write_owned;

/// The plot's size (pixels).
pub const PLOT_SIZE: (u32, u32) = (1200, 720);

/// The same palette as the recording (Okabe & Ito).
const COLOURS: [(u8, u8, u8); 8] = [
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (230, 159, 0),
    (86, 180, 233),
    (240, 228, 66),
    (0, 0, 0),
];

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Internal(format!("plotting the comparison: {e}"))
}

/// Draws `table`'s curves and writes them to `path` as a PNG (atomically).
pub fn write_png(table: &CompareTable, title: &str, path: &Path) -> Result<()> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| plot_error("the embedded font does not load"))?;
    let (w, h) = PLOT_SIZE;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    draw(table, title, &mut rgb)?;
    write_owned(path, &encode_png(&rgb, w, h)?)
}

/// The range of the plot's axes: exploring episodes (0 to the longest run) and the scores' range
/// over every band, padded by 5 %.
fn axes(table: &CompareTable) -> (f64, (f64, f64)) {
    let finite = |v: &f64| v.is_finite();
    let all = table
        .rows
        .iter()
        .flat_map(|r| r.band.p25.iter().chain(&r.band.p75).copied().filter(finite));
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let pad = 0.05 * (hi - lo);
    let x_max = table
        .rows
        .iter()
        .filter_map(|r| r.band.episodes.last())
        .max()
        .copied()
        .unwrap_or(1)
        .max(1) as f64;
    (x_max, (lo - pad, hi + pad))
}

/// Draws the chart into the RGB buffer `rgb` of [`PLOT_SIZE`].
fn draw(table: &CompareTable, title: &str, rgb: &mut [u8]) -> Result<()> {
    let root = BitMapBackend::with_buffer(rgb, PLOT_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error)?;
    let (x_max, (lo, hi)) = axes(table);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max, lo..hi)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("exploring episodes")
        .y_desc(table.score.as_str())
        .x_label_formatter(&|x| format!("{x:.0}"))
        .label_style(("sans-serif", 18))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(plot_error)?;
    for (k, row) in table.rows.iter().enumerate() {
        let (r, g, b) = COLOURS[k % COLOURS.len()];
        let colour = RGBColor(r, g, b);
        let band = &row.band;
        let points = |values: &[f64]| -> Vec<(f64, f64)> {
            band.episodes
                .iter()
                .zip(values)
                .filter(|(_, v)| v.is_finite())
                .map(|(e, v)| (*e as f64, *v))
                .collect()
        };
        let mut area = points(&band.p25);
        area.extend(points(&band.p75).into_iter().rev());
        chart
            .draw_series(std::iter::once(Polygon::new(area, colour.mix(0.18))))
            .map_err(plot_error)?;
        chart
            .draw_series(LineSeries::new(
                points(&band.median),
                colour.stroke_width(3),
            ))
            .map_err(plot_error)?
            .label(format!(
                "{} (median, IQR shaded; {} runs)",
                row.algorithm.name(),
                row.runs
            ))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", 18))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error)?;
    root.present().map_err(plot_error)
}

/// The RGB buffer `rgb` of `w` × `h` pixels as PNG bytes.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(BufWriter::new(&mut bytes), w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(plot_error)?;
        writer.write_image_data(rgb).map_err(plot_error)?;
        writer.finish().map_err(plot_error)?;
    }
    Ok(bytes)
}
