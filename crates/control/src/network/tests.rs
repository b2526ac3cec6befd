//! Tests of the product networks: the basis by hand, node layout, adaptation.

use super::*;
use approx::assert_relative_eq;

#[test]
fn mother_functions_by_hand() {
    // f(0) = 1; f(1) = 0; f(0.5) = 0.75 e^-0.125 = 0.6618726769384466;
    // f(2) = -3 e^-2 = -0.40600584970983811.
    assert_eq!(MexicanHat::eval(0.0), 1.0);
    assert_eq!(MexicanHat::eval(1.0), 0.0);
    assert_relative_eq!(MexicanHat::eval(0.5), 0.6618726769384466, epsilon = 1e-15);
    assert_relative_eq!(MexicanHat::eval(-2.0), -0.4060058497098381, epsilon = 1e-15);
    // Gaussian: g(0) = 1, g(1) = e^-0.5 = 0.6065306597126334.
    assert_eq!(Gaussian::eval(0.0), 1.0);
    assert_relative_eq!(Gaussian::eval(-1.0), 0.6065306597126334, epsilon = 1e-15);
}

#[test]
fn product_basis_by_hand() {
    let net = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
    assert_eq!(net.nodes(), 27);
    let mut omega = [0.0; 27];
    // x = (0, 1, 1), b = 2. Node 13 = (l0, l1, l2) = (1, 1, 1), centre (0, 0, 0):
    //   z = (0, 0.5, 0.5): omega = 1 * 0.75 e^-0.125 * 0.75 e^-0.125 = 0.5625 e^-0.25
    //     = 0.43807544047766522.
    // Node 26 = (2, 2, 2), centre (1, 1, 1): z = (-0.5, 0, 0): 0.75 e^-0.125 = 0.66187267693844.
    // Node 0 = (0, 0, 0), centre (-1, -1, -1): z = (0.5, 1, 1): 0 (f(1) = 0).
    net.basis([0.0, 1.0, 1.0], &mut omega);
    assert_relative_eq!(omega[13], 0.5625 * (-0.25f64).exp(), epsilon = 1e-15);
    assert_relative_eq!(omega[13], 0.4380754404776652, epsilon = 1e-15);
    assert_relative_eq!(omega[26], 0.6618726769384466, epsilon = 1e-15);
    assert_eq!(omega[0], 0.0);
    // Gaussian at node 13: exp(-(0 + 0.25 + 0.25)/2) = e^-0.25 = 0.7788007830714049.
    let rbf = RbfNetwork::<3>::new(&NetworkParams::default(), "rbf").unwrap();
    rbf.basis([0.0, 1.0, 1.0], &mut omega);
    assert_relative_eq!(omega[13], 0.7788007830714049, epsilon = 1e-15);
}

#[test]
fn estimate_is_weights_dot_basis() {
    let mut net = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
    let x = [0.3, -0.7, 1.1];
    let mut omega = [0.0; 27];
    net.basis(x, &mut omega);
    for (i, w0) in [0.1, 0.2, 0.5].into_iter().enumerate() {
        let direct: f64 = omega.iter().map(|o| w0 * o).sum();
        assert_relative_eq!(net.estimate(i, x), direct, epsilon = 1e-14);
    }
}

#[test]
fn estimate_after_learning_weighs_each_node_by_its_own_weight() {
    // After a step at one input the 27 weights differ; the estimate at another input is the sum
    // of weight times node value, node by node, for both the shared and the direct form.
    for centres in [[-1.0, 0.0, 1.0], [-1.0, 0.3, 1.0]] {
        let params = NetworkParams {
            centres: CentreLevels::from_slice(&centres).unwrap(),
            ..NetworkParams::default()
        };
        let mut net = WaveletNetwork::<3>::new(&params, "wnn").unwrap();
        net.step(1, [0.4, -0.2, 0.9], 30.0, 0.01);
        let w = net.weights(1).to_vec();
        assert!(
            w.iter().any(|&v| v != w[0]),
            "the step made the weights differ"
        );
        let x = [0.3, -0.7, 1.1];
        let mut omega = [0.0; 27];
        net.basis(x, &mut omega);
        let direct: f64 = w.iter().zip(&omega).map(|(a, b)| a * b).sum();
        assert_relative_eq!(net.estimate(1, x), direct, epsilon = 1e-14);
    }
}

