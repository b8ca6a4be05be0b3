use rollchain_host::exact;
use rollchain_host::precision::{measure, scenes, steppers};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).cloned().unwrap_or_default();
    for ps in scenes() {
        if !which.is_empty() && ps.name != which { continue; }
        let t0 = std::time::Instant::now();
        let ex = exact::integrate(&ps.scene, ps.t_end);
        println!("{}: {} events {:?} in {:?}; locks {:?}", ps.name, ex.events, ex.outcome, t0.elapsed(), &ex.locks[..ex.locks.len().min(12)]);
        println!("  exact end {:?}", ex.omega_at(ps.t_end).iter().map(|x| (x*1e6).round()/1e6).collect::<Vec<_>>());
        for st in steppers(1e-3) {
            for dt in [0.1, 0.01, 0.001] {
                let m = measure(&ps, &ex, st, dt, 0.1);
                println!("  {:22} dt {:6} max {:.2e} mean {:.2e} lock {:.2e} end {:.2e} t {:.2e} {}", m.stepper, dt, m.err_max, m.err_mean, m.lock_err, m.end_err, m.run_time, m.status);
            }
        }
    }
}
