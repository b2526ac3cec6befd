//! docs/SPEC.md §1 test vectors for the paper's robot, on both the general-`N` path and the `N = 3`
//! closed form, to 1e-12 relative (per entry, against the matrix's largest entry for zeros).

use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, TwoLinkClosedForm, Vector};

struct Case {
    q: [f64; 3],
    qdot: [f64; 3],
    d: [[f64; 3]; 3],
    h: [[f64; 3]; 3],
}

const CASES: [Case; 3] = [
    Case {
        q: [0.0, 0.0, 0.0],
        qdot: [0.0, 0.0, 0.0],
        d: [
            [43.54234042553191, 15.382978723404255, 4.819148936170213],
            [15.382978723404255, 9.851063829787234, 3.5425531914893615],
            [4.819148936170213, 3.5425531914893615, 2.202127659574468],
        ],
        h: [[0.0; 3]; 3],
    },
    Case {
        q: [0.1, 0.2, 0.3],
        qdot: [0.3, -0.2, 0.5],
        d: [
            [42.94040289772697, 15.022141849180787, 4.603003245283735],
            [15.022141849180787, 9.731327609145241, 3.4826850811683654],
            [4.603003245283735, 3.4826850811683654, 2.202127659574468],
        ],
        h: [
            [
                -0.2125909143171361,
                -0.6498211173507388,
                -0.6048932596074454,
            ],
            [0.23916878793079, -0.19806141510281267, -0.23767369812337522],
            [0.22322206376259765, 0.03961228302056253, 0.0],
        ],
    },
    Case {
        q: [2.0, -1.0, 0.7],
        qdot: [1.0, 0.5, -2.0],
        d: [
            [38.88556205617392, 12.739378002532122, 4.446920152052321],
            [12.739378002532122, 9.220640757400968, 3.2273416552962293],
            [4.446920152052321, 3.2273416552962293, 2.202127659574468],
        ],
        h: [
            [2.9515257121961307, 6.909513145414421, 0.24313299889674633],
            [-2.2309357610491616, 1.7270516721691291, 0.43176291804228223],
            [0.918028915835775, 1.2952887541268467, 0.0],
        ],
    },
];

fn assert_matrix_close(label: &str, got: &Matrix<3>, want: &[[f64; 3]; 3]) {
    let scale = want.iter().flatten().fold(1.0_f64, |m, v| m.max(v.abs()));
    for i in 0..3 {
        for j in 0..3 {
            let err = (got[(i, j)] - want[i][j]).abs();
            let tol = 1e-12 * want[i][j].abs().max(scale * 1e-3);
            assert!(
                err <= tol.max(1e-14),
                "{label}[{i}][{j}]: got {}, want {}, error {err:e}",
                got[(i, j)],
                want[i][j]
            );
        }
    }
}

fn check(model: &mut dyn Dynamics<3>, name: &str) {
    for (n, case) in CASES.iter().enumerate() {
        let q = Vector::<3>::from(case.q);
        let qdot = Vector::<3>::from(case.qdot);
        let mut d = Matrix::<3>::zeros();
        let mut h = Matrix::<3>::zeros();
        model.mass_matrix(&q, &mut d);
        model.coriolis_matrix(&q, &qdot, &mut h);
        assert_matrix_close(&format!("{name} case {n} D"), &d, &case.d);
        assert_matrix_close(&format!("{name} case {n} H"), &h, &case.h);
        let (mut d2, mut h2) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
        model.mass_and_coriolis(&q, &qdot, &mut d2, &mut h2);
        assert_eq!(d, d2, "{name}: mass_and_coriolis must match mass_matrix");
        assert_eq!(
            h, h2,
            "{name}: mass_and_coriolis must match coriolis_matrix"
        );
    }
}

#[test]
fn general_chain_matches_spec_vectors() {
    check(
        &mut PlanarChain::new(ChainParams::paper()),
        "PlanarChain<3>",
    );
}

#[test]
fn closed_form_matches_spec_vectors() {
    check(
        &mut TwoLinkClosedForm::new(ChainParams::paper()),
        "TwoLinkClosedForm",
    );
}

#[test]
fn closed_form_constants_are_spec_section_1s_for_the_paper_robot() {
    // docs/SPEC.md §1 with m = [40, 4, 3] kg (M = 47), I = [16.67, 1.5, 1.5] kg·m², L0 = L1 = 1 m,
    // Lc1 = Lc2 = 0.5 m, worked out by hand as fractions of 47.
    let want = [
        16.67 + 40.0 * 7.0 / 47.0,         // a1 = I0 + m0 (m1 + m2) L0² / M
        1.5 + (40.0 + 120.0 + 3.0) / 47.0, // a2: m0 m1 Lc1² + m0 m2 L1² + m1 m2 (L1 - Lc1)²
        1.5 + 33.0 / 47.0,                 // a3 = I2 + (m0 + m1) m2 Lc2² / M
        200.0 / 47.0,                      // a4 = m0 L0 (m1 Lc1 + m2 L1) / M
        60.0 / 47.0,                       // a5 = m0 m2 L0 Lc2 / M
        63.0 / 47.0,                       // a6 = m2 Lc2 (m0 L1 + m1 (L1 - Lc1)) / M
    ];
    let got = TwoLinkClosedForm::new(ChainParams::<3>::paper());
    for (k, (g, w)) in got.constants().iter().zip(want).enumerate() {
        assert!((g - w).abs() <= 1e-14 * w, "a{} = {g}, by hand {w}", k + 1);
    }
}
