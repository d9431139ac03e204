//! `--format parquet`: the cases table as Apache Parquet beside `cases.csv`, for pandas
//! and polars users of large studies. Streamed from the CSV in row groups of 65 536
//! rows (memory bounded by one row group), Snappy-compressed. Column types: `case_id`
//! and `bridge_id` INT64; `record`, `shape`, `class*` and `status` UTF-8 strings; every
//! other column an optional DOUBLE (an empty cell, e.g. the response of an out-of-range
//! case, is null). Built only with the `parquet` cargo feature.

use crate::Result;
use std::path::Path;

/// The cases table's output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// CSV only (the default).
    #[default]
    Csv,
    /// CSV and `cases.parquet` beside it.
    Parquet,
}

impl std::str::FromStr for Format {
    type Err = String;
    /// `csv` or `parquet`.
    fn from_str(s: &str) -> std::result::Result<Format, String> {
        match s {
            "csv" => Ok(Format::Csv),
            "parquet" => Ok(Format::Parquet),
            _ => Err(format!("{s:?}: the formats are csv and parquet")),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
#[cfg_attr(not(feature = "parquet"), allow(dead_code))]
enum Kind {
    Int,
    Text,
    Float,
}

#[cfg_attr(not(feature = "parquet"), allow(dead_code))]
fn kind(name: &str) -> Kind {
    // The cases table's own column kinds (`CaseRow::schema`): the ids as integers,
    // every other number (counts included) as an optional double, as before.
    use super::row::{CaseRow, ColumnKind};
    match (name, CaseRow::kind_of(name)) {
        ("case_id" | "bridge_id", _) => Kind::Int,
        (_, ColumnKind::Int | ColumnKind::Float) => Kind::Float,
        _ => Kind::Text,
    }
}

/// Writes `parquet_path` from the CSV table at `csv_path`.
#[cfg(feature = "parquet")]
pub fn write(csv_path: &Path, parquet_path: &Path) -> Result<()> {
    use crate::Context;
    use parquet::basic::Compression;
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::parser::parse_message_type;
    use std::sync::Arc;

    let mut r = csv::Reader::from_path(csv_path).with_context(|| format!("reading {}", csv_path.display()))?;
    let header: Vec<String> = r.headers()?.iter().map(String::from).collect();
    let kinds: Vec<Kind> = header.iter().map(|h| kind(h)).collect();
    let mut schema = String::from("message cases {\n");
    for (h, k) in header.iter().zip(&kinds) {
        let line = match k {
            Kind::Int => format!("  required int64 {h};\n"),
            Kind::Text => format!("  optional binary {h} (UTF8);\n"),
            Kind::Float => format!("  optional double {h};\n"),
        };
        schema.push_str(&line);
    }
    schema.push('}');
    let schema = Arc::new(parse_message_type(&schema)?);
    let props = Arc::new(WriterProperties::builder().set_compression(Compression::SNAPPY).build());
    let tmp = parquet_path.with_extension("parquet.tmp");
    let file = std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
    let mut w = SerializedFileWriter::new(file, schema, props)?;
    const GROUP: usize = 65_536;
    let mut rows: Vec<csv::StringRecord> = Vec::with_capacity(GROUP);
    let mut records = r.records();
    let mut line = 1usize;
    loop {
        rows.clear();
        for rec in records.by_ref() {
            line += 1;
            let rec = rec.with_context(|| format!("{}: line {line}", csv_path.display()))?;
            rows.push(rec);
            if rows.len() == GROUP {
                break;
            }
        }
        if rows.is_empty() {
            break;
        }
        let mut g = w.next_row_group()?;
        let mut col = 0usize;
        while let Some(mut cw) = g.next_column()? {
            fn cell(row: &csv::StringRecord, col: usize) -> &str {
                row.get(col).unwrap_or("")
            }
            match kinds[col] {
                Kind::Int => {
                    let v: Vec<i64> = rows
                        .iter()
                        .map(|row| cell(row, col).parse::<i64>())
                        .collect::<std::result::Result<_, _>>()
                        .with_context(|| format!("column {}: not an integer", header[col]))?;
                    cw.typed::<Int64Type>().write_batch(&v, None, None)?;
                }
                Kind::Text => {
                    let mut v = Vec::new();
                    let mut def = Vec::with_capacity(rows.len());
                    for row in &rows {
                        let c = cell(row, col);
                        if c.is_empty() {
                            def.push(0i16);
                        } else {
                            def.push(1);
                            v.push(ByteArray::from(c));
                        }
                    }
                    cw.typed::<ByteArrayType>().write_batch(&v, Some(&def), None)?;
                }
                Kind::Float => {
                    let mut v = Vec::new();
                    let mut def = Vec::with_capacity(rows.len());
                    for row in &rows {
                        match cell(row, col).parse::<f64>() {
                            Ok(x) => {
                                def.push(1i16);
                                v.push(x);
                            }
                            Err(_) => def.push(0),
                        }
                    }
                    cw.typed::<DoubleType>().write_batch(&v, Some(&def), None)?;
                }
            }
            cw.close()?;
            col += 1;
        }
        g.close()?;
    }
    w.close()?;
    std::fs::rename(&tmp, parquet_path)?;
    Ok(())
}

/// Without the `parquet` feature: the error of [`ensure_available`].
#[cfg(not(feature = "parquet"))]
pub fn write(_csv_path: &Path, _parquet_path: &Path) -> Result<()> {
    ensure_available()
}

/// An error that says how to get Parquet support when this build has none (checked
/// before a study starts, not after its analyses).
pub fn ensure_available() -> Result<()> {
    if cfg!(feature = "parquet") {
        return Ok(());
    }
    crate::bail!(
        "this rockfrag was built without Parquet support: build rockfrag-cli with its default features (`parquet` is one of them), or use the default CSV"
    )
}

#[cfg(all(test, feature = "parquet"))]
mod tests {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    #[test]
    fn parquet_holds_the_csv_values_with_nulls_for_empty_cells() {
        let d = std::env::temp_dir().join(format!("rockfrag-pq-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let csv_path = d.join("cases.csv");
        std::fs::write(
            &csv_path,
            "case_id,bridge_id,record,scale_factor,class,drift_ratio,status\n0,3,RSN1.AT2,0.5,rocking,0.0125,ok\n1,3,RSN2.AT2,7.5,,,out_of_range: scale\n",
        )
        .unwrap();
        let pq = d.join("cases.parquet");
        super::write(&csv_path, &pq).unwrap();
        let r = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
        assert_eq!(r.metadata().file_metadata().num_rows(), 2);
        let rows: Vec<_> = r.get_row_iter(None).unwrap().map(|x| x.unwrap()).collect();
        let f: Vec<(String, Field)> = rows[0].get_column_iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        assert_eq!(f[0].1, Field::Long(0));
        assert_eq!(f[2].1, Field::Str("RSN1.AT2".into()));
        assert_eq!(f[5].1, Field::Double(0.0125));
        let g: Vec<Field> = rows[1].get_column_iter().map(|(_, v)| v.clone()).collect();
        assert_eq!(g[4], Field::Null);
        assert_eq!(g[5], Field::Null);
        assert_eq!(g[3], Field::Double(7.5));
        std::fs::remove_dir_all(&d).ok();
    }
}
