//! The case table as Parquet: one row per case, written whole (in memory, then through
//! [`sim::output::OutputFile`]: a temporary file in the same directory renamed into place).
//!
//! Columns, all `REQUIRED` (no nulls: a value not measured is NaN, and `status` says why):
//! `k` INT64; `status` UTF8 (`ok`, `rejected`, `failed`); `reason` UTF8 (empty when `ok`); one
//! DOUBLE per dispersed parameter, named after it (`jx_kgm2`, `e`, …), holding the value the
//! case used (nominal + deviation); then `ns_deg`, `ew_deg` DOUBLE, `within_budget` BOOLEAN,
//! `nutation_damping_time_s`, `nutation_angle_max_deg`, `peak_voltage_v`,
//! `thruster_impulse_n_s` DOUBLE, `diverged` BOOLEAN ([`crate::CaseMetrics`]; the thruster
//! impulse is 0 except in campaigns of the attitude system, whose dispersed thruster parameters,
//! `thruster_misalignment_deg` and `thruster_impulse_error`, are parameter columns like any). Rows are in
//! increasing k, in one row group, uncompressed (the build carries no codec).
//!
//! The file's key–value metadata `dualspin.campaign` holds the campaign's fingerprint (a JSON
//! object: dualspin's version, the [`crate::CampaignSpec`], the dispersed parameters, a digest
//! of the scenario), so files of different campaigns are never mixed; `dualspin.scenario_file`
//! records the scenario's path as given (not compared). The bytes depend on the rows and the
//! fingerprint only: equal tables are equal files.

use crate::MonteCarloError;
use crate::campaign::{CaseMetrics, CaseRecord, Status};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::RowAccessor;
use parquet::schema::parser::parse_message_type;
use std::path::Path;
use std::sync::Arc;

/// The metadata key of the fingerprint.
pub const FINGERPRINT_KEY: &str = "dualspin.campaign";
/// The metadata key of the scenario file's path.
pub const SCENARIO_FILE_KEY: &str = "dualspin.scenario_file";

/// The metric columns, after the parameters.
pub const METRIC_COLUMNS: [&str; 8] = [
    "ns_deg",
    "ew_deg",
    "within_budget",
    "nutation_damping_time_s",
    "nutation_angle_max_deg",
    "peak_voltage_v",
    "thruster_impulse_n_s",
    "diverged",
];

/// A table read back: its fingerprint, scenario path, parameter names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The campaign fingerprint (JSON text).
    pub fingerprint: String,
    /// The scenario file's path as given (empty: the embedded default).
    pub scenario_file: String,
    /// The dispersed parameters' column names.
    pub parameters: Vec<String>,
    /// The rows.
    pub rows: Vec<CaseRecord>,
}

fn schema(parameters: &[String]) -> String {
    let mut s = String::from(
        "message cases {\n  REQUIRED INT64 k;\n  REQUIRED BYTE_ARRAY status (UTF8);\n  REQUIRED BYTE_ARRAY reason (UTF8);\n",
    );
    for p in parameters {
        s.push_str(&format!("  REQUIRED DOUBLE {p};\n"));
    }
    for m in METRIC_COLUMNS {
        let ty = if matches!(m, "within_budget" | "diverged") {
            "BOOLEAN"
        } else {
            "DOUBLE"
        };
        s.push_str(&format!("  REQUIRED {ty} {m};\n"));
    }
    s.push('}');
    s
}

fn pq(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> MonteCarloError + '_ {
    move |e| MonteCarloError::file(path, e)
}

