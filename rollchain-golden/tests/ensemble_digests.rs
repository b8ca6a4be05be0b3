//! The ensemble cases' digests are those of their lanes' chains: `K` [`Chain`]s built from the
//! same [`Lanes`], stepped side by side and folded lane by lane after every step, give the
//! digest that [`digest`] computes from the [`rollchain::Ensemble`] (zero tolerance: the
//! ensemble's lanes are a `Chain`'s bits). `.ci/run` compares the digests across targets, so
//! the ensemble computes a `Chain`'s bits on every target.

use rollchain::{Chain, Compression, Float, Walls};
use rollchain_golden::{
    cosine_lanes, digest, fold, walls_lanes, Case, Lanes, BASIS, COSINE_LANES_L,
};

/// The digest of `K` chains with the lanes' inputs, or 0 if one fails.
fn chains_digest<F, S, W, const L: usize, const K: usize>(lanes: &Lanes<F, S, W, K>) -> u64
where
    F: Float,
    S: Compression<F> + Clone,
    W: Walls<F>,
{
    let mut chains: [Chain<F, L, S, W>; K] = core::array::from_fn(|k| {
        let s = lanes.schedules[k].clone();
        Chain::new(lanes.params[k], lanes.control, s, lanes.dt).expect("the scene's inputs")
    });
    let mut h = BASIS;
    for _ in 0..lanes.steps {
        for c in chains.iter_mut() {
            if c.step().is_err() {
                return 0;
            }
        }
        h = chains.iter().fold(h, |h, c| fold(h, c.omega(), &[]));
    }
    h
}

#[test]
fn ensemble_digests_are_their_chains_digests() {
    let walls = walls_lanes().expect("the walls ensemble's inputs");
    let cosine = cosine_lanes().expect("the cosine ensemble's inputs");
    let expected = [
        (
            Case::Ensemble4L16F64SignWallsLeft,
            chains_digest::<_, _, _, 16, 4>(&walls),
        ),
        (
            Case::Ensemble8L32F32SignCosine,
            chains_digest::<_, _, _, COSINE_LANES_L, 8>(&cosine),
        ),
    ];
    for (case, want) in expected {
        assert_ne!(want, 0, "{}: a chain failed", case.name());
        assert_eq!(digest(case), want, "{}", case.name());
    }
}
