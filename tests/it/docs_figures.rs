//! The docs' figures cannot drift: every table of measured results in README.md and docs/ is
//! what `scripts/figures.py` renders from `docs/figures/*.json`, and the deterministic figures
//! (the default run's report, the imitation swing, the flight model against measured balls, the
//! baseball and toy comparisons, the drive's accuracy), run afresh with this build's binary,
//! give that JSON to the last digit (wall times and thread counts aside). A change that moves a
//! distance, a golden or a median fails here until the figures are regenerated
//! (`scripts/figures.py run NAME`, docs/figures.md). About 3 minutes on 2 cores.

use std::process::Command;

use super::common;

#[test]
fn the_docs_hold_the_figures_a_fresh_run_gives() {
    let out = Command::new("python3")
        .arg(common::root().join("scripts/figures.py"))
        .args([
            "check",
            "--fresh",
            "--nac-sim",
            env!("CARGO_BIN_EXE_nac-sim"),
        ])
        .current_dir(common::root())
        .output()
        .expect("python3 runs scripts/figures.py");
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        common::stderr(&out)
    );
}

/// The check fails on a table edited by hand: a copy of the docs with one figure changed.
#[test]
fn a_table_edited_by_hand_fails_the_check() {
    let out = Command::new("python3")
        .arg(common::root().join("scripts/figures.py"))
        .args(["selftest"])
        .current_dir(common::root())
        .output()
        .expect("python3 runs scripts/figures.py");
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        common::stderr(&out)
    );
}
