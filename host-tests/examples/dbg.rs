use rollchain_host::exact;
use rollchain_host::sim::{build, Scene, StepperChoice, Drive};
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|x| x.parse().unwrap()).collect();
    let (l, mu, mup, c, dt, t_end) = (a[0] as usize, a[1], a[2], a[3], a[4], a[5]);
    let scene = Scene::new(l, mu, mup, c, dt, (t_end/dt) as u64).with_stepper(StepperChoice::Implicit);
    let ex = exact::integrate(&scene, t_end);
    println!("events {} outcome {:?} locks {:?}", ex.events, ex.outcome, ex.locks);
    for s in &ex.segments { println!("seg {:.6}..{:.6} w0 {:?} a {:?}", s.t0, s.t1, s.omega0, s.a0.iter().zip(&s.a1).map(|(x,y)| x + c*y).collect::<Vec<_>>()); }
    let mut ch = build(&scene).unwrap();
    let _ = Drive::Constant(rollchain::Constant::new(1.0).unwrap());
    for n in 1..=scene.steps { ch.step(None).unwrap(); let t = n as f64*dt; let e = ex.omega_at(t); let err = ch.omega().iter().zip(&e).map(|(x,y)| (x-y).abs()).fold(0.0, f64::max); if err > 1e-9 || n < 3 { println!("t {t:.3} w {:?} exact {:?} err {err:.2e}", ch.omega(), e); if err > 1e-9 {break;} } }
}
