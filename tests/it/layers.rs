//! The library's dependencies run one way: each top-level module of `src/` has a layer, and a
//! module may name (`crate::…`, outside comments) only modules of lower layers. The order, bottom
//! first, is [`LAYERS`]; docs/architecture.md states it. A new module fails here until it is
//! given its place.

use std::path::Path;

use crate::common::root;

/// The library's top-level modules, bottom layer first.
const LAYERS: [&str; 19] = [
    "error",       // the error type
    "json",        // JSON helpers
    "rng",         // seeded streams
    "panic_guard", // a dependency's panic turned into an error
    "files",       // atomic writes, versioned JSON, run locks: no task, learner or run
    "assets",      // the shipped files, compiled in
    "control",     // linear-quadratic optimal control
    "policy",      // linear-Gaussian policies
    "dmp",         // movement primitives
    "sim",         // physics: nothing of learning
    "rollout",     // the Task trait and the episode runner
    "learn",       // learners: no task
    "tasks",       // tasks: no learner
    "train",       // the learning loop and its run state
    "saved",       // formats that know tasks and runs: policy files, checkpoints
    "experiment",  // configured runs of each task
    "compare",     // learners over seeds
    "record",      // Rerun recordings: observers of all the above
    "config",      // configuration layering, at the top
];

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level modules `text` names as `crate::NAME`, outside comments.
fn named_modules(text: &str) -> Vec<String> {
    let mut named = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            let after = &rest[at + "crate::".len()..];
            let name: String = after
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() && !named.contains(&name) {
                named.push(name);
            }
            rest = after;
        }
    }
    named
}

#[test]
fn every_module_names_only_modules_below_it() {
    let src = root().join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let declared: Vec<&str> = lib
        .lines()
        .filter_map(|l| {
            let l = l.trim().strip_prefix("pub ").unwrap_or(l.trim());
            l.strip_prefix("mod ")?.strip_suffix(';')
        })
        .collect();
    for module in &declared {
        assert!(
            LAYERS.contains(module),
            "src/lib.rs declares module '{module}', which has no layer: give it its place in LAYERS and docs/architecture.md"
        );
    }
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut violations = Vec::new();
    let mut checked = 0;
    for file in files {
        let relative = file.strip_prefix(&src).unwrap();
        let top = relative
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = top.strip_suffix(".rs").unwrap_or(&top).to_string();
        // The binary's edge (main.rs, cli/) and the crate root sit above every layer.
        let Some(rank) = LAYERS.iter().position(|m| *m == module) else {
            continue;
        };
        checked += 1;
        let text = std::fs::read_to_string(&file).unwrap();
        for named in named_modules(&text) {
            match LAYERS.iter().position(|m| *m == named) {
                Some(r) if r > rank => violations.push(format!(
                    "src/{} ({module}) names crate::{named}, a higher layer",
                    relative.display()
                )),
                _ => {}
            }
        }
    }
    assert!(checked > 50, "only {checked} source files checked");
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}

#[test]
fn the_check_sees_a_name_in_code_and_not_in_comments() {
    let text = "use crate::sim::scene;\n/// see [`crate::train`]\nlet x = crate::files::load(p); // crate::record\n";
    assert_eq!(named_modules(text), ["sim", "files"]);
}
