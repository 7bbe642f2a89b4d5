//! Each finding's numbers against independent values: the printed matrices and
//! tests/oracles/dualspin_consistent.json (sympy/numpy).

use model::findings::{Finding, findings};
use model::identify::paper_mean_motion_rad_s;
use serde_json::Value;

const ORACLE: &str = include_str!("../../../tests/oracles/dualspin_consistent.json");

fn oracle() -> Value {
    serde_json::from_str(ORACLE).expect("oracle JSON is valid")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn get<'a>(all: &'a [Finding], id: &str) -> &'a Finding {
    all.iter()
        .find(|f| f.id == id)
        .unwrap_or_else(|| panic!("finding {id} present"))
}

/// Relative agreement; `rel` is stated per call.
fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got:e}, want {want:e}"
    );
}

fn eig_extreme(v: &Value, pick: impl Fn(f64, f64) -> f64) -> f64 {
    v.as_array()
        .expect("list")
        .iter()
        .map(|z| pick(num(&z[0]), num(&z[1])))
        .fold(f64::MIN, f64::max)
}

#[test]
fn findings_values_match_independent_sources() {
    let o = oracle();
    let all = findings().expect("findings compute");
    // Same arithmetic in numpy: 1e-9 relative; printed numbers: exact literals (1e-15).
    let f1 = get(&all, "F1");
    close(f1.paper_value, 9.7138e-4, 1e-4, "F1 printed formula A22");
    // Our formula reproduces the printed A22 (identified from it): 1e-12.
    close(f1.our_value, -9.7138e-4, 1e-12, "F1 our formula");
    let f2 = get(&all, "F2");
    close(f2.paper_value, -1.1912e-6, 1e-15, "F2 printed");
    close(
        f2.our_value,
        num(&o["identification"]["a33_model"]),
        1e-9,
        "F2 ours",
    );
    assert!(
        (f2.relative_difference - 2.0).abs() < 1e-3,
        "opposite signs"
    );
    // Nutation real parts (max imaginary part picks the nutation pair).
    let nut_re = |key: &str| {
        let l = o[key].as_array().expect("list");
        let z = l
            .iter()
            .max_by(|a, b| num(&a[1]).total_cmp(&num(&b[1])))
            .expect("nonempty");
        num(&z[0])
    };
    let f2b = get(&all, "F2b");
    close(f2b.paper_value, nut_re("eig_eq2"), 1e-6, "F2b paper");
    // Ours is the reconstructed paper form; the oracle flips the printed A33. They differ by the
    // 1.5e-5 A32 residual and A33's printed rounding, so 1e-4 relative.
    close(
        f2b.our_value,
        nut_re("eig_eq2_a33_corrected"),
        1e-4,
        "F2b ours",
    );
    let f3 = get(&all, "F3");
    close(
        f3.paper_value,
        num(&o["identification"]["gz_over_jz_printed"]),
        1e-9,
        "F3 paper",
    );
    close(
        f3.our_value,
        num(&o["identification"]["gz_over_jz_corrected"]),
        1e-9,
        "F3 ours",
    );
    for (id, key, printed) in [
        ("F4a", "a14", -6.1872e-7),
        ("F4b", "a25", 7.2937e-7),
        ("F4c", "a35", -1.3422e-7),
    ] {
        let f = get(&all, id);
        close(f.paper_value, printed, 1e-15, id);
        close(f.our_value, num(&o["textbook_gg"][key]), 1e-9, id);
    }
    // docs/physics.md §4.4: no single scale factor (of either sign) maps the printed entries onto
    // the textbook ones: the three ratios differ pairwise by more than a factor 2.
    let ratios: Vec<f64> = ["F4a", "F4b", "F4c"]
        .iter()
        .map(|id| get(&all, id).paper_value / get(&all, id).our_value)
        .collect();
    for i in 0..3 {
        for j in i + 1..3 {
            let r = (ratios[i] / ratios[j]).abs();
            assert!(!(0.5..=2.0).contains(&r), "ratios {ratios:?}");
        }
    }
    let f5 = get(&all, "F5");
    close(
        f5.paper_value,
        eig_extreme(&o["eig_eq6"], |re, _| re),
        1e-6,
        "F5 paper",
    );
    // Ours is the undamped orbital mode: real part zero to rounding (|λ| ~ 1e-3, eps ~ 1e-16).
    assert!(f5.our_value.abs() < 1e-10, "F5 ours {}", f5.our_value);
    let n0 = paper_mean_motion_rad_s();
    let f6 = get(&all, "F6");
    assert_eq!(f6.paper_value, 0.0);
    close(f6.our_value, -n0, 1e-15, "F6");
    let f7 = get(&all, "F7");
    assert_eq!(f7.paper_value, 0.0);
    close(f7.our_value, num(&o["consistent"]["bias"][0]), 1e-9, "F7");
    let slow_im = |key: &Value| eig_extreme(key, |_, im| if im < 0.1 { im } else { f64::MIN });
    let f8 = get(&all, "F8");
    close(
        f8.paper_value,
        slow_im(&o["eig_paper_form_textbook_gg"]),
        1e-6,
        "F8 paper",
    );
    close(
        f8.our_value,
        slow_im(&o["consistent"]["eig_gg_only_n0_zero"]),
        1e-6,
        "F8 ours",
    );
    let f9 = get(&all, "F9");
    close(
        f9.paper_value,
        num(&o["nutation_rad_s"]["inertial_fixed"]),
        1e-10,
        "F9 paper",
    );
    close(
        f9.our_value,
        num(&o["nutation_rad_s"]["relative"]),
        1e-10,
        "F9 ours",
    );
    let f10 = get(&all, "F10");
    // Affine in δn: the central difference is exact up to rounding (1e-8 absolute).
    assert!((f10.paper_value + 1.0).abs() < 1e-8, "{}", f10.paper_value);
    assert!(f10.our_value.abs() < 1e-8, "{}", f10.our_value);
}

#[test]
fn finding_ids_are_unique_and_documented() {
    let all = findings().expect("findings compute");
    assert_eq!(all.len(), 13);
    for (i, f) in all.iter().enumerate() {
        assert!(
            all[i + 1..].iter().all(|g| g.id != f.id),
            "duplicate {}",
            f.id
        );
        assert!(!f.title.is_empty() && !f.quantity.is_empty() && f.explanation.len() > 40);
        assert!((0.0..=2.0).contains(&f.relative_difference), "{}", f.id);
        assert!(f.to_string().starts_with(f.id));
        let scale = f.paper_value.abs().max(f.our_value.abs());
        if scale > 0.0 {
            let want = (f.paper_value - f.our_value).abs() / scale;
            assert!((f.relative_difference - want).abs() < 1e-15);
        }
    }
}
