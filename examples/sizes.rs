//! Memory of the kernel's types: `cargo run --release --example sizes`.
use rollchain::{Angles, Chain, Constant, Frictionless, Params};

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
}
