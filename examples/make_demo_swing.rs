//! Writes `assets/demo_swing.json`, the demonstration that the baseball swing imitates.
//!
//! The demonstration is a hand-designed, deliberately faulty swing: each joint moves through key
//! poses (wind-up, contact, follow-through) along quintic segments (rest → contact with a set
//! velocity and zero acceleration → rest), sampled at 500 Hz. It tops the ball, the commonest
//! fault of a beginner's swing: the bat meets the ball above its centre and sends a low liner
//! with topspin a short way into fair territory, so that learning has a real fault to fix (as the
//! paper's imitated swing did). The key poses were chosen for arm7's human strength (its weak
//! wrists hold the bat against gravity) by a seeded random search: first swings of every kind
//! that hit the ball fair without striking anything, then perturbations of the longest of them
//! (21 m) that top the ball; this is the first of those that carry 6–7 m.
//!
//! Run: `cargo run --release --example make_demo_swing [OUT.json]`

use std::io::Write;

/// Joint names, in the URDF's order.
const JOINTS: [&str; 7] = nac_sim::sim::model::SHIPPED_ARM_JOINTS;
/// Duration (s), time of the contact key (s) and sample period (s).
const DURATION: f64 = 0.736;
const CONTACT: f64 = 0.455;
const SAMPLE: f64 = 0.002;
/// Per joint: wind-up angle, angle and velocity at the contact key, follow-through angle (rad,
/// rad/s). The arm lags its targets, so the bat meets the ball after the key.
const KEYS: [[f64; 4]; 7] = [
    [-2.121, 0.074, 2.205, 0.327],   // shoulder_yaw: the swing
    [0.859, 0.840, -0.270, 0.730],   // shoulder_pitch: arm angled down at the ball
    [0.000, 0.191, 0.0, 0.000],      // shoulder_roll
    [-0.675, -0.064, 2.723, -0.437], // elbow: extends into contact
    [0.000, 0.383, 0.0, 0.000],      // wrist_roll
    [0.000, 0.338, 0.0, 0.000],      // wrist_pitch
    [-0.560, 0.124, 2.312, 0.361],   // wrist_yaw: uncocks into contact
];

/// Quintic from (p0, v0, a0 = 0) to (p1, v1, a1 = 0) over `h` seconds, evaluated at `s` seconds.
fn quintic(p0: f64, v0: f64, p1: f64, v1: f64, h: f64, s: f64) -> f64 {
    // Solve for c3..c5 with c0 = p0, c1 = v0, c2 = 0.
    let d = p1 - p0 - v0 * h;
    let e = v1 - v0;
    let c3 = (10.0 * d - 4.0 * e * h) / h.powi(3);
    let c4 = (-15.0 * d + 7.0 * e * h) / h.powi(4);
    let c5 = (6.0 * d - 3.0 * e * h) / h.powi(5);
    p0 + v0 * s + c3 * s.powi(3) + c4 * s.powi(4) + c5 * s.powi(5)
}

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "assets/demo_swing.json".to_string());
    let n = (DURATION / SAMPLE).round() as usize + 1;
    let mut times = Vec::with_capacity(n);
    let mut rows = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * SAMPLE;
        let row: Vec<f64> = KEYS
            .iter()
            .map(|&[start, contact, speed, end]| {
                if t <= CONTACT {
                    quintic(start, 0.0, contact, speed, CONTACT, t)
                } else {
                    quintic(contact, speed, end, 0.0, DURATION - CONTACT, t - CONTACT)
                }
            })
            .collect();
        times.push(t);
        rows.push(row);
    }
    let demo = serde_json::json!({
        "description": "Hand-designed demonstration swing for arm7 (holding the standard bat): quintic segments through wind-up, contact key (t = 0.455 s) and follow-through key poses, 500 Hz; it tops the ball. Written by examples/make_demo_swing.rs.",
        "joint_names": JOINTS,
        "time_s": times,
        "positions_rad": rows,
    });
    let mut file = std::fs::File::create(&out)?;
    writeln!(file, "{}", serde_json::to_string(&demo)?)?;
    eprintln!("wrote {out}: {n} samples of {} joints", JOINTS.len());
    Ok(())
}
