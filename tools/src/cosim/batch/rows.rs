//! A batch's rows as one Parquet file: the columns, the same for every batch (a campaign's files form one
//! dataset, docs/campaign.md), and the writer, which renames a finished file into place.

use super::CaseRow;
use crate::cosim::hold::Hold;
use anyhow::{anyhow, Context, Result};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use std::path::Path;
use std::sync::Arc;

/// A Parquet column's values: required, or optional (None: null) where a case may have no value.
enum Values {
    Int(Vec<i64>),
    Real(Vec<f64>),
    MaybeReal(Vec<Option<f64>>),
    Flag(Vec<bool>),
    MaybeFlag(Vec<Option<bool>>),
    Text(Vec<String>),
    MaybeText(Vec<Option<String>>),
}

impl Values {
    fn schema(&self, name: &str) -> String {
        match self {
            Values::Int(_) => format!("required int64 {name};"),
            Values::Real(_) => format!("required double {name};"),
            Values::MaybeReal(_) => format!("optional double {name};"),
            Values::Flag(_) => format!("required boolean {name};"),
            Values::MaybeFlag(_) => format!("optional boolean {name};"),
            Values::Text(_) => format!("required binary {name} (UTF8);"),
            Values::MaybeText(_) => format!("optional binary {name} (UTF8);"),
        }
    }
}

/// The present values and the definition levels (1 present, 0 null) of an optional column.
fn split<T: Clone>(values: &[Option<T>]) -> (Vec<T>, Vec<i16>) {
    (values.iter().flatten().cloned().collect(), values.iter().map(|v| v.is_some() as i16).collect())
}

fn text(s: &str) -> ByteArray {
    ByteArray::from(s)
}

/// The columns of a batch, in order; the same for every batch (a campaign's files form one dataset).
fn columns(rows: &[CaseRow]) -> Vec<(&'static str, Values)> {
    use Values::*;
    let col = |f: &dyn Fn(&CaseRow) -> f64| Real(rows.iter().map(f).collect());
    let maybe = |f: &dyn Fn(&CaseRow) -> Option<f64>| MaybeReal(rows.iter().map(f).collect());
    vec![
        ("id", Int(rows.iter().map(|r| r.case.id as i64).collect())),
        ("seed", Int(rows.iter().map(|r| r.case.seed).collect())),
        ("scenario", Text(rows.iter().map(|r| r.case.scenario.id.clone()).collect())),
        ("gains", Text(rows.iter().map(|r| r.case.gain_label.clone()).collect())),
        ("comm_step", col(&|r| r.case.comm_step)),
        ("duration", col(&|r| r.case.scenario.duration)),
        ("step_policy", Text(rows.iter().map(|r| r.case.rule.policy().name().to_string()).collect())),
        ("hold_order", Int(rows.iter().map(|r| r.hold_order as i64).collect())),
        ("hold_alone", Flag(rows.iter().map(|r| r.case.hold == Hold::DeclaredOrderAlone).collect())),
        ("stop_above", col(&|r| r.case.stop_above)),
        ("master_x0", col(&|r| r.case.scenario.master_ic[0])),
        ("master_y0", col(&|r| r.case.scenario.master_ic[1])),
        ("master_z0", col(&|r| r.case.scenario.master_ic[2])),
        ("slave_x0", col(&|r| r.case.scenario.slave_ic[0])),
        ("slave_y0", col(&|r| r.case.scenario.slave_ic[1])),
        ("slave_z0", col(&|r| r.case.scenario.slave_ic[2])),
        ("law", Text(rows.iter().map(|r| r.case.law_overrides.clone()).collect())),
        ("fmi", Int(rows.iter().map(|r| i64::from(r.case.fmi.number())).collect())),
        ("first_below_1e3", maybe(&|r| r.outcome.first_below_1e3)),
        ("first_below_1e6", maybe(&|r| r.outcome.first_below_1e6)),
        ("final_e_norm", col(&|r| r.outcome.final_e_norm)),
        ("max_e_norm", col(&|r| r.outcome.max_e_norm)),
        ("diverged", Flag(rows.iter().map(|r| r.outcome.diverged).collect())),
        ("diverged_at", maybe(&|r| r.outcome.diverged_at)),
        ("stopped", MaybeText(rows.iter().map(|r| r.outcome.stopped.clone()).collect())),
        ("synchronized", Flag(rows.iter().map(|r| r.outcome.synchronized).collect())),
        ("steps", Int(rows.iter().map(|r| r.outcome.steps as i64).collect())),
        ("envelope_held", MaybeFlag(rows.iter().map(|r| r.outcome.envelope_held).collect())),
        ("envelope_ratio", maybe(&|r| r.outcome.envelope_ratio)),
        ("envelope_rate", maybe(&|r| r.outcome.envelope_rate)),
        ("wall_time_s", col(&|r| r.wall_time_s)),
    ]
}

/// Writes the rows as one Parquet row group (uncompressed: a row is ~300 bytes), through a temporary file
/// renamed into place, so a reader never sees half a file.
pub fn write_parquet(rows: &[CaseRow], path: &Path) -> Result<()> {
    let columns = columns(rows);
    let fields: Vec<String> = columns.iter().map(|(name, values)| values.schema(name)).collect();
    let schema =
        Arc::new(parquet::schema::parser::parse_message_type(&format!("message case {{ {} }}", fields.join(" ")))?);
    let tmp = path.with_extension("parquet.partial");
    let file = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let mut writer = SerializedFileWriter::new(file, schema, Arc::new(WriterProperties::builder().build()))?;
    let mut group = writer.next_row_group()?;
    for (name, values) in &columns {
        let mut w = group.next_column()?.ok_or_else(|| anyhow!("no column {name} in the schema"))?;
        match values {
            Values::Int(v) => w.typed::<Int64Type>().write_batch(v, None, None)?,
            Values::Real(v) => w.typed::<DoubleType>().write_batch(v, None, None)?,
            Values::Flag(v) => w.typed::<BoolType>().write_batch(v, None, None)?,
            Values::Text(v) => {
                w.typed::<ByteArrayType>().write_batch(&v.iter().map(|s| text(s)).collect::<Vec<_>>(), None, None)?
            }
            Values::MaybeReal(v) => {
                let (present, levels) = split(v);
                w.typed::<DoubleType>().write_batch(&present, Some(&levels), None)?
            }
            Values::MaybeFlag(v) => {
                let (present, levels) = split(v);
                w.typed::<BoolType>().write_batch(&present, Some(&levels), None)?
            }
            Values::MaybeText(v) => {
                let (present, levels) = split(v);
                let bytes: Vec<ByteArray> = present.iter().map(|s| text(s)).collect();
                w.typed::<ByteArrayType>().write_batch(&bytes, Some(&levels), None)?
            }
        };
        w.close()?;
    }
    group.close()?;
    writer.close()?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}
