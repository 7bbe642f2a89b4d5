//! Run fingerprints (`sim::closed_loop::fingerprint`, `Study::linear_fingerprint`): equal
//! fingerprints record the same run bit for bit, and what changes a run changes its
//! fingerprint.

use design::Compensator;
use model::{ModelId, ReferenceFrame};
use scenario::{InputChoice, InputKind, LoopId, Scenario};
use sim::{Overrides, Span, Study};

/// A 300 s study at 1 s output of loop `id` at (e, i), `extra` overriding the rest (and the
/// span, if it gives one).
fn study(id: LoopId, e: f64, i_deg: f64, extra: Overrides) -> Study {
    let o = Overrides {
        e: Some(e),
        i_deg: Some(i_deg),
        span: extra.span.or(Some(Span::Seconds(300.0))),
        dt_s: Some(1.0),
        ..extra
    };
    Study::new(&Scenario::paper_default(), id, &o).expect("a valid study")
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The recorded angles, times and run info, bit for bit.
fn same_recording(a: &Study, b: &Study) -> bool {
    let (ra, rb) = (a.record().unwrap().linear, b.record().unwrap().linear);
    bits(&ra.t_s) == bits(&rb.t_s)
        && (0..3).all(|j| bits(&ra.angles_deg[j]) == bits(&rb.angles_deg[j]))
        && ra.info == rb.info
        && format!("{:?}", ra.metrics) == format!("{:?}", rb.metrics)
}

#[test]
fn inclination_in_lvlh_axes_leaves_the_fingerprint_and_the_run_unchanged() {
    for id in LoopId::ALL {
        let a = study(id, 0.2, 30.0, Overrides::default());
        let b = study(id, 0.2, 0.0, Overrides::default());
        let (fa, fb) = (
            a.linear_fingerprint().unwrap(),
            b.linear_fingerprint().unwrap(),
        );
        assert!(fa.is_some(), "{id}: a time-varying run is fingerprinted");
        assert_eq!(fa, fb, "{id}");
        assert!(
            same_recording(&a, &b),
            "{id}: equal fingerprints, equal runs"
        );
    }
}

#[test]
fn open_loops_share_a_fingerprint_only_when_bit_for_bit_equal() {
    let open = || Overrides {
        compensator: Some(Compensator::gain_only(0.0).unwrap()),
        input: Some(InputChoice::Kind(InputKind::None)),
        ..Overrides::default()
    };
    // One loop's open loop at two inclinations: the same run.
    let a = study(LoopId::Lateral, 0.2, 30.0, open());
    let b = study(LoopId::Lateral, 0.2, 0.0, open());
    assert_eq!(
        a.linear_fingerprint().unwrap(),
        b.linear_fingerprint().unwrap()
    );
    assert!(same_recording(&a, &b));
    // The lateral and directional open loops are the same Eq. 6 plant, but closing C = 0 with
    // the two feedback signs leaves one entry of A_cl0 +0 in one and −0 in the other: the
    // fingerprint compares bits, so they are not taken as the same run.
    let c = study(LoopId::Directional, 0.2, 30.0, open());
    assert_ne!(
        a.linear_fingerprint().unwrap(),
        c.linear_fingerprint().unwrap()
    );
}

#[test]
fn what_changes_the_run_changes_the_fingerprint() {
    let base = study(LoopId::Lateral, 0.2, 30.0, Overrides::default());
    let f = base.linear_fingerprint().unwrap();
    // The eccentricity, the span, the input, and inclination where it enters (the
    // consistent model in equatorially referenced axes).
    let others = [
        study(LoopId::Lateral, 0.1, 30.0, Overrides::default()),
        study(
            LoopId::Lateral,
            0.2,
            30.0,
            Overrides {
                span: Some(Span::Seconds(200.0)),
                ..Overrides::default()
            },
        ),
        study(
            LoopId::Lateral,
            0.2,
            30.0,
            Overrides {
                input: Some(InputChoice::Kind(InputKind::None)),
                ..Overrides::default()
            },
        ),
    ];
    for o in &others {
        assert_ne!(o.linear_fingerprint().unwrap(), f);
    }
    let equatorial = |i_deg| {
        study(
            LoopId::Lateral,
            0.2,
            i_deg,
            Overrides {
                model: Some(ModelId::Physical),
                frame: Some(ReferenceFrame::Equatorial),
                ..Overrides::default()
            },
        )
    };
    assert_ne!(
        equatorial(30.0).linear_fingerprint().unwrap(),
        equatorial(0.0).linear_fingerprint().unwrap()
    );
}

#[test]
fn time_invariant_and_nonlinear_studies_are_not_fingerprinted() {
    let circular = study(LoopId::Lateral, 0.0, 30.0, Overrides::default());
    assert_eq!(circular.linear_fingerprint().unwrap(), None);
    let nonlinear = study(
        LoopId::Lateral,
        0.2,
        30.0,
        Overrides {
            model: Some(ModelId::Nonlinear),
            ..Overrides::default()
        },
    );
    assert_eq!(nonlinear.linear_fingerprint().unwrap(), None);
}
