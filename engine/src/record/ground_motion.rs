//! The ground motion a run applied, as the recording keeps it: which record
//! files on which axis, in what units and layout they were read, the scale
//! applied and the resulting peak ground accelerations. Stored as attributes of
//! the group `/ground_motion` (absent for a run without ground motion), so that
//! a recording says what shook it without re-reading the scene's records.

use hdf5::types::VarLenUnicode;

/// Group holding the attributes.
pub const GROUP: &str = "ground_motion";

/// One component: a record file on an axis.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AppliedComponent {
    /// The record file, as resolved from the scene.
    pub file: String,
    /// Unit its values were read in: "g", "m/s2" or "cm/s2".
    pub unit: String,
    /// Layout it was read in, e.g. "PEER AT2 (NGA-West2 header)".
    pub format: String,
    /// Time step of the record \[s\], before any time scale.
    pub dt: f64,
    /// Peak absolute acceleration of the record as read, before scaling \[g\].
    pub record_pga_g: f64,
}

/// The applied ground motion of a run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AppliedGroundMotion {
    /// Components on x, y, z.
    pub components: [Option<AppliedComponent>; 3],
    /// Factor applied to the records: one value for a single play, one per level
    /// for a shaking-table protocol.
    pub scales: Vec<f64>,
    /// Peak absolute ground acceleration applied per axis \[g\] (0 without a
    /// component); for a protocol, that of its strongest level.
    pub pga_g: [f64; 3],
    /// Factor on the record's time axis.
    pub time_scale: f64,
    /// Scene time at which the record starts \[s\].
    pub start: f64,
}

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
    Ok(())
}

/// Reads the group back; `None` when the recording has none (no ground motion,
/// or a recording made before it was stored) or it cannot be read.
pub fn read(file: &hdf5::File) -> Option<AppliedGroundMotion> {
    let g = file.group(GROUP).ok()?;
    let floats = |name: &str| g.attr(name).ok()?.read_raw::<f64>().ok();
    let strings = |name: &str| -> Option<Vec<String>> {
        let v = g.attr(name).ok()?.read_raw::<VarLenUnicode>().ok()?;
        Some(v.iter().map(|s| s.as_str().to_owned()).collect())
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
    })
}