/// The Parquet bytes of `table` (module docs).
pub fn to_bytes(table: &Table) -> Result<Vec<u8>, MonteCarloError> {
    let here = Path::new("<memory>");
    let schema = Arc::new(parse_message_type(&schema(&table.parameters)).map_err(pq(here))?);
    let props = WriterProperties::builder()
        .set_created_by(format!("dualspin {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(vec![
            KeyValue::new(FINGERPRINT_KEY.into(), table.fingerprint.clone()),
            KeyValue::new(SCENARIO_FILE_KEY.into(), table.scenario_file.clone()),
        ]))
        .build();
    let mut w = SerializedFileWriter::new(Vec::new(), schema, Arc::new(props)).map_err(pq(here))?;
    let rows = &table.rows;
    let np = table.parameters.len();
    let f64_col = |f: &dyn Fn(&CaseRecord) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let mut rg = w.next_row_group().map_err(pq(here))?;
    let mut index = 0usize;
    while let Some(mut col) = rg.next_column().map_err(pq(here))? {
        let r = match index {
            0 => {
                let v: Vec<i64> = rows.iter().map(|r| r.k as i64).collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)
            }
            1 | 2 => {
                let v: Vec<ByteArray> = rows
                    .iter()
                    .map(|r| {
                        let s = if index == 1 {
                            r.status.name()
                        } else {
                            r.reason.as_str()
                        };
                        ByteArray::from(s)
                    })
                    .collect();
                col.typed::<ByteArrayType>().write_batch(&v, None, None)
            }
            i if i < 3 + np => {
                let v = f64_col(&|r| r.values[i - 3]);
                col.typed::<DoubleType>().write_batch(&v, None, None)
            }
            i => {
                let m = i - 3 - np;
                match METRIC_COLUMNS[m] {
                    "within_budget" | "diverged" => {
                        let v: Vec<bool> = rows
                            .iter()
                            .map(|r| {
                                if m == 2 {
                                    r.metrics.within_budget
                                } else {
                                    r.metrics.diverged
                                }
                            })
                            .collect();
                        col.typed::<BoolType>().write_batch(&v, None, None)
                    }
                    _ => {
                        let v = f64_col(&|r| metric(&r.metrics, m));
                        col.typed::<DoubleType>().write_batch(&v, None, None)
                    }
                }
            }
        };
        r.map_err(pq(here))?;
        col.close().map_err(pq(here))?;
        index += 1;
    }
    rg.close().map_err(pq(here))?;
    w.into_inner().map_err(pq(here))
}

/// The numeric metric of column `m` of [`METRIC_COLUMNS`] (the booleans as 0 or 1).
pub fn metric(x: &CaseMetrics, m: usize) -> f64 {
    match m {
        0 => x.ns_deg,
        1 => x.ew_deg,
        2 => f64::from(u8::from(x.within_budget)),
        3 => x.nutation_damping_time_s,
        4 => x.nutation_angle_max_deg,
        5 => x.peak_voltage_v,
        6 => x.thruster_impulse_n_s,
        _ => f64::from(u8::from(x.diverged)),
    }
}

/// Writes `table` to `path` atomically (module docs).
pub fn write(path: &Path, table: &Table) -> Result<(), MonteCarloError> {
    let bytes = to_bytes(table)?;
    let mut out = sim::output::OutputFile::create(path)?;
    out.write_all(&bytes)?;
    out.finish()?;
    Ok(())
}

