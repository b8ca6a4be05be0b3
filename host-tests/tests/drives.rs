//! The kernel's schedules against their closed forms: the defaults a schedule of one's own
//! gets (the trapezoid mean, exact for a drive linear over the step; no knots), the constant
//! drive's (its mean is its value; linear everywhere, which makes the stick-capturing step
//! exact), and the cosine's step mean `sinc(x) = sin(x) / x` (its series below `|x| = 1e-4`,
//! the quotient above; micromath's approximation within its documented 0.002).

use rollchain::{Compression, Constant, Libm, Micromath, Trig};

/// A schedule of one's own that says only what `C(t')` is: linear, `1.5 + 0.25 t'`.
struct Linear;

impl Compression<f64> for Linear {
    fn at(&self, t: f64) -> f64 {
        1.5 + 0.25 * t
    }
}

/// The defaults: the mean over `[t0, t1]` is the trapezoid `(C(t0) + C(t1)) / 2`, exact for a
/// linear drive (`1.5 + 0.25 (t0 + t1) / 2`, bit for bit at these dyadic times), and a
/// schedule that does not say where it is linear has no knots (`None`: the stick-capturing step
/// then takes releases to the step).
#[test]
fn a_schedule_of_ones_own_gets_the_trapezoid_and_no_knots() {
    for (t0, t1) in [(0.0, 0.5), (2.0, 2.25), (-1.0, 3.0)] {
        assert_eq!(Linear.mean_over(t0, t1), 1.5 + 0.25 * (t0 + t1) / 2.0);
    }
    assert_eq!(Linear.linear_until(0.0), None);
    assert_eq!(Linear.linear_until(7.5), None);
}

/// The constant drive: `C(t') = C`, its mean over any step `C`, and linear from any time on
/// (`Some(F::MAX)`, no knot ever).
#[test]
fn the_constant_drive_is_its_value_and_linear_everywhere() {
    let c = Constant::new(1.58f64).unwrap();
    for (t0, t1) in [(0.0, 0.01), (3.0, 1e6)] {
        assert_eq!(c.at(t0), 1.58);
        assert_eq!(c.mean_over(t0, t1), 1.58);
        assert_eq!(c.linear_until(t0), Some(f64::MAX));
    }
    let c32 = Constant::new(0.75f32).unwrap();
    assert_eq!(c32.mean_over(1.0, 2.0), 0.75);
    assert_eq!(c32.linear_until(1.0), Some(f32::MAX));
}

/// `sinc(x) = sin(x) / x`, 1 at 0: libm's against the quotient in f64 on both sides of the
/// series' range (`|x| < 1e-4`, where `1 - x^2 / 6` errs by `x^4 / 120 < 1e-18`), to 2 ulps
/// of 1.
#[test]
fn sinc_is_sin_over_x_with_its_limit_at_zero() {
    assert_eq!(<Libm as Trig<f64>>::sinc(0.0), 1.0);
    for x in [1e-6, -3e-5, 9.9e-5, 1e-4, 2e-4, 0.3, -1.7, 2.5] {
        let want = if x == 0.0 { 1.0 } else { f64::sin(x) / x };
        let got = <Libm as Trig<f64>>::sinc(x);
        assert!(
            (got - want).abs() <= 2.0 * f64::EPSILON,
            "x = {x}: {got} against {want}"
        );
    }
}

/// micromath's sine and sinc within its documented 0.002 of the exact values (the sinc's
/// error divided by `x` above `|x| = 0.5`, its Taylor branch's below 1e-7), and not the exact
/// value itself (the approximation runs).
#[test]
fn micromath_sine_and_sinc_within_their_error() {
    let mut worst = 0.0f32;
    for k in -400..=400 {
        let x = k as f32 * 0.01;
        let exact = (x as f64).sin();
        let err = (Micromath::sin(x) as f64 - exact).abs();
        assert!(err <= 2e-3, "sin({x}) off by {err}");
        worst = worst.max(err as f32);
        let sinc = if x == 0.0 { 1.0 } else { exact / x as f64 };
        let bound = if x.abs() < 0.5 {
            1e-7
        } else {
            2e-3 / x.abs() as f64 + 1e-7
        };
        let e = (Micromath::sinc(x) as f64 - sinc).abs();
        assert!(e <= bound, "sinc({x}) off by {e}");
    }
    assert!(worst > 1e-5, "{worst}: not the approximation");
}

/// The cosine drive `C(t') = mean + A cos(w t')`: its accessors give back its parameters, its
/// value is that sum with libm's cosine (the same operations, so the same bits), and its step
/// mean `mean + A cos(w t_m) sinc(w h)` equals the integral's closed form
/// `mean + A (sin(w t1) - sin(w t0)) / (w (t1 - t0))`. Over steps with `w (t1 - t0) >= 0.1`
/// the closed form's difference of sines loses at most `2 eps / 0.1` relative to `A`, so the
/// two agree within `4e-14 (|mean| + |A|)`; a factor of 2 in `h` or `t_m` moves the mean by
/// `1e-3 A` or more at these steps.
#[test]
fn the_cosine_drive_is_its_closed_form() {
    use rollchain::{CosineDrive, Oscillating};
    let (mean, amplitude, w) = (1.58, 0.2, 0.7);
    let c = Oscillating::new(CosineDrive {
        mean,
        amplitude,
        angular_frequency: w,
    })
    .unwrap();
    assert_eq!(
        (c.mean(), c.amplitude(), c.angular_frequency()),
        (mean, amplitude, w)
    );
    for t in [0.0, 0.3, 4.5, -2.0, 100.0] {
        assert_eq!(c.at(t), mean + amplitude * libm::cos(w * t), "t' = {t}");
    }
    let tol = 4e-14 * (mean + amplitude);
    for (t0, t1) in [(0.0, 0.15), (1.0, 3.0), (-2.0, 0.5), (10.0, 10.2)] {
        let closed = mean + amplitude * (f64::sin(w * t1) - f64::sin(w * t0)) / (w * (t1 - t0));
        let got = c.mean_over(t0, t1);
        assert!(
            (got - closed).abs() <= tol,
            "[{t0}, {t1}]: {got} against {closed}"
        );
    }
}
