//! The summary of a comparison: per algorithm, the median and interquartile range over seeds of
//! the final and the best score, the episodes each run needed to reach 50 % and 90 % of the best
//! improvement any run made, and the learning curves as median and quartile bands; written as
//! JSON, CSV and a Markdown table.

use serde::{Deserialize, Serialize};

use crate::compare::{CompareSpec, PairFile};
use crate::files::VersionedFile;
use crate::learn::Algorithm;

/// The q-quantile (0 ≤ q ≤ 1) of `values` by linear interpolation between order statistics
/// (NaNs ignored); NaN when there are none.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let x = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x.fract());
    let next = v[(i + 1).min(v.len() - 1)];
    v[i] + (next - v[i]) * f
}

/// Quartiles (25 %, 50 %, 75 %) of `values`.
pub fn quartiles(values: &[f64]) -> [f64; 3] {
    [
        quantile(values, 0.25),
        quantile(values, 0.5),
        quantile(values, 0.75),
    ]
}

/// An algorithm's learning curves over its seeds: quartiles of the score at each curve point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Exploring episodes before each point.
    pub episodes: Vec<usize>,
    /// 25 % of the score.
    #[serde(with = "crate::json::nan_as_null_vec")]
    pub p25: Vec<f64>,
    /// Median.
    #[serde(with = "crate::json::nan_as_null_vec")]
    pub median: Vec<f64>,
    /// 75 %.
    #[serde(with = "crate::json::nan_as_null_vec")]
    pub p75: Vec<f64>,
}

/// One algorithm's row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlgorithmRow {
    /// The algorithm.
    pub algorithm: Algorithm,
    /// Runs (seeds).
    pub runs: usize,
    /// Runs that failed (diverged); the figures are over the others.
    pub failed: usize,
    /// Exploring rollouts per update.
    pub rollouts: usize,
    /// Quartiles of the final score.
    pub final_score: [f64; 3],
    /// Quartiles of the best score of each run.
    pub best_score: [f64; 3],
    /// Median episodes to 50 % of the best improvement, over the runs that reached it.
    #[serde(with = "crate::json::nan_as_null")]
    pub episodes_to_50: f64,
    /// Runs that reached 50 %.
    pub reached_50: usize,
    /// Median episodes to 90 % of the best improvement, over the runs that reached it.
    #[serde(with = "crate::json::nan_as_null")]
    pub episodes_to_90: f64,
    /// Runs that reached 90 %.
    pub reached_90: usize,
    /// The curves' quartiles.
    pub band: Band,
}

/// The summary of a comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareTable {
    /// What ran.
    pub spec: CompareSpec,
    /// What the score is.
    pub score: String,
    /// The best score of any run.
    pub best_of_all: f64,
    /// The score the targets are measured against when given (`compare --reference`: the best
    /// known, e.g. from long runs); absent: [`Self::best_of_all`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
    /// One row per algorithm, in the spec's order.
    pub rows: Vec<AlgorithmRow>,
}

impl VersionedFile for CompareTable {
    const FORMAT: &'static str = "nac-sim compare";
    const VERSION: u32 = 1;
}

/// The first episodes count at which `run` reached `fraction` of the way from its initial score
/// to `best_of_all` (NaN if never).
fn episodes_to(run: &PairFile, fraction: f64, best_of_all: f64) -> f64 {
    let Some(&initial) = run.score.first() else {
        return f64::NAN;
    };
    let target = initial + fraction * (best_of_all - initial);
    run.episodes
        .iter()
        .zip(&run.score)
        .find(|(_, s)| **s >= target)
        .map_or(f64::NAN, |(e, _)| *e as f64)
}

fn best(run: &PairFile) -> f64 {
    run.score
        .iter()
        .copied()
        .filter(|s| s.is_finite())
        .fold(f64::NEG_INFINITY, f64::max)
}