/// Node values from [`ProductNetwork::node_factors`] against the direct products of
/// [`ProductNetwork::factors`], over a grid of inputs; returns the worst relative difference
/// in units of `(1 + |z|^2) eps`, `|z|^2` summed over the three inputs at the node.
fn shared_vs_direct<F: Wavelet>(params: &NetworkParams) -> f64 {
    let net = ProductNetwork::<3, F>::new(params, "wnn").unwrap();
    let (c, b) = (net.levels().to_vec(), params.dilation);
    let l = c.len();
    let mut worst: f64 = 0.0;
    let values: Vec<f64> = (-60..=60).map(|k| k as f64 * 0.37 + 0.011).collect();
    for &x0 in &values {
        for &x1 in values.iter().step_by(7) {
            for &x2 in values.iter().step_by(11) {
                let x = [x0, x1, x2];
                let (shared, direct) = (net.node_factors(x), net.factors(x));
                let mut j = [0usize; 3];
                for _ in 0..l * l * l {
                    let node = |f: &Factors| f[0][j[0]] * f[1][j[1]] * f[2][j[2]];
                    let (a, d) = (node(&shared), node(&direct));
                    let z2: f64 = (0..3).map(|k| ((x[k] - c[j[k]]) / b).powi(2)).sum();
                    if a != d {
                        let err = (a - d).abs() / d.abs().max(1e-300);
                        worst = worst.max(err / ((1.0 + z2) * f64::EPSILON));
                    }
                    // next node (l0, l1, l2) in order
                    for k in (0..3).rev() {
                        j[k] += 1;
                        if j[k] < l {
                            break;
                        }
                        j[k] = 0;
                    }
                }
            }
        }
    }
    worst
}

#[test]
fn shared_exponentials_agree_with_the_direct_form() {
    let paper = NetworkParams::default();
    let five = NetworkParams {
        centres: CentreLevels::from_slice(&[-2.0, -1.0, 0.0, 1.0, 2.0]).unwrap(),
        dilation: 0.8,
        ..paper
    };
    let one = NetworkParams {
        centres: CentreLevels::from_slice(&[0.5]).unwrap(),
        ..paper
    };
    let offset = NetworkParams {
        centres: CentreLevels::from_slice(&[0.1, 0.35, 0.6, 0.85]).unwrap(),
        dilation: 0.3,
        ..paper
    };
    for params in [paper, five, one, offset] {
        for worst in [
            shared_vs_direct::<MexicanHat>(&params),
            shared_vs_direct::<Gaussian>(&params),
        ] {
            assert!(
                worst <= 8.0,
                "{:?}: {worst} (1 + |z|^2) eps",
                params.centres
            );
        }
    }
    // The paper's operating range (|x| <= 2, so |z|^2 <= 3 * 2.25): within 1e-14 relative.
    let net = WaveletNetwork::<3>::new(&paper, "wnn").unwrap();
    for x in [
        [0.3, -0.7, 1.1],
        [-2.0, 2.0, 0.0],
        [1.0, 1.0, 1.0],
        [1e-9, -1e-9, 0.0],
    ] {
        let a = net.node_factors(x);
        let (mut oa, mut od) = ([0.0; 27], [0.0; 27]);
        net.basis(x, &mut od); // direct
        let mut j = 0;
        for &f0 in &a[0][..3] {
            for &f1 in &a[1][..3] {
                for &f2 in &a[2][..3] {
                    oa[j] = f0 * f1 * f2;
                    j += 1;
                }
            }
        }
        for (p, q) in oa.iter().zip(&od) {
            assert!(
                (p - q).abs() <= 1e-14 * q.abs(),
                "x = {x:?}: {p:e} vs {q:e}"
            );
        }
    }
}

