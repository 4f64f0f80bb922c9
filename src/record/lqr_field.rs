//! The LQR's vanilla and natural gradient fields over (k, σ) as unit arrows (as in the paper's
//! Fig. 1), with the path the learner took.

use rerun::{Arrows2D, Color, LineStrips2D, Points2D, RecordingStream};

use crate::error::Result;
use crate::learn::analytic_lqr::FieldPoint;
use crate::record::paths::LQR_FIELD;
use crate::record::recorder::recording_error;

/// Logs the fields under `lqr_field/` and the learning path through `path` ((k, σ) per update).
pub fn log_gradient_field(
    stream: &RecordingStream,
    field: &[FieldPoint],
    path: &[[f64; 2]],
) -> Result<()> {
    let err = |e| recording_error(LQR_FIELD, e);
    let unit = |v: [f64; 2]| {
        let n = v[0].hypot(v[1]);
        if n > 0.0 {
            [(0.04 * v[0] / n) as f32, (0.04 * v[1] / n) as f32]
        } else {
            [0.0, 0.0]
        }
    };
    let origins: Vec<[f32; 2]> = field.iter().map(|p| [p.k as f32, p.sigma as f32]).collect();
    for (name, color, natural) in [
        ("vanilla", Color::from_rgb(220, 80, 60), false),
        ("natural", Color::from_rgb(60, 120, 220), true),
    ] {
        let vectors: Vec<[f32; 2]> = field
            .iter()
            .map(|p| unit(if natural { p.natural } else { p.vanilla }))
            .collect();
        stream
            .log_static(
                format!("{LQR_FIELD}/{name}_gradient"),
                &Arrows2D::from_vectors(vectors)
                    .with_origins(origins.clone())
                    .with_colors([color]),
            )
            .map_err(err)?;
    }
    let path: Vec<[f32; 2]> = path.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
    let ends: Vec<[f32; 2]> = path
        .first()
        .into_iter()
        .chain(path.last())
        .copied()
        .collect();
    stream
        .log_static(
            format!("{LQR_FIELD}/start_and_end"),
            &Points2D::new(ends).with_radii([0.02]),
        )
        .map_err(err)?;
    stream
        .log_static(format!("{LQR_FIELD}/learned"), &LineStrips2D::new([path]))
        .map_err(err)?;
    Ok(())
}
