use rollchain_host::sim::*;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let l: usize = a[1].parse().unwrap();
    let c: f64 = a[2].parse().unwrap();
    let dt: f64 = a[3].parse().unwrap();
    let steps: u64 = a[4].parse().unwrap();
    let mut s = Scene::new(l, 0.4, 0.3, c, dt, steps);
    if a.len() > 5 { s.omega0 = a[5].split(',').map(|x| x.parse().unwrap()).collect(); }
    let mut ch = build(&s).unwrap();
    let every = steps / 20;
    let mut f = DynForces::default();
    for n in 0..steps {
        if let Err(e) = ch.step(Some(&mut f)) { println!("{e}"); break; }
        if n % every == 0 { println!("{:8.3} {:?} N={:?}", ch.time(), ch.omega().iter().map(|x| (x*1000.0).round()/1000.0).collect::<Vec<_>>(), f.normal.iter().map(|x| (x*1000.0).round()/1000.0).collect::<Vec<_>>()); }
    }
}
