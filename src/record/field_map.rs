//! The field seen from above, in 2D under `field/`: foul lines, distance arcs with labels, the
//! tee, and landing points. Map coordinates: x along the field direction (m), y the
//! lateral position with left field up (the world's −Y, since 2D views point y down).

use rerun::{Color, LineStrips2D, Points2D, RecordingStream};

use crate::error::Result;
use crate::record::recorder::recording_error;

use crate::record::paths::FIELD_MAP;

/// A map reach that shows a ball landing `distance_m` from the tee with room around it (m).
pub fn reach_for(distance_m: f64) -> f64 {
    (1.4 * distance_m).max(10.0)
}

/// A world point (x, y) on the map.
pub fn on_map(x: f64, y: f64) -> [f32; 2] {
    [x as f32, -y as f32]
}

/// Logs the static map out to `reach_m`: foul lines, distance arcs (every 5 m, or 10 m beyond
/// 50 m) with labels along the left foul line, the tee.
pub fn log_field_map(rec: &RecordingStream, reach_m: f64) -> Result<()> {
    let half = std::f64::consts::FRAC_PI_4;
    let spacing = if reach_m > 50.0 { 10.0 } else { 5.0 };
    let rings = (reach_m / spacing).ceil().max(1.0) as usize;
    let reach = spacing * rings as f64 + 1.0;
    let foul: Vec<Vec<[f32; 2]>> = [half, -half]
        .iter()
        .map(|a| vec![on_map(0.0, 0.0), on_map(reach * a.cos(), reach * a.sin())])
        .collect();
    let entity = format!("{FIELD_MAP}/foul_lines");
    rec.log_static(
        entity.as_str(),
        &LineStrips2D::new(foul)
            .with_colors([Color::from_rgb(235, 235, 235)])
            .with_radii([0.08]),
    )
    .map_err(|e| recording_error(&entity, e))?;
    let arcs: Vec<Vec<[f32; 2]>> = (1..=rings)
        .map(|k| {
            let r = spacing * k as f64;
            (0..=40)
                .map(|i| {
                    let a = -half + 2.0 * half * i as f64 / 40.0;
                    on_map(r * a.cos(), r * a.sin())
                })
                .collect()
        })
        .collect();
    let entity = format!("{FIELD_MAP}/distance_arcs");
    rec.log_static(
        entity.as_str(),
        &LineStrips2D::new(arcs)
            .with_colors([Color::from_rgb(150, 170, 130)])
            .with_radii([0.04]),
    )
    .map_err(|e| recording_error(&entity, e))?;
    let entity = format!("{FIELD_MAP}/distance_labels");
    let (marks, labels): (Vec<[f32; 2]>, Vec<String>) = (1..=rings)
        .map(|k| {
            let r = spacing * k as f64;
            (on_map(r * half.cos(), r * half.sin()), format!("{r:.0} m"))
        })
        .unzip();
    rec.log_static(
        entity.as_str(),
        &Points2D::new(marks)
            .with_radii([0.05])
            .with_colors([Color::from_rgb(150, 170, 130)])
            .with_labels(labels),
    )
    .map_err(|e| recording_error(&entity, e))?;
    let entity = format!("{FIELD_MAP}/tee");
    rec.log_static(
        entity.as_str(),
        &Points2D::new([on_map(0.0, 0.0)])
            .with_radii([0.3])
            .with_colors([Color::from_rgb(30, 30, 30)]),
    )
    .map_err(|e| recording_error(&entity, e))
}

/// Logs landing points (world x, y in m) under `field/<name>`, static: `strong` ones large and
/// labelled, the others small and faint.
pub fn log_landings(
    rec: &RecordingStream,
    name: &str,
    points: &[[f64; 2]],
    labels: Option<Vec<String>>,
    strong: bool,
) -> Result<()> {
    let entity = format!("{FIELD_MAP}/{name}");
    let mut arch = Points2D::new(points.iter().map(|p| on_map(p[0], p[1])));
    arch = if strong {
        arch.with_radii([0.45])
            .with_colors([Color::from_rgb(230, 40, 40)])
    } else {
        arch.with_radii([0.15])
            .with_colors([Color::from_unmultiplied_rgba(255, 170, 0, 90)])
    };
    if let Some(labels) = labels {
        arch = arch.with_labels(labels);
    }
    rec.log_static(entity.as_str(), &arch)
        .map_err(|e| recording_error(&entity, e))
}

/// Logs a ball's ground track (world points, m) under `field/<name>`, static.
pub fn log_track(rec: &RecordingStream, name: &str, track: &[[f64; 2]]) -> Result<()> {
    let entity = format!("{FIELD_MAP}/{name}");
    rec.log_static(
        entity.as_str(),
        &LineStrips2D::new([track.iter().map(|p| on_map(p[0], p[1])).collect::<Vec<_>>()])
            .with_radii([0.06])
            .with_colors([Color::from_rgb(255, 200, 40)]),
    )
    .map_err(|e| recording_error(&entity, e))
}
