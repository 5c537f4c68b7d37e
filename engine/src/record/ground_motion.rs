//! The ground motion a run applied, as the recording keeps it: which record
//! files on which axis, in what units and layout they were read, the scale
//! applied and the resulting peak ground accelerations. Stored as attributes of
//! the group `/ground_motion` (absent for a run without ground motion), so that
//! a recording says what shook it without re-reading the scene's records.

use hdf5::types::VarLenUnicode;

/// Group holding the attributes.
pub const GROUP: &str = "ground_motion";

pub use types::ground_motion::{AppliedComponent, AppliedGroundMotion, AppliedSamples};

fn text(s: &str) -> VarLenUnicode {
    s.replace('\0', "").parse().unwrap_or_default()
}

/// Writes the group; nothing for a run without ground motion.
pub fn write(file: &hdf5::File, applied: Option<&AppliedGroundMotion>) -> hdf5::Result<()> {
    let Some(a) = applied else {
        return Ok(());
    };
    let g = file.create_group(GROUP)?;
    let strings = |pick: fn(&AppliedComponent) -> &str| -> Vec<VarLenUnicode> {
        a.components
            .iter()
            .map(|c| text(c.as_ref().map_or("", pick)))
            .collect()
    };
    g.new_attr_builder()
        .with_data(&strings(|c| &c.file)[..])
        .create("records")?;
    g.new_attr_builder()
        .with_data(&strings(|c| &c.unit)[..])
        .create("units")?;
    g.new_attr_builder()
        .with_data(&strings(|c| &c.format)[..])
        .create("formats")?;
    let per_axis = |pick: fn(&AppliedComponent) -> f64| -> Vec<f64> {
        a.components
            .iter()
            .map(|c| c.as_ref().map_or(0.0, pick))
            .collect()
    };
    g.new_attr_builder()
        .with_data(&per_axis(|c| c.dt)[..])
        .create("record_dt")?;
    g.new_attr_builder()
        .with_data(&per_axis(|c| c.record_pga_g)[..])
        .create("record_pga_g")?;
    g.new_attr_builder()
        .with_data(&a.scales[..])
        .create("scale")?;
    g.new_attr_builder()
        .with_data(&a.pga_g[..])
        .create("pga_g")?;
    g.new_attr::<f64>()
        .create("time_scale")?
        .write_scalar(&a.time_scale)?;
    g.new_attr::<f64>()
        .create("start_time")?
        .write_scalar(&a.start)?;
    g.new_attr::<VarLenUnicode>()
        .create("baseline")?
        .write_scalar(&text(&a.baseline))?;
    g.new_attr::<f64>()
        .create("record_from")?
        .write_scalar(&a.record_from)?;
    if let Some(m) = &a.samples {
        write_samples(&g, m)?;
    }
    Ok(())
}

/// The sampled motion: `dt` attribute and `acceleration`, `velocity`,
/// `displacement` datasets of shape (samples, 3).
fn write_samples(g: &hdf5::Group, m: &AppliedSamples) -> hdf5::Result<()> {
    g.new_attr::<f64>()
        .create("sample_dt")?
        .write_scalar(&m.dt)?;
    for (name, v) in [
        ("acceleration", &m.acceleration),
        ("velocity", &m.velocity),
        ("displacement", &m.displacement),
    ] {
        let flat: Vec<f64> = v.iter().flatten().copied().collect();
        let arr = ndarray::Array2::from_shape_vec((v.len(), 3), flat)
            .map_err(|e| hdf5::Error::from(e.to_string()))?;
        g.new_dataset_builder().with_data(&arr).create(name)?;
    }
    Ok(())
}

/// The sampled motion back; `None` for a recording without it.
fn read_samples(g: &hdf5::Group) -> Option<AppliedSamples> {
    let dt = g.attr("sample_dt").ok()?.read_scalar::<f64>().ok()?;
    let rows = |name: &str| -> Option<Vec<[f64; 3]>> {
        let a = g.dataset(name).ok()?.read_2d::<f64>().ok()?;
        (a.ncols() == 3).then(|| a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
    };
    Some(AppliedSamples {
        dt,
        acceleration: rows("acceleration")?,
        velocity: rows("velocity")?,
        displacement: rows("displacement")?,
    })
}

/// Reads the group back; `None` when the recording has none (no ground motion,
/// or a recording made before it was stored) or it cannot be read.
pub fn read(file: &hdf5::File) -> Option<AppliedGroundMotion> {
    let g = file.group(GROUP).ok()?;
    let floats = |name: &str| g.attr(name).ok()?.read_raw::<f64>().ok();
    let strings = |name: &str| -> Option<Vec<String>> {
        let v = g.attr(name).ok()?.read_raw::<VarLenUnicode>().ok()?;
        Some(
            v.iter()
                .map(|s| super::layout::text(s.as_bytes()))
                .collect(),
        )
    };
    let (records, units, formats) = (strings("records")?, strings("units")?, strings("formats")?);
    let (dt, peak, pga) = (
        floats("record_dt")?,
        floats("record_pga_g")?,
        floats("pga_g")?,
    );
    if [
        records.len(),
        units.len(),
        formats.len(),
        dt.len(),
        peak.len(),
        pga.len(),
    ]
    .iter()
    .any(|&n| n != 3)
    {
        return None;
    }
    let mut components: [Option<AppliedComponent>; 3] = Default::default();
    for (k, c) in components.iter_mut().enumerate() {
        if !records[k].is_empty() {
            *c = Some(AppliedComponent {
                file: records[k].clone(),
                unit: units[k].clone(),
                format: formats[k].clone(),
                dt: dt[k],
                record_pga_g: peak[k],
            });
        }
    }
    let scalar = |name: &str| g.attr(name).ok()?.read_scalar::<f64>().ok();
    Some(AppliedGroundMotion {
        components,
        scales: floats("scale")?,
        pga_g: [pga[0], pga[1], pga[2]],
        time_scale: scalar("time_scale")?,
        start: scalar("start_time")?,
        // Recordings made before the corrections were stored lack these.
        baseline: g
            .attr("baseline")
            .ok()
            .and_then(|a| a.read_scalar::<VarLenUnicode>().ok())
            .map_or_else(
                || "end-at-rest".to_string(),
                |s| super::layout::text(s.as_bytes()),
            ),
        record_from: scalar("record_from").unwrap_or(0.0),
        samples: read_samples(&g),
    })
}
