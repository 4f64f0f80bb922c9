use nac_sim::swing::*;
fn main() {
    let setup = SwingSetup::load(SwingConfig::default()).unwrap();
    let t = std::time::Instant::now();
    let r = run_swing(&setup, &setup.dmp.weights, true).unwrap();
    let el = t.elapsed();
    println!("{:#?}\neffort {}  wall {:?}", r.outcome, r.effort, el);
    let tr = r.trace.unwrap();
    let n = tr.q.len();
    let mut worst = vec![0.0f64; 7];
    for k in 1..n { for j in 0..7 { worst[j] = worst[j].max((tr.q[k][j]-tr.q_des[k][j]).abs()); } }
    println!("max tracking error per joint {:?}", worst);
    for k in (0..n).step_by(50) { println!("t={:.3} q={:?} qdes={:?} ball={:?}", tr.time[k], tr.q[k].iter().map(|v| (v*100.0).round()/100.0).collect::<Vec<_>>(), tr.q_des[k].iter().map(|v| (v*100.0).round()/100.0).collect::<Vec<_>>(), tr.ball[k]); }
}