impl CompareTable {
    /// The score a run's targets lead to: its initial score plus 50 % and 90 % of the way to
    /// this, the reference given or else the best of all runs.
    pub fn target(&self) -> f64 {
        self.reference.unwrap_or(self.best_of_all)
    }
}

/// Summarises the runs of `spec` (every pair, in the spec's order), the targets measured against
/// `reference` when given, else against the best score of any run.
pub fn summarize(
    spec: &CompareSpec,
    runs: &[PairFile],
    score: &str,
    reference: Option<f64>,
) -> CompareTable {
    let best_of_all = runs.iter().map(best).fold(f64::NEG_INFINITY, f64::max);
    let target = reference.unwrap_or(best_of_all);
    let rows = spec
        .algorithms
        .iter()
        .map(|&algorithm| {
            let all: Vec<&PairFile> = runs.iter().filter(|r| r.algorithm == algorithm).collect();
            let mine: Vec<&PairFile> = all
                .iter()
                .copied()
                .filter(|r| r.failure.is_none())
                .collect();
            let finals: Vec<f64> = mine
                .iter()
                .map(|r| r.score.last().copied().unwrap_or(f64::NAN))
                .collect();
            let bests: Vec<f64> = mine.iter().map(|r| best(r)).collect();
            let to = |f: f64| -> (f64, usize) {
                let e: Vec<f64> = mine
                    .iter()
                    .map(|r| episodes_to(r, f, target))
                    .filter(|e| !e.is_nan())
                    .collect();
                (quantile(&e, 0.5), e.len())
            };
            let (episodes_to_50, reached_50) = to(0.5);
            let (episodes_to_90, reached_90) = to(0.9);
            let points = mine.iter().map(|r| r.score.len()).min().unwrap_or(0);
            let at = |k: usize| -> [f64; 3] {
                quartiles(&mine.iter().map(|r| r.score[k]).collect::<Vec<_>>())
            };
            let q: Vec<[f64; 3]> = (0..points).map(at).collect();
            AlgorithmRow {
                algorithm,
                runs: all.len(),
                failed: all.len() - mine.len(),
                rollouts: mine.first().map_or(0, |r| r.rollouts),
                final_score: quartiles(&finals),
                best_score: quartiles(&bests),
                episodes_to_50,
                reached_50,
                episodes_to_90,
                reached_90,
                band: Band {
                    episodes: mine
                        .first()
                        .map(|r| r.episodes[..points].to_vec())
                        .unwrap_or_default(),
                    p25: q.iter().map(|x| x[0]).collect(),
                    median: q.iter().map(|x| x[1]).collect(),
                    p75: q.iter().map(|x| x[2]).collect(),
                },
            }
        })
        .collect();
    CompareTable {
        spec: spec.clone(),
        score: score.to_string(),
        best_of_all,
        reference,
        rows,
    }
}

