"""An independent reader of dualspin's case tables: pyarrow (not the parquet crate that wrote
them) reads a small campaign's shard and merged tables and checks them against dualspin's own
JSON (`montecarlo merge --json`, `montecarlo case K --json`).

Run by .ci/run with a venv that has pyarrow:  python tests/parquet/check.py target/debug/dualspin
"""
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import pyarrow.parquet as pq

dualspin = sys.argv[1]
root = pathlib.Path(__file__).resolve().parents[2]


def run(*args):
    return subprocess.run([dualspin, *args], check=True, capture_output=True, text=True).stdout


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    scenario = tmp / "campaign.toml"
    scenario.write_text(run("scenario", "show") + (root / "tests/slurm/dispersions.toml").read_text())
    campaign = ["--scenario", str(scenario), "--cases", "10", "--orbits", "0.02", "--design", "paper"]
    for shard in ("0/2", "1/2"):
        run("montecarlo", "run", *campaign, "--shard", shard, "--out", str(tmp / "out"))
    summary = json.loads(run("montecarlo", "merge", str(tmp / "out"), "--json"))

    table = pq.read_table(tmp / "out" / "merged.parquet")
    meta = table.schema.metadata
    fingerprint = json.loads(meta[b"dualspin.campaign"])
    assert fingerprint["campaign"]["cases"] == 10 and fingerprint["campaign"]["seed"] == 2026
    cols = table.column_names
    params = ["jx_kgm2", "rotor_rate_rel_platform_rad_s", "initial_nutation_deg", "e"]
    assert cols[:3] == ["k", "status", "reason"] and cols[3:7] == params, cols
    rows = table.to_pylist()
    assert [r["k"] for r in rows] == list(range(10))
    s = summary["summary"]
    assert sum(r["status"] == "rejected" for r in rows) == s["rejected"]
    assert sum(r["status"] != "rejected" and r["within_budget"] for r in rows) == s["passed"]
    shards = [pq.read_table(p).to_pylist() for p in sorted((tmp / "out").glob("shard-*.parquet"))]
    assert [r["k"] for t in shards for r in t] == list(range(10))
    # Every case as dualspin prints it alone, value for value.
    for r in rows:
        case = json.loads(run("montecarlo", "case", str(r["k"]), *campaign[:2], *campaign[4:], "--seed", "2026", "--json"))
        assert case["status"] == r["status"], (r, case)
        for p in params:
            assert case["parameters"][p] == r[p], (p, r, case)
        for m, v in case["metrics"].items():
            if v is None:  # NaN in JSON
                assert math.isnan(r[m]), (m, r)
            else:
                assert v == r[m], (m, v, r[m])
    print(f"parquet: pyarrow read {len(rows)} cases, {len(cols)} columns; they match dualspin's JSON")

    # A campaign of the attitude system with the thruster dispersions: their columns, and a
    # thruster impulse that is a whole number of quanta of the dispersed thrust.
    system = tmp / "system.toml"
    system.write_text(
        run("scenario", "show").replace("transient_s = 600.0", "transient_s = 100.0", 1)
        + "[montecarlo]\nseed = 9\n[montecarlo.dispersions]\n"
        + 'thruster_misalignment_deg = { distribution = "normal", sigma = 1.0 }\n'
        + 'thruster_impulse_error = { distribution = "uniform", lo = -0.05, hi = 0.05 }\n'
    )
    sys_campaign = ["--scenario", str(system), "--system", "--orbit", "paper", "--orbits", "0.025"]
    run("montecarlo", "run", *sys_campaign, "--cases", "4", "--out", str(tmp / "sys"))
    run("montecarlo", "merge", str(tmp / "sys"), "--json")
    table = pq.read_table(tmp / "sys" / "merged.parquet")
    fingerprint = json.loads(table.schema.metadata[b"dualspin.campaign"])
    assert fingerprint["campaign"]["system"] == {"orbit": "paper", "fault": "none"}, fingerprint
    params = ["thruster_misalignment_deg", "thruster_impulse_error"]
    assert table.column_names[3:5] == params, table.column_names
    for r in table.to_pylist():
        assert r["status"] == "ok", r
        # 22 N thrusters, 0.02 s quantum (the [system.thrusters] defaults).
        quanta = r["thruster_impulse_n_s"] / (22.0 * (1.0 + r["thruster_impulse_error"]) * 0.02)
        assert quanta >= 1 and abs(quanta - round(quanta)) < 1e-9, (quanta, r)
        case = json.loads(run("montecarlo", "case", str(r["k"]), *sys_campaign, "--seed", "9", "--json"))
        for p in params:
            assert case["parameters"][p] == r[p], (p, r, case)
        for m, v in case["metrics"].items():
            assert (v is None and math.isnan(r[m])) or v == r[m], (m, v, r[m])
    print(f"parquet: pyarrow read the attitude system's campaign ({table.num_rows} cases); it matches dualspin's JSON")
