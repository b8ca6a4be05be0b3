//! The golden cases, one list: each case's name, its kind (one chain, the live-fed chain, an
//! ensemble) and whether the C interface can express it. Every host runs exactly
//! [`Case::ALL`] (the C interface the cases of [`Case::C_INTERFACE`]), in this order, and
//! `.ci/run` checks each host's list of digests against the native one
//! (`rollchain-golden/check_hosts.py`).

/// A golden case. Its index (`as u32`) is its place in [`Case::ALL`] and the number that the
/// hosts print.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum Case {
    /// Fig. 7 at total 1.4 (f64, sign stepper).
    Fig7F64Sign,
    /// Fig. 8, `1.58 + 0.2 cos(0.2 t')` (f64, libm cos, sign stepper).
    Fig8CosineF64Sign,
    /// The same in f32.
    Fig8CosineF32Sign,
    /// `L = 16` with wall friction and left control (f64, sign stepper).
    L16WallLeftF64Sign,
    /// Fig. 8's drive with the stick-capturing stepper (f64).
    Fig8CosineF64Implicit,
    /// The same in f32.
    Fig8CosineF32Implicit,
    /// Fig. 6's pair with the implicit regularised `tanh` law (f64, libm tanh).
    Fig6F64RegularizedImplicitTanh,
    /// Fig. 7's chain under the random drive `1.58 +- 0.05`, `T' = 5`, seed 7 (f64, libm log,
    /// sqrt, cos; sign stepper).
    Fig7RandomF64Sign,
    /// The same drive on the left force, stick-capturing stepper, in f32.
    Fig7RandomLeftF32Implicit,
    /// Fig. 6's pair with the explicit regularised ramp law (f32).
    Fig6F32RegularizedExplicitRamp,
    /// Fig. 7's chain fed sample by sample ([`crate::Live`]; f32, sign stepper).
    LiveQueueF32Sign,
    /// [`Case::Fig8CosineF32Sign`] with micromath's cosine.
    Fig8CosineF32SignMicromath,
    /// Four lanes of `L = 16` with wall friction and left control (f64, [`crate::walls_lanes`]).
    Ensemble4L16F64SignWallsLeft,
    /// Eight lanes of `L = 32` under cosine drives (f32, [`crate::cosine_lanes`]).
    Ensemble8L32F32SignCosine,
}

/// What a case runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// One chain ([`crate::scene`]).
    Chain,
    /// One chain fed its drive sample by sample ([`crate::Live`]).
    Live,
    /// An ensemble of lanes ([`crate::ensemble_scene`]).
    Ensemble,
}

impl Case {
    /// Every case, in index order.
    pub const ALL: [Case; 14] = [
        Case::Fig7F64Sign,
        Case::Fig8CosineF64Sign,
        Case::Fig8CosineF32Sign,
        Case::L16WallLeftF64Sign,
        Case::Fig8CosineF64Implicit,
        Case::Fig8CosineF32Implicit,
        Case::Fig6F64RegularizedImplicitTanh,
        Case::Fig7RandomF64Sign,
        Case::Fig7RandomLeftF32Implicit,
        Case::Fig6F32RegularizedExplicitRamp,
        Case::LiveQueueF32Sign,
        Case::Fig8CosineF32SignMicromath,
        Case::Ensemble4L16F64SignWallsLeft,
        Case::Ensemble8L32F32SignCosine,
    ];

    /// The cases the C interface can express (f64 chains, a constant or cosine drive, the sign
    /// or stick-capturing stepper), in index order.
    pub const C_INTERFACE: [Case; 4] = [
        Case::Fig7F64Sign,
        Case::Fig8CosineF64Sign,
        Case::L16WallLeftF64Sign,
        Case::Fig8CosineF64Implicit,
    ];

    /// The short name the hosts print.
    pub const fn name(self) -> &'static str {
        match self {
            Case::Fig7F64Sign => "fig7_f64_sign",
            Case::Fig8CosineF64Sign => "fig8_cosine_f64_sign",
            Case::Fig8CosineF32Sign => "fig8_cosine_f32_sign",
            Case::L16WallLeftF64Sign => "l16_wall_left_f64_sign",
            Case::Fig8CosineF64Implicit => "fig8_cosine_f64_implicit",
            Case::Fig8CosineF32Implicit => "fig8_cosine_f32_implicit",
            Case::Fig6F64RegularizedImplicitTanh => "fig6_f64_regularized_implicit_tanh",
            Case::Fig7RandomF64Sign => "fig7_random_f64_sign",
            Case::Fig7RandomLeftF32Implicit => "fig7_random_left_f32_implicit",
            Case::Fig6F32RegularizedExplicitRamp => "fig6_f32_regularized_explicit_ramp",
            Case::LiveQueueF32Sign => "live_queue_f32_sign",
            Case::Fig8CosineF32SignMicromath => "fig8_cosine_f32_sign_micromath",
            Case::Ensemble4L16F64SignWallsLeft => "ensemble4_l16_f64_sign_walls_left",
            Case::Ensemble8L32F32SignCosine => "ensemble8_l32_f32_sign_cosine",
        }
    }

    /// What the case runs.
    pub const fn kind(self) -> Kind {
        match self {
            Case::LiveQueueF32Sign => Kind::Live,
            Case::Ensemble4L16F64SignWallsLeft | Case::Ensemble8L32F32SignCosine => Kind::Ensemble,
            _ => Kind::Chain,
        }
    }

    /// Its index in [`Case::ALL`].
    pub const fn index(self) -> u32 {
        self as u32
    }

    /// The case of index `i`, if there is one.
    pub fn from_index(i: u32) -> Option<Case> {
        Case::ALL.get(i as usize).copied()
    }
}