#[test]
fn even_grids_are_detected_with_their_spacing() {
    let grid = |c: &[f64], b: f64| EvenGrid::detect(c, 1.0 / b);
    // The paper's levels, b = 2: delta = 1/2, delta^2/2 = 1/8, q = exp(-1/4).
    let paper = grid(&[-1.0, 0.0, 1.0], 2.0).unwrap();
    assert_eq!(paper.delta, 0.5);
    assert_eq!(paper.half_delta_sq, 0.125);
    assert_relative_eq!(paper.ratio_step, 0.7788007830714049, epsilon = 1e-16);
    // Two levels are a grid with one spacing: delta = 3 / 1.5 = 2, q = exp(-4).
    let two = grid(&[-1.0, 2.0], 1.5).unwrap();
    assert_eq!((two.delta, two.half_delta_sq), (2.0, 2.0));
    assert_relative_eq!(two.ratio_step, 0.01831563888873418, epsilon = 1e-17);
    // Offset levels whose spacing is not exact in binary: 0.25 / 0.3 within round-off.
    let offset = grid(&[0.1, 0.35, 0.6, 0.85], 0.3).unwrap();
    assert_relative_eq!(offset.delta, 0.25 / 0.3, epsilon = 1e-15);
    // Far from zero the tolerance grows with the levels' magnitude: these are 1.1e-13 off an
    // exact grid, within 4 ulps of 1000.3 (8.9e-13).
    let far = grid(&[1000.0, 1000.1, 1000.2, 1000.3], 0.5).unwrap();
    assert_relative_eq!(far.delta, 0.2, epsilon = 1e-12);
    // One level: no spacing, a ratio of one.
    let one = grid(&[0.5], 2.0).unwrap();
    assert_eq!(
        (one.delta, one.half_delta_sq, one.ratio_step),
        (0.0, 0.0, 1.0)
    );
    // Uneven levels, even a few ulps past the tolerance of 4 ulps of the largest magnitude.
    assert_eq!(grid(&[-1.0, 0.3, 1.0], 2.0), None);
    assert_eq!(grid(&[-1.0, 2e-15, 1.0], 2.0), None);
    assert!(grid(&[-1.0, 4e-16, 1.0], 2.0).is_some());
    // The networks use what was detected: the Gaussian-enveloped bases on even grids only.
    let paper_params = NetworkParams::default();
    assert_eq!(
        WaveletNetwork::<3>::new(&paper_params, "wnn")
            .unwrap()
            .setup
            .shared,
        Some(paper)
    );
    assert_eq!(
        RbfNetwork::<3>::new(&paper_params, "rbf")
            .unwrap()
            .setup
            .shared,
        Some(paper)
    );
    let irregular = NetworkParams {
        centres: CentreLevels::from_slice(&[-1.0, 0.3, 1.0]).unwrap(),
        ..paper_params
    };
    assert_eq!(
        WaveletNetwork::<3>::new(&irregular, "wnn")
            .unwrap()
            .setup
            .shared,
        None
    );
}

#[test]
fn irregular_grids_and_far_inputs_use_the_direct_form() {
    let irregular = NetworkParams {
        centres: CentreLevels::from_slice(&[-1.0, 0.3, 1.0]).unwrap(),
        ..NetworkParams::default()
    };
    let net = WaveletNetwork::<3>::new(&irregular, "wnn").unwrap();
    let x = [0.3, -0.7, 1.1];
    assert_eq!(net.node_factors(x), net.factors(x));
    // Far from every centre (|z| > 16) and non-finite inputs: the direct form, exactly.
    let net = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
    for x in [[40.0, 0.0, 0.0], [0.0, -1e6, 0.0], [0.0, 0.0, f64::NAN]] {
        let (a, d) = (net.node_factors(x), net.factors(x));
        assert_eq!(format!("{a:?}"), format!("{d:?}"), "x = {x:?}");
    }
    // Far from one end of a wide grid only (|z| = 40 at level 0, 0 at level 2), on every input:
    // direct too.
    let wide = NetworkParams {
        centres: CentreLevels::from_slice(&[-40.0, 0.0, 40.0]).unwrap(),
        dilation: 2.0,
        ..NetworkParams::default()
    };
    let net = WaveletNetwork::<3>::new(&wide, "wnn").unwrap();
    assert!(net.setup.shared.is_some());
    for x in [[40.0; 3], [-40.0; 3]] {
        assert_eq!(net.node_factors(x), net.factors(x), "x = {x:?}");
    }
}

#[test]
fn validation_names_fields() {
    let p = NetworkParams {
        dilation: 0.0,
        ..NetworkParams::default()
    };
    assert_eq!(
        WaveletNetwork::<3>::new(&p, "wnn").unwrap_err().to_string(),
        "`wnn.dilation` = 0: expected positive"
    );
    let p = NetworkParams {
        weight_max: Some(0.15),
        ..NetworkParams::default()
    };
    assert_eq!(
        WaveletNetwork::<3>::new(&p, "wnn").unwrap_err().to_string(),
        "`wnn.initial_weights[1]` = 0.2: expected <= weight_max (= 0.15)"
    );
    assert_eq!(
        WaveletNetwork::<2>::new(&NetworkParams::default(), "wnn")
            .unwrap_err()
            .to_string(),
        "`wnn.initial_weights` = 3 values: expected 1 value or 2 values (one per coordinate)"
    );
}
