//! Memory of the kernel's types: `cargo run --release --example sizes`. A chain holds its
//! stepper's work space ([`rollchain::Stepper::Work`]), so that a step clears nothing: these are
//! the chain's whole memory, and a step's stack is a few hundred bytes to a few KB beside it.
use rollchain::{
    Angles, Chain, Constant, Frictionless, Implicit, ImplicitWork, Params, Ramp, RegWork,
    Regularized, SignWork,
};

type Of<F, const L: usize, M> = Chain<F, L, Constant<F>, Frictionless, rollchain::NoAngles, M>;

fn main() {
    println!(
        "Params<f64>: {} B, Params<f32>: {} B (force-recurrence tables, independent of L)",
        core::mem::size_of::<Params<f64>>(),
        core::mem::size_of::<Params<f32>>()
    );
    println!(
        "Chain<f64, 4>: {} B, Chain<f64, 256>: {} B, Chain<f64, 256, .., Angles>: {} B, Chain<f32, 64>: {} B",
        core::mem::size_of::<Chain<f64, 4>>(),
        core::mem::size_of::<Chain<f64, 256>>(),
        core::mem::size_of::<Chain<f64, 256, Constant<f64>, Frictionless, Angles<f64, 256>>>(),
        core::mem::size_of::<Chain<f32, 64>>()
    );
    println!(
        "implicit: Chain<f64, 4>: {} B, Chain<f64, 64>: {} B, Chain<f64, 256>: {} B",
        core::mem::size_of::<Of<f64, 4, Implicit<4>>>(),
        core::mem::size_of::<Of<f64, 64, Implicit<64>>>(),
        core::mem::size_of::<Of<f64, 256, Implicit<256>>>()
    );
    println!(
        "regularized: Chain<f64, 256>: {} B",
        core::mem::size_of::<Of<f64, 256, Regularized<f64, Ramp>>>()
    );
    println!(
        "work spaces at L = 256, f64: sign {} B, implicit {} B, regularized {} B",
        core::mem::size_of::<SignWork<f64, 256>>(),
        core::mem::size_of::<ImplicitWork<f64, 256>>(),
        core::mem::size_of::<RegWork<f64, 256>>()
    );
}
