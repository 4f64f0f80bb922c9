//! Recording a comparison of learners: each algorithm's median learning curve with its
//! interquartile band, on the `episodes` timeline and as a chart that reads on any timeline,
//! with the table and the command that made it as text.

use rerun::{Color, RecordingStream, Scalars, SeriesLines, TextDocument};

use crate::compare::CompareTable;
use crate::error::Result;
use crate::record::chart::{Series, log_chart};
use crate::record::layouts::send_compare_layout;
use crate::record::paths;
use crate::record::recorder::recording_error;

/// Distinct colours for up to eight algorithms (Okabe & Ito's colour-blind-safe palette).
const PALETTE: [[u8; 3]; 8] = [
    [0, 114, 178],
    [213, 94, 0],
    [0, 158, 115],
    [204, 121, 167],
    [230, 159, 0],
    [86, 180, 233],
    [240, 228, 66],
    [0, 0, 0],
];

/// Logs `table` with the `command` that made it.
pub fn log_comparison(rec: &RecordingStream, table: &CompareTable, command: &str) -> Result<()> {
    let names: Vec<&str> = table.rows.iter().map(|r| r.algorithm.name()).collect();
    send_compare_layout(
        rec,
        &names,
        table.best_of_all >= 0.0 && table.spec.task.score_in_metres(),
    )?;
    let mut series = Vec::new();
    for (k, row) in table.rows.iter().enumerate() {
        let [r, g, b] = PALETTE[k % PALETTE.len()];
        let name = row.algorithm.name();
        for (part, values, width, alpha) in [
            ("p25", &row.band.p25, 1.0, 110),
            ("median", &row.band.median, 2.5, 255),
            ("p75", &row.band.p75, 1.0, 110),
        ] {
            let entity = format!("{}/{name}/{part}", paths::COMPARE);
            rec.log_static(
                entity.as_str(),
                &SeriesLines::new()
                    .with_names([format!("{name} {part}")])
                    .with_colors([Color::from_unmultiplied_rgba(r, g, b, alpha)])
                    .with_widths([width]),
            )
            .map_err(|e| recording_error(&entity, e))?;
            for (e, v) in row.band.episodes.iter().zip(values.iter()) {
                if !v.is_finite() {
                    continue;
                }
                rec.set_time_sequence("episodes", *e as i64);
                rec.log(entity.as_str(), &Scalars::single(*v))
                    .map_err(|e| recording_error(&entity, e))?;
            }
            series.push((
                format!("{name} {part}"),
                [r, g, b, alpha],
                part == "median",
                values,
            ));
        }
    }
    let chart: Vec<Series<'_>> = table
        .rows
        .iter()
        .zip(series.chunks(3))
        .flat_map(|(row, parts)| {
            parts
                .iter()
                .map(move |(label, rgba, median, values)| Series {
                    name: if *median {
                        row.algorithm.name()
                    } else {
                        label.as_str()
                    },
                    rgba: *rgba,
                    width: if *median { 0.6 } else { 0.2 },
                    points: row
                        .band
                        .episodes
                        .iter()
                        .zip(values.iter())
                        .filter(|(_, v)| v.is_finite())
                        .map(|(e, v)| (*e as f64, v.max(0.0)))
                        .collect(),
                    legend: *median,
                })
        })
        .collect();
    if table.spec.task.score_in_metres() {
        log_chart(
            rec,
            "median and interquartile range over seeds",
            "episodes",
            &table.score,
            &chart,
        )?;
    }
    let text = format!(
        "**{} learners on {}, {} seeds, {} episodes each**\n\n```\n{command}\n```\n\n{}",
        table.rows.len(),
        table.spec.task.name(),
        table.spec.seeds.len(),
        table.spec.episodes,
        table.markdown()
    );
    rec.log_static(paths::COMPARE_TABLE, &TextDocument::from_markdown(text))
        .map_err(|e| recording_error(paths::COMPARE_TABLE, e))
}
