//! The simulation runs that are the same computation are integrated once
//! (`audit::runs`, "Runs that are the same computation"): the shared results equal those of
//! running every case on its own, bit for bit.

use audit::AuditOptions;
use audit::runs::{SIMULATED_LOOPS, Settings, SimulationRuns, run};
use scenario::Scenario;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn shared_runs_equal_the_runs_made_one_by_one() {
    let sc = Scenario::paper_default();
    let options = AuditOptions { quick: true };
    let runs = SimulationRuns::of(&sc, &options).unwrap();
    let st = Settings::new(&sc, &options);
    for (lp, lr) in SIMULATED_LOOPS.iter().zip(&runs.loops) {
        let spec = sc.loops.get(lp.name).unwrap();
        for r in &lr.runs {
            let own = run(&sc, lp.name, spec, r.spec, &st).unwrap();
            let (a, b) = (&r.recorded, &own.recorded);
            let what = format!("{} {:?}", lp.name, r.spec);
            assert_eq!(bits(&a.t_s), bits(&b.t_s), "{what}");
            for j in 0..3 {
                assert_eq!(bits(&a.angles_deg[j]), bits(&b.angles_deg[j]), "{what}");
            }
            assert_eq!(a.info, b.info, "{what}");
            assert_eq!(
                format!("{:?}", a.metrics),
                format!("{:?}", b.metrics),
                "{what}"
            );
        }
        // Inclination does not enter: the i = 0° and 30° runs at e = 0.2 are one.
        let i30 = lr.find(0.2, 30.0, true, false).unwrap();
        let i0 = lr.find(0.2, 0.0, true, false).unwrap();
        assert_eq!(i30.max_diff(i0, lp.angle), 0.0);
    }
}
