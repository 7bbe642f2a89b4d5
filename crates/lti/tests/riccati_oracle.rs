//! lti::riccati against scipy.linalg.solve_continuous_are (tests/oracles/lti_care.py, its
//! output tests/oracles/lti_care.json): the stabilising solution X, the gain K and the
//! closed-loop poles on four systems, one of them the dual (Kalman-filter) form.

use lti::riccati::{CARE_RESIDUAL_TOL, solve_care};
use nalgebra::DMatrix;
use serde_json::Value;

fn mat(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).expect("a matrix");
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn care_matches_scipy() {
    let doc: Value =
        serde_json::from_str(include_str!("../../../tests/oracles/lti_care.json")).unwrap();
    let cases = doc["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 4);
    for c in cases {
        let name = c["name"].as_str().unwrap();
        let (a, b, q, r) = (mat(&c["a"]), mat(&c["b"]), mat(&c["q"]), mat(&c["r"]));
        let s = solve_care(&a, &b, &q, &r).unwrap_or_else(|e| panic!("{name}: {e}"));
        let want = mat(&c["x"]);
        // Both solvers are backward stable; the forward error is the residual times the
        // equation's condition number (≤ 1e4 here: the weak-input oscillators have
        // ‖X‖ ≈ 1e3), so 1e-9 relative to ‖X‖ holds with margin.
        let rel = (&s.x - &want).norm() / want.norm();
        assert!(rel < 1e-9, "{name}: X differs by {rel:e}\n{}\n{want}", s.x);
        let k_rel = (&s.k - mat(&c["k"])).norm() / mat(&c["k"]).norm();
        assert!(k_rel < 1e-9, "{name}: K differs by {k_rel:e}");
        assert!(s.residual < CARE_RESIDUAL_TOL, "{name}: {}", s.residual);
        // The closed-loop poles, sorted as the oracle sorts them (real, then imaginary part):
        // 1e-8 absolute on poles of modulus ≤ 10.
        let mut poles = nalgebra::Schur::new(&a - &b * &s.k)
            .complex_eigenvalues()
            .iter()
            .copied()
            .collect::<Vec<_>>();
        poles.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let want_p: Vec<[f64; 2]> = serde_json::from_value(c["poles"].clone()).unwrap();
        assert_eq!(poles.len(), want_p.len());
        for (p, w) in poles.iter().zip(&want_p) {
            assert!(
                (p.re - w[0]).abs() < 1e-8 && (p.im - w[1]).abs() < 1e-8,
                "{name}: {p} vs {w:?}"
            );
        }
    }
}
