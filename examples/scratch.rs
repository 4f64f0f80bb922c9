use nac_sim::learn::*;
use nac_sim::policy::*;
use nac_sim::tasks::motor_toy::*;
use nac_sim::train::*;
fn main() {
    let pool = thread_pool(2).unwrap();
    let task = MotorToy::new(MotorToyConfig::default()).unwrap();
    let (_w, jstar) = task.optimum();
    let j0 = task.cost(&vec![0.0; 10]);
    let thr = jstar + 0.05 * (j0 - jstar);
    for sigma in [1.0, 5.0] {
    for alpha in [1.0, 10.0, 100.0, 1e3, 1e4, 1e5] {
        let policy = Policy::new(1, 10, vec![0.0; 10], Exploration::Action { sigma: Sigma::Fixed { sigma } }, 0.0).unwrap();
        let lc = LearnerConfig { algorithm: Algorithm::Gpomdp, step: StepRule::Fixed { alpha }, ..Default::default() };
        let mut run = Run::new(policy, lc.build().unwrap());
        let cfg = TrainConfig { updates: 3000, rollouts: 10, seed: 1, evaluation_rollouts: 1 };
        let t = std::time::Instant::now();
        if let Err(e) = run.train(&task, &cfg, &pool, &mut []) { println!("alpha {alpha} err {e}"); continue; }
        let hit = run.curve.iter().find(|p| -p.evaluation_return <= thr).map(|p| p.episodes);
        let c: Vec<f64> = run.curve.iter().step_by(500).map(|p| (-p.evaluation_return).round()).collect();
        println!("gpomdp sigma {sigma} alpha {alpha}: hit {hit:?} curve {c:?} wall {:?}", t.elapsed());
    }}
}
