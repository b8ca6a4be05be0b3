use rollchain::*;
fn main() {
    let p = Params::new(0.4, 0.3).unwrap();
    let mut ch = Chain::<f64, 4>::new(p, Control::Total, Constant::new(1.6).unwrap(), 0.1).unwrap()
        .with_stepper(Regularized::<f64, Ramp>::implicit(1e-3).unwrap());
    for n in 0..5 { let r = ch.step(); println!("{n} {:?} {:?}", r, ch.omega()); if r.is_err() {break;} }
}
