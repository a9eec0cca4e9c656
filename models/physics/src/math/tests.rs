use super::*;

/// Arguments over the ranges the models take: joint angles, phases, exponents, rates.
fn arguments() -> impl Iterator<Item = f64> {
    (-2000..=2000).map(|i| f64::from(i) * 0.003_141_592_7 + 1e-3 * f64::from(i % 7))
}

/// The distance of `a` from `b` in units in the last place.
fn ulps(a: f64, b: f64) -> u64 {
    let order = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    order(a).abs_diff(order(b))
}

#[test]
fn sin_cos_is_sin_and_cos() {
    for x in arguments() {
        let (s, c) = sin_cos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (sin(x).to_bits(), cos(x).to_bits()),
            "{x}"
        );
    }
}

// The platform's library is the independent check here: libm must agree with it to the
// last bit or one off, never more (a wrong wrapper, e.g. log10 for ln, is far off).
#[test]
#[expect(
    clippy::disallowed_methods,
    reason = "the platform's functions are the reference"
)]
fn each_function_is_within_one_ulp_of_the_platform_library() {
    for x in arguments() {
        let y = x * 1e-3;
        let cases = [
            ("sin", sin(x), x.sin()),
            ("cos", cos(x), x.cos()),
            ("exp", exp(y), y.exp()),
            ("exp_m1", exp_m1(y), y.exp_m1()),
            ("ln", ln(x.abs()), x.abs().ln()),
            ("powf", powf(x.abs(), 1.5), x.abs().powf(1.5)),
            (
                "powf",
                powf(1.0 + y.abs(), -0.2),
                (1.0 + y.abs()).powf(-0.2),
            ),
            ("tanh", tanh(y), y.tanh()),
            ("asin", asin(y / 7.0), (y / 7.0).asin()),
            ("cbrt", cbrt(x), x.cbrt()),
        ];
        for (name, ours, platform) in cases {
            assert!(
                ulps(ours, platform) <= 1,
                "{name}({x}): {ours:e} against {platform:e}"
            );
        }
    }
}

#[test]
fn exact_values_are_exact() {
    assert_eq!(sin(0.0), 0.0);
    assert_eq!(cos(0.0), 1.0);
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(exp_m1(0.0), 0.0);
    assert_eq!(ln(1.0), 0.0);
    assert_eq!(powf(2.0, 10.0), 1024.0);
    assert_eq!(powf(0.25, 0.5), 0.5);
    assert_eq!(tanh(0.0), 0.0);
    assert_eq!(cbrt(-27.0), -3.0);
    assert_eq!(asin(1.0), std::f64::consts::FRAC_PI_2);
}
