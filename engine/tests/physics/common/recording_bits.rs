//! Every dataset of a recording as raw bits, by path, to compare two
//! recordings bit for bit (shared with the command's tests by `#[path]`).

#![allow(dead_code)]

use std::path::Path;

use hdf5::types::{FixedUnicode, FloatSize, IntSize, TypeDescriptor, VarLenUnicode};

/// The datasets that hold measured wall-clock times, which no two runs share.
pub const WALL_CLOCK: [&str; 5] = [
    "summary/wall_seconds",
    "summary/stages/seconds",
    "checkpoint/wall_seconds_periodic_0",
    "checkpoint/wall_seconds_periodic_1",
    "checkpoint/wall_seconds_last",
];

/// One dataset's shape and values (numbers as their bit patterns, text as bytes).
#[derive(Debug, PartialEq)]
pub struct Data {
    pub shape: Vec<usize>,
    pub values: Vec<u64>,
}

fn text_bits(strings: impl Iterator<Item = String>) -> Vec<u64> {
    let mut out = Vec::new();
    for s in strings {
        out.push(s.len() as u64);
        out.extend(s.bytes().map(u64::from));
    }
    out
}

fn read(ds: &hdf5::Dataset, name: &str) -> Vec<u64> {
    let desc = ds.dtype().unwrap().to_descriptor().unwrap();
    match desc {
        TypeDescriptor::Float(FloatSize::U8) => ds
            .read_raw::<f64>()
            .unwrap()
            .iter()
            .map(|v| v.to_bits())
            .collect(),
        TypeDescriptor::Float(FloatSize::U4) => ds
            .read_raw::<f32>()
            .unwrap()
            .iter()
            .map(|v| u64::from(v.to_bits()))
            .collect(),
        TypeDescriptor::Integer(_) => ds
            .read_raw::<i64>()
            .unwrap()
            .iter()
            .map(|&v| v as u64)
            .collect(),
        TypeDescriptor::Unsigned(IntSize::U1) | TypeDescriptor::Boolean => ds
            .read_raw::<u8>()
            .unwrap()
            .iter()
            .map(|&v| u64::from(v))
            .collect(),
        TypeDescriptor::Unsigned(_) => ds.read_raw::<u64>().unwrap(),
        TypeDescriptor::VarLenUnicode => text_bits(
            ds.read_raw::<VarLenUnicode>()
                .unwrap()
                .iter()
                .map(|s| s.as_str().to_string()),
        ),
        TypeDescriptor::FixedUnicode(128) => text_bits(
            ds.read_raw::<FixedUnicode<128>>()
                .unwrap()
                .iter()
                .map(|s| s.as_str().to_string()),
        ),
        TypeDescriptor::FixedUnicode(2048) => text_bits(
            ds.read_raw::<FixedUnicode<2048>>()
                .unwrap()
                .iter()
                .map(|s| s.as_str().to_string()),
        ),
        other => panic!("{name}: dataset of type {other:?} not compared"),
    }
}

fn walk(group: &hdf5::Group, prefix: &str, out: &mut Vec<(String, Data)>) {
    let mut names = group.member_names().unwrap();
    names.sort();
    for name in names {
        let path = format!("{prefix}{name}");
        if let Ok(ds) = group.dataset(&name) {
            let values = read(&ds, &path);
            out.push((
                path,
                Data {
                    shape: ds.shape(),
                    values,
                },
            ));
        } else if let Ok(g) = group.group(&name) {
            walk(&g, &format!("{path}/"), out);
        }
    }
}

/// Every dataset of the recording at `path` (opened as a SWMR reader, so a
/// killed run's file reads too), sorted by path.
pub fn datasets(path: &Path) -> Vec<(String, Data)> {
    let f = hdf5::File::open_as(path, hdf5::OpenMode::ReadSWMR).unwrap();
    let mut out = Vec::new();
    walk(&f, "", &mut out);
    out
}

/// Asserts that the recordings `a` and `b` hold the same datasets with the
/// same bits, except those named in `wall_clock` (measured times, which no
/// two runs share); returns how many were compared.
pub fn assert_identical(a: &Path, b: &Path, wall_clock: &[&str]) -> usize {
    let (x, y) = (datasets(a), datasets(b));
    let names = |d: &[(String, Data)]| d.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&x), names(&y), "the same datasets");
    for skip in wall_clock {
        assert!(
            x.iter().any(|(n, _)| n == skip),
            "{skip}: no such dataset to leave out"
        );
    }
    let mut compared = 0;
    for ((name, da), (_, db)) in x.iter().zip(&y) {
        if wall_clock.contains(&name.as_str()) {
            assert_eq!(da.shape, db.shape, "{name}: the same shape");
            continue;
        }
        assert_eq!(da.shape, db.shape, "{name}: the same shape");
        if let Some(i) = da.values.iter().zip(&db.values).position(|(p, q)| p != q) {
            panic!(
                "{name} differs at value {i}: {:#x} in {} against {:#x} in {}",
                da.values[i],
                a.display(),
                db.values[i],
                b.display()
            );
        }
        compared += 1;
    }
    compared
}
