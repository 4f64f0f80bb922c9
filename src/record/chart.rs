//! A learning curve drawn as static 2D geometry under `chart/`: readable on any timeline (the
//! swings play on `sim_time`, where time series logged on `update` do not show), re-drawn as the
//! run goes. Chart coordinates: 100 units wide, 60 high, y pointing down.

use rerun::{Color, LineStrips2D, Points2D, RecordingStream};

use crate::error::Result;
use crate::record::recorder::recording_error;

use crate::record::paths::CHART;
const WIDTH: f64 = 100.0;
const HEIGHT: f64 = 60.0;

/// One line of the chart.
pub struct Series<'a> {
    /// Legend text.
    pub name: &'a str,
    /// Colour (RGBA).
    pub rgba: [u8; 4],
    /// Line width (chart units).
    pub width: f32,
    /// (x, y) points in data units.
    pub points: Vec<(f64, f64)>,
    /// Whether the legend names it.
    pub legend: bool,
}

/// A round axis maximum at or above `v` (1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten, so
/// that five ticks fall on round values).
fn nice_ceiling(v: f64) -> f64 {
    if v.is_nan() || v <= 0.0 || v.is_infinite() {
        return 1.0;
    }
    let p = 10f64.powf(v.log10().floor());
    [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|c| *c >= v)
        .unwrap_or(10.0 * p)
}

/// Draws `series` against axes labelled `x_label` and `y_label` (data from 0 to the largest
/// value, rounded up).
pub fn log_chart(
    rec: &RecordingStream,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<()> {
    let all = series.iter().flat_map(|s| s.points.iter());
    let x_max = nice_ceiling(all.clone().map(|p| p.0).fold(0.0, f64::max));
    let y_max = nice_ceiling(all.map(|p| p.1).fold(0.0, f64::max));
    let at = |x: f64, y: f64| [(WIDTH * x / x_max) as f32, (-HEIGHT * y / y_max) as f32];
    let log = |name: &str, arch: &dyn rerun::AsComponents| {
        let entity = format!("{CHART}/{name}");
        rec.log_static(entity.as_str(), arch)
            .map_err(|e| recording_error(&entity, e))
    };
    let grey = Color::from_rgb(120, 120, 120);
    let ticks = 5;
    let grid: Vec<Vec<[f32; 2]>> = (0..=ticks)
        .map(|i| {
            let y = y_max * i as f64 / ticks as f64;
            vec![at(0.0, y), at(x_max, y)]
        })
        .collect();
    log(
        "grid",
        &LineStrips2D::new(grid)
            .with_radii([0.08])
            .with_colors([Color::from_unmultiplied_rgba(120, 120, 120, 70)]),
    )?;
    log(
        "axes",
        &LineStrips2D::new([vec![at(0.0, y_max), at(0.0, 0.0), at(x_max, 0.0)]])
            .with_radii([0.2])
            .with_colors([grey]),
    )?;
    let (mut marks, mut labels) = (Vec::new(), Vec::new());
    for i in 0..=ticks {
        let (x, y) = (
            x_max * i as f64 / ticks as f64,
            y_max * i as f64 / ticks as f64,
        );
        marks.push([at(x, 0.0)[0], 3.0]);
        labels.push(format!("{x}"));
        marks.push([-6.0, at(0.0, y)[1]]);
        labels.push(format!("{y}"));
    }
    marks.push([(WIDTH / 2.0) as f32, 8.0]);
    labels.push(x_label.to_string());
    marks.push([-6.0, (-HEIGHT - 6.0) as f32]);
    labels.push(y_label.to_string());
    marks.push([(WIDTH / 2.0) as f32, (-HEIGHT - 10.0) as f32]);
    labels.push(title.to_string());
    log(
        "labels",
        &Points2D::new(marks)
            .with_radii([0.01])
            .with_colors([grey])
            .with_labels(labels),
    )?;
    let mut k = 0;
    for s in series {
        let color = Color::from_unmultiplied_rgba(s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]);
        let name = s.name.to_lowercase().replace([' ', ','], "_");
        log(
            &format!("series/{name}"),
            &LineStrips2D::new([s.points.iter().map(|p| at(p.0, p.1)).collect::<Vec<_>>()])
                .with_radii([s.width])
                .with_colors([color]),
        )?;
        if !s.legend {
            continue;
        }
        // The legend: one labelled dot per series, in the plot's lower right corner (learning
        // curves rise, leaving it empty).
        k += 1;
        log(
            &format!("legend/{name}"),
            &Points2D::new([[(WIDTH * 0.62) as f32, (2.0 - 6.0 * k as f64) as f32]])
                .with_radii([1.2])
                .with_colors([color])
                .with_labels([s.name]),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::nice_ceiling;

    #[test]
    fn axis_maxima_are_round() {
        assert_eq!(nice_ceiling(17.3), 20.0);
        assert_eq!(nice_ceiling(3000.0), 3000.0);
        assert_eq!(nice_ceiling(3100.0), 4000.0);
        assert_eq!(nice_ceiling(0.0), 1.0);
        assert_eq!(nice_ceiling(5.0), 5.0);
    }
}
