//! The golden cases that every host runs ([`Case`]), and the digest of each run: FNV-1a over the bits of
//! the angular velocities and angles of **every** state of the run, so that two hosts agree
//! only if they agree at every step, not only at the end.
//!
//! The scenes are compiled natively (`examples/digest.rs`), for `wasm32-unknown-unknown`
//! (`digest.mjs` under Node.js) and into the Cortex-M4F firmware (`hosts/cortex-m`); `.ci/run`
//! compares the digests, which shows that the kernel computes the same bits on every target,
//! transcendentals (libm) included. A host that wants more than the digest (the firmware
//! counts instructions per step) gets each scene's chain through [`Visit`].
//!
//! `no_std`; the `std` feature (default) links `std` only for the `cdylib` built for Node.js.
#![no_std]

#[cfg(feature = "std")]
extern crate std;

mod case;
mod cases;
mod live;

pub use case::{Case, Kind};
pub use cases::{
    cosine_lanes, ensemble_scene, scene, walls_lanes, Lanes, SceneChain, Visit, VisitEnsemble,
    COSINE_LANES_L,
};
pub use live::{sample, Live, LIVE_HOLD, LIVE_SAMPLES};

/// One FNV-1a round over the eight bytes of `bits`.
pub fn fnv(hash: u64, bits: u64) -> u64 {
    let mut h = hash;
    for byte in bits.to_le_bytes() {
        h ^= u64::from(byte);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// FNV-1a offset basis: the digest of a run of no states.
pub const BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// `hash` folded over the bits of one state (`omega` then `theta`, each widened to f64, which
/// is exact; `theta` empty for a state without angles).
pub fn fold<F: rollchain::Float>(hash: u64, omega: &[F], theta: &[F]) -> u64 {
    omega
        .iter()
        .chain(theta)
        .fold(hash, |h, x| fnv(h, x.to_f64().to_bits()))
}

/// The visitor behind [`digest`]: steps the chain and folds every state after a step.
/// A failed step gives 0.
pub struct Digest;

impl Visit for Digest {
    type Out = u64;
    fn visit<F, const L: usize, S, M>(
        &mut self,
        mut chain: SceneChain<F, L, S, M>,
        steps: u64,
    ) -> u64
    where
        F: rollchain::Float,
        S: rollchain::Compression<F>,
        M: rollchain::Stepper<F, L>,
    {
        let mut h = BASIS;
        for _ in 0..steps {
            if chain.step().is_err() {
                return 0;
            }
            h = fold(h, chain.omega(), &chain.angles());
        }
        h
    }
}

/// An ensemble's digest: after each step, every lane's `omega` in lane order (as [`fold`]
/// with no angles), so that it equals the digest of its lanes' chains stepped side by side.
/// A failed step gives 0.
impl VisitEnsemble for Digest {
    type Out = u64;
    fn visit_ensemble<F, const L: usize, const K: usize, S, W>(
        &mut self,
        ensemble: &mut rollchain::Ensemble<F, L, K, S, W>,
        steps: u64,
    ) -> u64
    where
        F: rollchain::Float,
        S: rollchain::Compression<F>,
        W: rollchain::Walls<F>,
    {
        let mut h = BASIS;
        for _ in 0..steps {
            if ensemble.step().is_err() {
                return 0;
            }
            h = (0..K).fold(h, |h, k| fold::<F>(h, &ensemble.lane(k), &[]));
        }
        h
    }
}

/// Digest of case `case`, or 0 for a failed run. The live-input case ([`Live`]) is fed its
/// samples directly.
pub fn digest(case: Case) -> u64 {
    match case.kind() {
        Kind::Live => Live::fed_directly(),
        Kind::Ensemble => ensemble_scene(case, &mut Digest).unwrap_or(0),
        Kind::Chain => scene(case, &mut Digest).unwrap_or(0),
    }
}

/// Number of cases ([`Case::ALL`]), for the Node.js driver and the browser's self-test.
#[cfg(feature = "std")]
#[allow(unsafe_code)] // an export for Node.js and the browser: `no_mangle` only
#[no_mangle]
pub extern "C" fn cases() -> u32 {
    Case::ALL.len() as u32
}

/// [`digest`] of the case of index `case`, 0 for an index beyond [`Case::ALL`]; for the
/// Node.js driver and the browser's self-test.
#[cfg(feature = "std")]
#[allow(unsafe_code)] // an export for Node.js and the browser: `no_mangle` only
#[no_mangle]
pub extern "C" fn digest_case(case: u32) -> u64 {
    Case::from_index(case).map_or(0, digest)
}
