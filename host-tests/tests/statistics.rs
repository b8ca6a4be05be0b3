//! The statistics a fit will match (`experiment::statistics`): against a chain whose pattern
//! the oracle knows, and replicas that are the set-up simulated again with another seed.

use rollchain_host::experiment::setup_file::parse;
use rollchain_host::experiment::setups::{analyse, simulate, Name, Setup};
use rollchain_host::experiment::statistics::{replica, Statistics};

/// Six cylinders under a constant push of 0.5 m g, filmed for 900 s every 9 s to 1 deg.
const CONSTANT: &str = "[chain]\ncylinders = 6\nradius = 0.0125\nmass = 0.0561\nmu = 0.4\n\
    mu_plane = 0.3\n[plane]\nspeed = 75e-6\ngravity = 9.81\n[confinement]\npush = 0.5\n\
    [push]\nmodel = \"constant\"\n[camera]\nduration = 900.0\nsnapshot = 9.0\nresolution = 1.0\n\
    cylinder = 3\n";

/// Under a constant push the chain settles into the oracle's pattern, here `+-+-+-` (every
/// neighbour counter-rotating), and turns at `+-omega_p` for good: every `Delta Theta` is
/// `+-omega_p delta t` rounded by the camera, the same rounding for the same sense (`round(-x)
/// = -round(x)`), so `C(i, i+1) = -1` exactly but for the first snapshot's transient (1e-9);
/// `var Delta Theta(Delta t)` stays within the rounding: a difference of two roundings lies in
/// `[-res, res]`, so the variance `y` lies in `[0, res^2]` and `sd(y) <= res^2 / 2`; the
/// least-squares slope over the first half of the variance's points, evenly spaced over a width
/// `W` (`sd(x) >= W / sqrt(12)`), is `cov(x, y) / var(x)`, at most `sd(y) / sd(x) <= sqrt(12)
/// res^2 / (2 W)` (2D, deg^2/s). Every entry's name says what it is.
#[test]
fn a_settled_chain_gives_the_statistics_of_its_pattern() {
    let setup = parse(CONSTANT, "constant", "constant").unwrap();
    let report = analyse(&setup, &simulate(&setup).unwrap()).unwrap();
    let s = Statistics::of(&report, setup.cylinder);
    assert_eq!(s.names.len(), 5 + 6 + 2 + 7);
    for i in 1..6 {
        let c = s.get(&format!("C({i},{})", i + 1)).unwrap();
        assert!((c + 1.0).abs() <= 1e-9, "C({i},{}) = {c}", i + 1);
    }
    for i in 1..=6 {
        let v = &report.cylinder[i - 1].variance;
        let w = v[v.len() / 2 - 1][0] - v[0][0];
        let bound = 12f64.sqrt() * setup.resolution.powi(2) / (2.0 * w);
        let d = s.get(&format!("2D_{i}")).unwrap();
        assert!(d.abs() <= bound, "2D_{i} = {d} > {bound}");
        assert_eq!(d, report.cylinder[i - 1].two_d);
    }
    assert_eq!(s.get("A(dt)"), Some(report.cylinder[2].autocorrelation[1]));
    assert_eq!(s.get("slope"), Some(report.cylinder[2].spectrum_slope));
    assert_eq!(s.get("p(L1=6)"), Some(report.phase.p_l1[6]));
}

/// A replica is the set-up again with another seed of its push: with the set-up's own seed it
/// is the set-up's own statistics, bit for bit; run twice it gives the same bits; another seed
/// gives another record (Fig. 12's set-up, a tenth of its duration); the one-cylinder entries
/// are the filmed cylinder's.
#[test]
fn replicas_are_the_set_up_with_another_seed() {
    let mut setup: Setup = Setup::of(Name::Fig12);
    setup.duration /= 10.0;
    let report = analyse(&setup, &simulate(&setup).unwrap()).unwrap();
    let own = Statistics::of(&report, setup.cylinder);
    // the filmed cylinder's entries are cylinder 7's (each cylinder's differ here)
    let seven = &report.cylinder[6];
    assert_eq!(own.get("A(dt)"), Some(seven.autocorrelation[1]));
    assert_eq!(own.get("slope"), Some(seven.spectrum_slope));
    assert_ne!(
        seven.autocorrelation[1],
        report.cylinder[0].autocorrelation[1]
    );
    assert_eq!(replica(&setup, 2000).unwrap(), own);
    let (a, b) = (replica(&setup, 7).unwrap(), replica(&setup, 7).unwrap());
    assert_eq!(a, b);
    assert_ne!(a.values, own.values);
    assert_eq!(a.names, own.names);
}
