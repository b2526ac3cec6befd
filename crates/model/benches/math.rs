//! Criterion benchmarks of the scalar math (`spacearm_model::math`): this crate's `exp` and
//! `cbrt` against the platform's (`f64::exp`, glibc here; `f64::cbrt`, Rust's correctly rounded
//! one) and `libm`'s, and `sin_cos` (`libm`'s `sincos`) against `f64::sin_cos` (glibc here). Each iteration evaluates 64
//! arguments spread over the range the controllers use.
//!
//! Run with `cargo bench -p spacearm-model --bench math`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_model::math;

/// 64 arguments evenly spread over `[lo, hi]`.
fn arguments(lo: f64, hi: f64) -> [f64; 64] {
    core::array::from_fn(|i| lo + (hi - lo) * i as f64 / 63.0)
}

fn bench_one(c: &mut Criterion, name: &str, xs: &[f64; 64], f: impl Fn(f64) -> f64) {
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &x in black_box(xs) {
                acc += f(x);
            }
            acc
        })
    });
}

fn math_functions(c: &mut Criterion) {
    // Gaussian factors exp(-z^2/2) and the reference's exp(-t): arguments in [-20, 2].
    let exp_args = arguments(-20.0, 2.0);
    bench_one(c, "exp/spacearm", &exp_args, math::exp);
    bench_one(c, "exp/std", &exp_args, f64::exp);
    bench_one(c, "exp/libm", &exp_args, libm::exp);
    // The surfaces' |edot|: [1e-6, 10] rad/s.
    let cbrt_args = arguments(1e-6, 10.0);
    bench_one(c, "cbrt/spacearm", &cbrt_args, math::cbrt);
    bench_one(c, "cbrt/std", &cbrt_args, f64::cbrt);
    // Joint angles: [-4, 4] rad.
    let angles = arguments(-4.0, 4.0);
    bench_one(c, "sin_cos/spacearm (libm)", &angles, |x| {
        let (s, c) = math::sin_cos(x);
        s + c
    });
    bench_one(c, "sin_cos/std", &angles, |x| {
        let (s, c) = x.sin_cos();
        s + c
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = math_functions
}
criterion_main!(benches);
