//! The one list of golden cases: `Case::ALL` holds every case once, in index order, with
//! distinct names; every case of a kind runs through that kind's entry point and no other
//! (a chain case through `scene`, an ensemble through `ensemble_scene`, the live case through
//! `Live`), and succeeds; the C interface's cases are chains in f64 (the interface's float)
//! with the sign or stick-capturing stepper. A case added to the enum but not to `ALL`, or to
//! the wrong entry point, fails here.

use rollchain::{Compression, Float, Stepper};
use rollchain_golden::{
    digest, ensemble_scene, scene, Case, Kind, SceneChain, Visit, VisitEnsemble,
};

/// What a chain case is: its float's size and its stepper's name.
struct Shape;

impl Visit for Shape {
    type Out = (usize, &'static str);
    fn visit<F: Float, const L: usize, S: Compression<F>, M: Stepper<F, L>>(
        &mut self,
        _: SceneChain<F, L, S, M>,
        _: u64,
    ) -> (usize, &'static str) {
        (core::mem::size_of::<F>(), M::NAME)
    }
}

impl VisitEnsemble for Shape {
    type Out = ();
    fn visit_ensemble<F: Float, const L: usize, const K: usize, S, W>(
        &mut self,
        _: &mut rollchain::Ensemble<F, L, K, S, W>,
        _: u64,
    ) where
        S: Compression<F>,
        W: rollchain::Walls<F>,
    {
    }
}

#[test]
fn all_holds_every_case_once_in_index_order() {
    for (i, case) in Case::ALL.iter().enumerate() {
        assert_eq!(case.index() as usize, i, "{}", case.name());
        assert_eq!(Case::from_index(i as u32), Some(*case));
    }
    assert_eq!(Case::from_index(Case::ALL.len() as u32), None);
    let mut names: Vec<&str> = Case::ALL.iter().map(|c| c.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), Case::ALL.len(), "names are distinct");
}

#[test]
fn every_case_runs_through_its_kind_only() {
    for case in Case::ALL {
        let chain = scene(case, &mut Shape);
        let ensemble = ensemble_scene(case, &mut Shape);
        assert_eq!(
            chain.is_some(),
            case.kind() == Kind::Chain,
            "{}",
            case.name()
        );
        assert_eq!(
            ensemble.is_some(),
            case.kind() == Kind::Ensemble,
            "{}",
            case.name()
        );
        assert_ne!(digest(case), 0, "{} failed", case.name());
    }
}

#[test]
fn the_c_interface_cases_are_f64_sign_or_implicit_chains() {
    let mut last = None;
    for case in Case::C_INTERFACE {
        assert!(last < Some(case.index()), "index order");
        last = Some(case.index());
        let (size, stepper) = scene(case, &mut Shape).expect("a chain case");
        assert_eq!(size, 8, "{}", case.name());
        assert!(["sign", "implicit"].contains(&stepper), "{}", case.name());
    }
}