impl CompareTable {
    /// The table in Markdown: median [25 %, 75 %] of the final and best scores, median episodes
    /// to 50 % and 90 % of the best improvement (with the runs that got there).
    pub fn markdown(&self) -> String {
        let fmt3 = |q: &[f64; 3]| format!("{:.2} [{:.2}, {:.2}]", q[1], q[0], q[2]);
        let reach = |e: f64, n: usize, of: usize| {
            if n == 0 {
                format!("— (0/{of})")
            } else {
                format!("{e:.0} ({n}/{of})")
            }
        };
        let mut out = format!(
            "| algorithm | rollouts/update | failed | final {s}: median [IQR] | best {s}: median [IQR] | episodes to 50 % | episodes to 90 % |\n|---|---|---|---|---|---|---|\n",
            s = self.score
        );
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {} | {}/{} | {} | {} | {} | {} |\n",
                r.algorithm.name(),
                r.rollouts,
                r.failed,
                r.runs,
                fmt3(&r.final_score),
                fmt3(&r.best_score),
                reach(r.episodes_to_50, r.reached_50, r.runs),
                reach(r.episodes_to_90, r.reached_90, r.runs),
            ));
        }
        out
    }

    /// Every run's curve as CSV: `algorithm,seed,episodes,score`.
    pub fn csv(runs: &[PairFile]) -> String {
        let mut out = String::from("algorithm,seed,episodes,score\n");
        for r in runs {
            for (e, s) in r.episodes.iter().zip(&r.score) {
                out.push_str(&format!("{},{},{e},{s}\n", r.algorithm.name(), r.seed));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::CompareTask;

    fn run(algorithm: Algorithm, seed: u64, score: &[f64], spec: &CompareSpec) -> PairFile {
        PairFile {
            spec: spec.clone(),
            algorithm,
            seed,
            rollouts: 10,
            episodes: (0..score.len()).map(|i| 10 * i).collect(),
            score: score.to_vec(),
            failure: None,
        }
    }

    #[test]
    fn failed_runs_are_counted_and_left_out_of_the_figures() {
        let spec = CompareSpec {
            task: CompareTask::Toy,
            algorithms: vec![Algorithm::Enac, Algorithm::Gpomdp],
            seeds: vec![1, 2, 3],
            episodes: 20,
        };
        let mut runs = vec![
            run(Algorithm::Enac, 1, &[0.0, 5.0, 10.0], &spec),
            run(Algorithm::Enac, 2, &[0.0, 9.0, 9.0], &spec),
            run(Algorithm::Enac, 3, &[0.0, 2.0, 4.0], &spec),
            run(Algorithm::Gpomdp, 1, &[0.0, 1.0, 2.0], &spec),
            run(Algorithm::Gpomdp, 2, &[], &spec),
            run(Algorithm::Gpomdp, 3, &[0.0, 3.0, 6.0], &spec),
        ];
        runs[4].failure = Some("simulation diverged".into());
        let t = summarize(&spec, &runs, "return", None);
        assert_eq!(t.best_of_all, 10.0);
        assert_eq!(t.target(), 10.0);
        let (enac, gpomdp) = (&t.rows[0], &t.rows[1]);
        assert_eq!((enac.runs, enac.failed), (3, 0));
        assert_eq!((gpomdp.runs, gpomdp.failed), (3, 1));
        assert_eq!(enac.final_score, [6.5, 9.0, 9.5]);
        assert_eq!(gpomdp.final_score, [3.0, 4.0, 5.0]);
        // 50 % of the way to 10: enac seeds 1 and 2 at 10 episodes (seed 3 never); gpomdp seed 3 at 20.
        assert_eq!((enac.episodes_to_50, enac.reached_50), (10.0, 2));
        assert_eq!((gpomdp.episodes_to_50, gpomdp.reached_50), (20.0, 1));
        assert_eq!(enac.band.median, vec![0.0, 5.0, 9.0]);
        assert!(t.markdown().contains("| gpomdp | 10 | 1/3 |"));

        // Measured against a reference of 20 (a best known above every run's): 50 % is 10, which
        // only enac seed 1 reached (at 20 episodes); 90 % nobody.
        let r = summarize(&spec, &runs, "return", Some(20.0));
        assert_eq!((r.best_of_all, r.target()), (10.0, 20.0));
        assert_eq!((r.rows[0].episodes_to_50, r.rows[0].reached_50), (20.0, 1));
        assert_eq!(r.rows[0].reached_90, 0);
        assert_eq!(r.rows[0].final_score, enac.final_score);
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        assert_eq!(quantile(&[3.0, 1.0, 2.0, 4.0], 0.5), 2.5);
        assert_eq!(quantile(&[3.0, 1.0, 2.0, 4.0], 0.25), 1.75);
        assert_eq!(quantile(&[5.0], 0.75), 5.0);
        assert!(quantile(&[], 0.5).is_nan());
        assert_eq!(quantile(&[f64::NAN, 1.0, 3.0], 0.5), 2.0);
    }
}
