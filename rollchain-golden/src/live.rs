//! Live input: a compression schedule that arrives one sample at a time, as from a load cell
//! on a hardware-in-the-loop rig. The chain holds each sample for [`LIVE_HOLD`] steps (a
//! zero-order hold, `C(t')` in units of `m g`), so its run depends on the samples and their
//! order only, not on when they arrive: the firmware feeds them through a queue from an
//! interrupt, the other hosts directly, and both must give the same digest.

use crate::{fold, BASIS};
use rollchain::Friction;
use rollchain::{Angles, Constant, Control, Model, ParamError, Params, Sign, State};

/// Steps per sample (`dt' = 0.015`: 0.15 reduced time units per sample).
pub const LIVE_HOLD: u32 = 10;
/// Samples in the live run.
pub const LIVE_SAMPLES: u32 = 200;

/// Sample `k` of the live signal (units of `m g`): a triangle wave 1.58 +- 0.2 of period 80
/// samples with a deterministic +-0.01 jitter, in f32 arithmetic only (the same bits on
/// every target).
pub fn sample(k: u32) -> f32 {
    let phase = (k % 80) as f32 / 40.0; // 0 .. 2
    let tri = if phase < 1.0 { phase } else { 2.0 - phase }; // 0 .. 1 .. 0
    let jitter = (k.wrapping_mul(2_654_435_761) >> 24) as f32 / 255.0; // 0 .. 1
    1.38 + 0.4 * tri + 0.02 * (jitter - 0.5)
}

/// Fig. 7's chain (`L = 4`, `mu = 0.4`, `mu' = 0.3`, total control, f32, sign stepper) driven
/// sample by sample.
pub struct Live {
    /// Built once: each sample is the schedule of its steps ([`Model::step_with`]), so the
    /// model and its tables are not rebuilt.
    model: Result<Model<f32>, ParamError>,
    state: State<f32, 4, Angles<f32, 4>, Sign>,
    hash: u64,
    failed: bool,
}

impl Default for Live {
    fn default() -> Self {
        Self::new()
    }
}

impl Live {
    /// At rest, no state folded yet.
    pub fn new() -> Self {
        Self {
            model: Params::new(Friction {
                mu: 0.4,
                mu_plane: 0.3,
            })
            .and_then(|p| Model::new(p, Control::Total, Constant::new(1.58)?, 0.015)),
            state: State::new().with_angles(),
            hash: BASIS,
            failed: false,
        }
    }

    /// Hold `c` for [`LIVE_HOLD`] steps, folding every state. A refused sample or a failed
    /// step marks the run failed (its digest is 0) and ignores later samples.
    pub fn feed(&mut self, c: f32) {
        if self.failed {
            return;
        }
        let (Ok(model), Ok(drive)) = (&self.model, Constant::new(c)) else {
            self.failed = true;
            return;
        };
        for _ in 0..LIVE_HOLD {
            if model.step_with(&mut self.state, &drive).is_err() {
                self.failed = true;
                return;
            }
            self.hash = fold(self.hash, self.state.omega(), &self.state.angles());
        }
    }

    /// Digest of the states so far (0 if the run failed).
    pub fn digest(&self) -> u64 {
        if self.failed {
            0
        } else {
            self.hash
        }
    }

    /// The digest of the run fed [`sample`]`(0..LIVE_SAMPLES)` in order.
    pub fn fed_directly() -> u64 {
        let mut live = Self::new();
        for k in 0..LIVE_SAMPLES {
            live.feed(sample(k));
        }
        live.digest()
    }
}