/// Reads a table written by [`write()`].
pub fn read(path: &Path) -> Result<Table, MonteCarloError> {
    let file = std::fs::File::open(path).map_err(|e| MonteCarloError::file(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(pq(path))?;
    let meta = reader.metadata().file_metadata();
    let kv = |key: &str| {
        meta.key_value_metadata()
            .and_then(|kvs| kvs.iter().find(|kv| kv.key == key))
            .and_then(|kv| kv.value.clone())
    };
    let fingerprint = kv(FINGERPRINT_KEY).ok_or_else(|| {
        MonteCarloError::file(path, "not a dualspin case table (no campaign fingerprint)")
    })?;
    let scenario_file = kv(SCENARIO_FILE_KEY).unwrap_or_default();
    let fields = meta.schema_descr().root_schema().get_fields();
    let names: Vec<String> = fields.iter().map(|f| f.name().to_string()).collect();
    let np = names.len().saturating_sub(3 + METRIC_COLUMNS.len());
    if names.len() != 3 + np + METRIC_COLUMNS.len()
        || names[..3] != ["k", "status", "reason"]
        || names[3 + np..] != METRIC_COLUMNS
    {
        return Err(MonteCarloError::file(
            path,
            format!("unexpected columns {}", names.join(", ")),
        ));
    }
    let parameters = names[3..3 + np].to_vec();
    let bad = |what: String| MonteCarloError::file(path, what);
    let mut rows = Vec::new();
    for row in reader.get_row_iter(None).map_err(pq(path))? {
        let row = row.map_err(pq(path))?;
        let g = |i: usize| row.get_double(i).map_err(|e| bad(e.to_string()));
        let b = |i: usize| row.get_bool(i).map_err(|e| bad(e.to_string()));
        let status_name = row.get_string(1).map_err(|e| bad(e.to_string()))?;
        let status = Status::parse(status_name)
            .ok_or_else(|| bad(format!("unknown status \"{status_name}\"")))?;
        let m0 = 3 + np;
        rows.push(CaseRecord {
            k: row.get_long(0).map_err(|e| bad(e.to_string()))? as u64,
            status,
            reason: row.get_string(2).map_err(|e| bad(e.to_string()))?.clone(),
            values: (3..m0).map(g).collect::<Result<_, _>>()?,
            metrics: CaseMetrics {
                ns_deg: g(m0)?,
                ew_deg: g(m0 + 1)?,
                within_budget: b(m0 + 2)?,
                nutation_damping_time_s: g(m0 + 3)?,
                nutation_angle_max_deg: g(m0 + 4)?,
                peak_voltage_v: g(m0 + 5)?,
                thruster_impulse_n_s: g(m0 + 6)?,
                diverged: b(m0 + 7)?,
            },
        });
    }
    Ok(Table {
        fingerprint,
        scenario_file,
        parameters,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_round_trips_bit_for_bit() {
        let row = |k: u64, status, x: f64| CaseRecord {
            k,
            status,
            reason: if status == Status::Ok {
                String::new()
            } else {
                "why".into()
            },
            values: vec![x, -x / 3.0],
            metrics: CaseMetrics {
                ns_deg: x * 1e-3,
                ew_deg: f64::NAN,
                within_budget: k.is_multiple_of(2),
                nutation_damping_time_s: 0.1 + x,
                nutation_angle_max_deg: 1.0 / 7.0,
                peak_voltage_v: x.sqrt(),
                thruster_impulse_n_s: 0.0,
                diverged: k == 1,
            },
        };
        let t = Table {
            fingerprint: "{\"seed\":1}".into(),
            scenario_file: "my.toml".into(),
            parameters: vec!["jx_kgm2".into(), "e".into()],
            rows: vec![
                row(0, Status::Ok, 2.0),
                row(1, Status::Rejected, 3.5),
                row(2, Status::Failed, 0.1),
            ],
        };
        let dir = std::env::temp_dir().join(format!("mc-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.parquet");
        write(&path, &t).expect("writes");
        let back = read(&path).expect("reads");
        assert_eq!(back.fingerprint, t.fingerprint);
        assert_eq!(back.parameters, t.parameters);
        for (a, b) in back.rows.iter().zip(&t.rows) {
            assert_eq!(a.k, b.k);
            assert_eq!(a.status, b.status);
            assert_eq!(a.reason, b.reason);
            assert_eq!(
                a.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                b.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            for m in 0..METRIC_COLUMNS.len() {
                assert_eq!(
                    metric(&a.metrics, m).to_bits(),
                    metric(&b.metrics, m).to_bits()
                );
            }
        }
        // Equal tables are equal files.
        assert_eq!(std::fs::read(&path).unwrap(), to_bytes(&back).unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
