//! Response histories: one row per output frame of the floor displacements and
//! interstorey drifts relative to the ground, the base reactions, the roof
//! acceleration and the applied ground motion (group `response/` of a
//! recording, docs/recording-format.md).

use hdf5::{Dataset, File, Group};
use ndarray::IxDyn;

pub use types::response::{ResponseHistory, ResponseSample};

/// Names of the response datasets.
pub const GROUP: &str = "response";
pub const STOREY_HEIGHT: &str = "response/storey_height";
pub const FLOOR_DISPLACEMENT: &str = "response/floor_displacement";
pub const DRIFT_RATIO: &str = "response/drift_ratio";
pub const BASE_REACTION: &str = "response/base_reaction";
pub const ROOF_ACCELERATION: &str = "response/roof_acceleration";
pub const GROUND_ACCELERATION: &str = "response/ground_acceleration";
pub const GROUND_VELOCITY: &str = "response/ground_velocity";
pub const GROUND_DISPLACEMENT: &str = "response/ground_displacement";
/// Columns of `response/base_reaction`.
pub const BASE_REACTION_COLUMNS: [&str; 3] = ["base_shear_x", "base_shear_y", "vertical_reaction"];

/// Handles of the growing response datasets.
pub struct ResponseDatasets {
    floor_displacement: Dataset,
    drift_ratio: Dataset,
    base_reaction: Dataset,
    roof_acceleration: Dataset,
    ground: [Dataset; 3],
}

/// Creates the group with `storey_heights` \[m\] and the empty growing datasets.
pub fn create(file: &File, storey_heights: &[f64]) -> hdf5::Result<ResponseDatasets> {
    use super::layout::{ATTR_COLUMNS, growing_plain, write_names_attr, write_units};
    let g: Group = file.create_group(GROUP)?;
    let heights = g
        .new_dataset_builder()
        .with_data(storey_heights)
        .create("storey_height")?;
    write_units(&heights, "m")?;
    let s = storey_heights.len();
    let floor_displacement = growing_plain::<f64>(&g, "floor_displacement", &[s, 2])?;
    write_units(&floor_displacement, "m")?;
    let drift_ratio = growing_plain::<f64>(&g, "drift_ratio", &[s, 2])?;
    write_units(&drift_ratio, "1")?;
    let base_reaction = growing_plain::<f64>(&g, "base_reaction", &[3])?;
    write_units(&base_reaction, "N")?;
    write_names_attr(&base_reaction, ATTR_COLUMNS, &BASE_REACTION_COLUMNS)?;
    let roof_acceleration = growing_plain::<f64>(&g, "roof_acceleration", &[3])?;
    write_units(&roof_acceleration, "m/s^2")?;
    let mut ground = Vec::new();
    for (name, units) in [
        ("ground_acceleration", "m/s^2"),
        ("ground_velocity", "m/s"),
        ("ground_displacement", "m"),
    ] {
        let ds = growing_plain::<f64>(&g, name, &[3])?;
        write_units(&ds, units)?;
        ground.push(ds);
    }
    let ground: [Dataset; 3] = ground
        .try_into()
        .map_err(|_| hdf5::Error::from("three ground datasets"))?;
    Ok(ResponseDatasets {
        floor_displacement,
        drift_ratio,
        base_reaction,
        roof_acceleration,
        ground,
    })
}

impl ResponseDatasets {
    /// Every growing dataset with its name (for copying a recording).
    pub(super) fn named(&self) -> [(&'static str, &Dataset); 7] {
        [
            (FLOOR_DISPLACEMENT, &self.floor_displacement),
            (DRIFT_RATIO, &self.drift_ratio),
            (BASE_REACTION, &self.base_reaction),
            (ROOF_ACCELERATION, &self.roof_acceleration),
            (GROUND_ACCELERATION, &self.ground[0]),
            (GROUND_VELOCITY, &self.ground[1]),
            (GROUND_DISPLACEMENT, &self.ground[2]),
        ]
    }

    /// Writes `r` as row `at` (the frame it belongs to).
    pub fn append(&self, at: usize, r: &ResponseSample) -> hdf5::Result<()> {
        use super::writer::put_rows;
        let s = r.floor_displacement.len();
        put_rows(
            &self.floor_displacement,
            at,
            &[1, s, 2],
            r.floor_displacement.as_flattened(),
        )?;
        put_rows(
            &self.drift_ratio,
            at,
            &[1, s, 2],
            r.drift_ratio.as_flattened(),
        )?;
        let reaction = [r.base_shear[0], r.base_shear[1], r.vertical_reaction];
        put_rows(&self.base_reaction, at, &[1, 3], &reaction)?;
        put_rows(&self.roof_acceleration, at, &[1, 3], &r.roof_acceleration)?;
        for (ds, v) in self.ground.iter().zip([
            &r.ground_acceleration,
            &r.ground_velocity,
            &r.ground_displacement,
        ]) {
            put_rows(ds, at, &[1, 3], v)?;
        }
        Ok(())
    }
}

/// Reads the histories of the first `times.len()` frames; `None` for a
/// recording written before they existed.
pub fn read(file: &File, times: &[f64]) -> hdf5::Result<Option<ResponseHistory>> {
    if file.group(GROUP).is_err() {
        return Ok(None);
    }
    let storey_height: Vec<f64> = file.dataset(STOREY_HEIGHT)?.read_raw()?;
    let s = storey_height.len();
    let open = |name: &str| file.dataset(name);
    let sets = [
        open(FLOOR_DISPLACEMENT)?,
        open(DRIFT_RATIO)?,
        open(BASE_REACTION)?,
        open(ROOF_ACCELERATION)?,
        open(GROUND_ACCELERATION)?,
        open(GROUND_VELOCITY)?,
        open(GROUND_DISPLACEMENT)?,
    ];
    // Rows may run ahead of the committed frame count, never behind it.
    let n = sets.iter().fold(times.len(), |n, d| n.min(d.shape()[0]));
    let rows = |ds: &Dataset| -> hdf5::Result<Vec<f64>> {
        let read = match ds.ndim() {
            2 => ds.read_slice::<f64, _, IxDyn>((0..n, ..)),
            _ => ds.read_slice::<f64, _, IxDyn>((0..n, .., ..)),
        };
        Ok(read?.into_raw_vec_and_offset().0)
    };
    let floor = rows(&sets[0])?;
    let drift = rows(&sets[1])?;
    let reaction = rows(&sets[2])?;
    let roof = rows(&sets[3])?;
    let ga = rows(&sets[4])?;
    let gv = rows(&sets[5])?;
    let gd = rows(&sets[6])?;
    let pairs = |flat: &[f64], i: usize| -> Vec<[f64; 2]> {
        flat[i * s * 2..(i + 1) * s * 2]
            .chunks_exact(2)
            .map(|c| [c[0], c[1]])
            .collect()
    };
    let triple = |flat: &[f64], i: usize| [flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]];
    let samples = (0..n)
        .map(|i| ResponseSample {
            time: times[i],
            floor_displacement: pairs(&floor, i),
            drift_ratio: pairs(&drift, i),
            base_shear: [reaction[3 * i], reaction[3 * i + 1]],
            vertical_reaction: reaction[3 * i + 2],
            roof_acceleration: triple(&roof, i),
            ground_acceleration: triple(&ga, i),
            ground_velocity: triple(&gv, i),
            ground_displacement: triple(&gd, i),
        })
        .collect();
    Ok(Some(ResponseHistory {
        storey_height,
        samples,
    }))
}
