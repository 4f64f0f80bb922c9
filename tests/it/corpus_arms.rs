//! The URDF corpus's arms beyond the ten of `any_arm.rs` (`tests/fixtures/corpus_arms.json`: each
//! with the end link a user would pick and only the options its description needs), as shipped,
//! 300 episodes of the defaults, seed 1. Each must end as its entry expects: `learns` (the carry
//! up at least 1.5×, the demonstration meeting the ball within 0.1 m of the sweet spot),
//! `refused` (exit code 2 with a one-line reason before any swing), or `short`
//! (it swings and hits, below 1.5×; the entry says why). The table is docs/robots.md's
//! (`scripts/figures.py run corpus_arms`). With `NAC_SIM_LONG=1` and the corpus
//! (`NAC_SIM_URDF_CORPUS`); about 20 minutes on 2 cores.

use crate::any_arm::bat_length;
use crate::common;
use crate::urdf_corpus::corpus;

use nac_sim::tasks::baseball::SwingConfig;
use nac_sim::tasks::baseball::demo::SWEET_SPOT_TOLERANCE;

/// The carry an arm must reach, in multiples of its demonstration's.
const LEARNED_RATIO: f64 = 1.5;

#[test]
fn every_corpus_arm_learns_or_is_refused_as_its_entry_says() {
    if std::env::var_os("NAC_SIM_LONG").is_none() {
        eprintln!("note: the corpus arms' 300-episode runs need NAC_SIM_LONG=1; skipped");
        return;
    }
    let Some(corpus) = corpus() else { return };
    let fixture = common::root().join("tests/fixtures/corpus_arms.json");
    let list: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&fixture).unwrap()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut wrong = Vec::new();
    for (k, arm) in list["arms"].as_array().unwrap().iter().enumerate() {
        let text = |key: &str| arm[key].as_str().unwrap_or_default().to_string();
        let (name, expect) = (text("name"), text("expect"));
        let summary = dir.path().join(format!("arm{k}.json"));
        let urdf = corpus.join(text("urdf"));
        let mut args = vec![
            "baseball".to_string(),
            "--urdf".into(),
            urdf.display().to_string(),
            "--end-link".into(),
            text("end_link"),
            "--episodes".into(),
            "300".into(),
            "--seed".into(),
            "1".into(),
            "--no-rrd".into(),
            "--run-dir".into(),
            format!("arm{k}.run"),
            "--policy-out".into(),
            format!("arm{k}.policy.json"),
            "--summary".into(),
            summary.display().to_string(),
        ];
        for option in arm["options"].as_array().into_iter().flatten() {
            args.push(option.as_str().unwrap().into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = common::nac_sim(dir.path(), &args);
        let stderr = common::stderr(&out);
        let (got, detail) = if out.status.success() {
            let s: serde_json::Value =
                serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
            let carry = |v: &serde_json::Value| v["flight_distance_m"].as_f64().unwrap();
            let (a, b) = (carry(&s["initial_swing"]), carry(&s["final_swing"]));
            // The demonstration meets the ball on the bat's sweet spot.
            let stdout = String::from_utf8_lossy(&out.stdout);
            let from_tip = bat_length(&stdout)
                - s["initial_swing"]["impact_from_knob_m"]
                    .as_f64()
                    .unwrap_or(f64::NAN);
            let sweet_spot = SwingConfig::default().scene.impact.sweet_spot_from_tip;
            assert!(
                (from_tip - sweet_spot).abs() <= SWEET_SPOT_TOLERANCE,
                "{name}: the demonstration meets the ball {from_tip:.3} m from the tip, the sweet spot is {sweet_spot} m"
            );
            let outcome = if b >= LEARNED_RATIO * a {
                "learns"
            } else {
                "short"
            };
            (
                outcome,
                format!(
                    "{a:.2} → {b:.2} m ({:.2}×), contact {from_tip:.3} m from the tip",
                    b / a
                ),
            )
        } else {
            let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
            assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
            assert!(
                lines.len() == 1 && lines[0].starts_with("error: ") && !stderr.contains("panicked"),
                "{name}: a refusal is one line: {stderr}"
            );
            ("refused", lines[0].to_string())
        };
        println!("| {name} | {got} | {detail} |");
        if got != expect {
            wrong.push(format!(
                "{name}: {got} ({detail}), its entry expects {expect}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
