use nac_sim::swing::*;
fn main() {
    for (spe, dt) in [
        (20.0, 0.03),
        (20.0, 0.01),
        (40.0, 0.01),
        (40.0, 0.02),
        (80.0, 0.01),
    ] {
        for rate in [1000.0, 250.0] {
            let mut config = SwingConfig::default();
            config.control.rate_hz = rate;
            config.control.stiffness_per_effort = spe;
            config.control.damping_time = dt;
            let setup = SwingSetup::load(config).unwrap();
            let r = run_swing(&setup, &setup.dmp.weights, true).unwrap();
            let tr = r.trace.unwrap();
            let mut s = String::new();
            for j in 0..7 {
                let e: Vec<f64> =
                    tr.q.iter()
                        .zip(&tr.q_des)
                        .filter(|(_, d)| d[j].is_finite())
                        .map(|(q, d)| (q[j] - d[j]).abs())
                        .collect();
                let max = e.iter().copied().fold(0.0, f64::max);
                let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
                s += &format!(" {:.3}/{:.3}", max, rms);
            }
            println!(
                "spe {spe} dt {dt} rate {rate}: {s}  dist {:.2} exit {:.2}",
                r.outcome.flight_distance_m, r.outcome.exit_speed_mps
            );
        }
    }
}
