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
    // at |x| = 0.5 itself the quotient, not the series (they differ there by the
    // approximation's error over x, some 1e-3)
    for x in [0.5f32, -0.5] {
        assert_eq!(Micromath::sinc(x), Micromath::sin(x) / x, "x = {x}");
        assert!((Micromath::sinc(x) as f64 - (x as f64).sin() / x as f64).abs() > 1e-5);
    }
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

/// The table drive through `(0, 1), (1, 3), (3, 2)` (m g): held at 1 before `t' = 0` and at 2
/// after `t' = 3`, linear between (slopes 2 and -1/2, dyadic: every value below is exact in
/// binary, so compared bit for bit); the next knot after `t'` (`F::MAX` past the last; a
/// knot's own time gives the next one). Held after the last point for every `t'`, `+inf`
/// included (no `0 * inf` of a slope).
#[test]
fn the_table_drive_interpolates_and_names_its_knots() {
    use rollchain::PiecewiseLinear;
    let c = PiecewiseLinear::new([0.0, 1.0, 3.0], [1.0, 3.0, 2.0]).unwrap();
    for (t, want) in [
        (-1.0, 1.0),
        (0.0, 1.0),
        (0.25, 1.5),
        (1.0, 3.0),
        (2.0, 2.5),
        (3.0, 2.0),
        (7.0, 2.0),
        (f64::INFINITY, 2.0),
    ] {
        assert_eq!(c.at(t), want, "C({t})");
    }
    for (t, next) in [
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.5, 1.0),
        (1.0, 3.0),
        (3.0, f64::MAX),
    ] {
        assert_eq!(c.linear_until(t), Some(next), "after {t}");
    }
}

/// The table drive's step mean is the integral over the step divided by its length: the
/// trapezoids over the pieces between the knots inside `[t0, t1]` (over `[0.5, 3.5]`, with
/// knots 1 and 3 inside: `(1.25 + 5 + 1) / 3`, each piece exact in binary), and without a knot
/// inside the plain trapezoid `(C(t0) + C(t1)) / 2`, bit for bit (so also on steps that end
/// on a knot). Over 200 steps of irrational length the general sum, divided back by the
/// step, differs from the trapezoid in the last bit on some: a mean that took the general
/// path without a knot inside (also for a step that starts or ends on a knot) would show
/// there.
#[test]
fn the_table_drive_step_mean_is_its_integral() {
    use rollchain::PiecewiseLinear;
    let c = PiecewiseLinear::new([0.0, 1.0, 3.0], [1.0, 3.0, 2.0]).unwrap();
    // integral over [0.5, 3.5]: (2 + 3) / 2 * 0.5 + (3 + 2) / 2 * 2 + 2 * 0.5 = 7.25
    assert_eq!(c.mean_over(0.5, 3.5), 7.25 / 3.0);
    // over [-1, 0.5]: 1 * 1 + (1 + 2) / 2 * 0.5 = 1.75
    assert_eq!(c.mean_over(-1.0, 0.5), 1.75 / 1.5);
    for (t0, t1) in [(1.0, 3.0), (1.0, 2.0), (2.0, 3.0), (3.0, 5.0)] {
        assert_eq!(
            c.mean_over(t0, t1),
            0.5 * (c.at(t0) + c.at(t1)),
            "[{t0}, {t1}]"
        );
    }
    let h = std::f64::consts::PI / 1000.0;
    for k in 0..200 {
        let (t0, t1) = (1.0 + k as f64 * h * 0.01, 1.0 + (k as f64 * 0.01 + 1.0) * h);
        assert_eq!(
            c.mean_over(t0, t1),
            0.5 * (c.at(t0) + c.at(t1)),
            "[{t0}, {t1}]"
        );
    }
}
