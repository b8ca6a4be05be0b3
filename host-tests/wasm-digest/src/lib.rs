//! Digests of fixed kernel runs: FNV-1a over the bits of the final angular velocities and
//! angles. The same function is compiled natively and for `wasm32-unknown-unknown`; `.ci/run`
//! compares the two (`examples/digest.rs` natively, `digest.mjs` under Node.js), which shows
//! that the kernel computes the same bits on both targets, transcendentals (libm) included.

use rollchain::{
    Angles, Chain, Constant, Control, Float, Fluctuating, Implicit, Oscillating, Params,
    Regularized, Sign, Stepper, Tanh, WallFriction,
};

/// Number of cases [`digest`] knows.
pub const CASES: u32 = 9;

fn fnv(hash: u64, bits: u64) -> u64 {
    let mut h = hash;
    for byte in bits.to_le_bytes() {
        h ^= u64::from(byte);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn fold<F: Float, const L: usize>(omega: &[F; L], theta: &[F; L]) -> u64 {
    omega
        .iter()
        .chain(theta)
        .fold(0xcbf2_9ce4_8422_2325, |h, x| fnv(h, x.to_f64().to_bits()))
}

fn run<F: Float, const L: usize, S: rollchain::Compression<F>, M: Stepper<F, L>>(
    chain: &mut Chain<F, L, S, WallFriction<F>, Angles<F, L>, M>,
    steps: u64,
) -> u64 {
    for _ in 0..steps {
        if chain.step().is_err() {
            return 0;
        }
    }
    fold(chain.omega(), &chain.angles())
}

/// Number of cases, for the Node.js driver.
#[no_mangle]
pub extern "C" fn cases() -> u32 {
    CASES
}

/// Digest of case `case` (0..CASES), or 0 for an unknown case or a failed run.
/// 0: Fig. 7 at 1.4 (f64); 1: Fig. 8, 1.58 + 0.2 cos(0.2 t') (f64, libm cos);
/// 2: the same in f32; 3: L = 16 with wall friction and left control (f64);
/// 4: case 1 with the implicit stepper (f64); 5: the same in f32;
/// 6: Fig. 6's pair with the implicit regularised tanh law (f64, libm tanh);
/// 7: Fig. 7's chain under the fluctuating drive 1.58 +- 0.05, T = 5, seed 7 (f64, libm log,
/// sqrt, cos); 8: the same drive on the left force, implicit stepper, in f32.
#[no_mangle]
pub extern "C" fn digest(case: u32) -> u64 {
    let f64p = |mu, mu_plane, mu_wall| Params::with_wall_friction(mu, mu_plane, mu_wall);
    match case {
        0 => {
            let Ok(p) = f64p(0.4, 0.3, 0.0) else { return 0 };
            let Ok(c) = Constant::new(1.4) else { return 0 };
            match Chain::<f64, 4, _, _>::new(p, Control::Total, c, 0.01) {
                Ok(ch) => run(&mut ch.with_angles(), 6000),
                Err(_) => 0,
            }
        }
        1 => {
            let Ok(p) = f64p(0.4, 0.3, 0.0) else { return 0 };
            let Ok(c) = Oscillating::new(1.58, 0.2, 0.2) else {
                return 0;
            };
            match Chain::<f64, 4, _, _>::new(p, Control::Total, c, 0.015) {
                Ok(ch) => run(&mut ch.with_angles(), 20_000),
                Err(_) => 0,
            }
        }
        2 => {
            let Ok(p) = Params::<f32, _>::with_wall_friction(0.4f32, 0.3, 0.0) else {
                return 0;
            };
            let Ok(c) = Oscillating::new(1.58f32, 0.2, 0.2) else {
                return 0;
            };
            match Chain::<f32, 4, _, _>::new(p, Control::Total, c, 0.015) {
                Ok(ch) => run(&mut ch.with_angles(), 20_000),
                Err(_) => 0,
            }
        }
        3 => {
            let Ok(p) = f64p(0.1, 0.2, 0.1) else { return 0 };
            let Ok(c) = Constant::new(0.5) else { return 0 };
            match Chain::<f64, 16, _, _>::new(p, Control::Left, c, 0.01) {
                Ok(ch) => run(&mut ch.with_angles(), 3000),
                Err(_) => 0,
            }
        }
        4 => {
            let Ok(p) = f64p(0.4, 0.3, 0.0) else { return 0 };
            let Ok(c) = Oscillating::new(1.58, 0.2, 0.2) else {
                return 0;
            };
            match Chain::<f64, 4, _, _>::new(p, Control::Total, c, 0.015) {
                Ok(ch) => run(
                    &mut ch.with_stepper(Implicit::<4>::default()).with_angles(),
                    20_000,
                ),
                Err(_) => 0,
            }
        }
        5 => {
            let Ok(p) = Params::<f32, _>::with_wall_friction(0.4f32, 0.3, 0.0) else {
                return 0;
            };
            let Ok(c) = Oscillating::new(1.58f32, 0.2, 0.2) else {
                return 0;
            };
            match Chain::<f32, 4, _, _>::new(p, Control::Total, c, 0.015) {
                Ok(ch) => run(
                    &mut ch.with_stepper(Implicit::<4>::default()).with_angles(),
                    20_000,
                ),
                Err(_) => 0,
            }
        }
        6 => {
            let Ok(p) = f64p(0.4, 0.3, 0.0) else { return 0 };
            let Ok(c) = Constant::new(4.0) else { return 0 };
            let Ok(r) = Regularized::<f64, Tanh>::implicit(1e-3) else {
                return 0;
            };
            match Chain::<f64, 2, _, _>::new(p, Control::Total, c, 0.01) {
                Ok(ch) => run(&mut ch.with_stepper(r).with_angles(), 2000),
                Err(_) => 0,
            }
        }
        7 => {
            let Ok(p) = f64p(0.4, 0.3, 0.0) else { return 0 };
            let Ok(c) = Fluctuating::new(1.58, 0.05, 5.0, 7) else {
                return 0;
            };
            match Chain::<f64, 4, _, _>::new(p, Control::Total, c, 0.015) {
                Ok(ch) => run(&mut ch.with_angles(), 20_000),
                Err(_) => 0,
            }
        }
        8 => {
            let Ok(p) = Params::<f32, _>::with_wall_friction(0.4f32, 0.3, 0.0) else {
                return 0;
            };
            let Ok(c) = Fluctuating::new(0.79f32, 0.025, 5.0, 7) else {
                return 0;
            };
            match Chain::<f32, 4, _, _>::new(p, Control::Left, c, 0.015) {
                Ok(ch) => run(
                    &mut ch.with_stepper(Implicit::<4>::default()).with_angles(),
                    20_000,
                ),
                Err(_) => 0,
            }
        }
        _ => 0,
    }
}

#[allow(dead_code)]
fn _sign_is_the_default(
    ch: Chain<f64, 1>,
) -> Chain<f64, 1, Constant<f64>, rollchain::Frictionless, rollchain::NoAngles, Sign> {
    ch
}
