//! std host harness for the `rollchain` kernel.
pub mod sim;
