//! `rubble export FILE.h5 --paraview DIR`: the recording as a ParaView time
//! series, a `.pvd` collection of one `.vtu` unstructured grid per frame.
//!
//! Why this format (docs/paraview.md): ParaView 5.11, the one Debian 12 ships,
//! reads `.pvd` collections of XML `.vtu` files directly and shows their
//! `timestep` attributes as its time steps. Time-dependent VTKHDF (a `Steps`
//! group) only came with VTK 9.3 / ParaView 5.12, and an XDMF wrapper over the
//! recording would still need per-frame vertex data that the recording does
//! not hold (it stores block centres and orientations, not corners).
//!
//! Every block is one hexahedron (VTK cell type 12) with its eight corners at
//! its pose in that frame, so the cell count is the block count in every frame
//! and cell `i` is block `i` of the recording. The `.vtu` files are written by
//! `vtkio`; the collection file is XML written with `quick-xml`.

use std::path::{Path, PathBuf};

use super::outputs;
use anyhow::Context;
use engine::record::{Frame, ModelRecord, Overwrite, Recording};
use glam::{DQuat, DVec3};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};

/// Names of the cell arrays, in the order they are written (docs/paraview.md).
pub const CELL_ARRAYS: [&str; 6] = [
    "damage_index",
    "state",
    "member_kind",
    "storey",
    "speed",
    "block",
];

/// Corners of the unit cube in VTK's hexahedron order: the base (0, 1, 2, 3)
/// counter-clockwise seen from the top face (4, 5, 6, 7), which lies above it.
const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// The eight corners of a block with half-extents `half` at centre `centre`
/// and orientation `q` (unit quaternion `x, y, z, w`), in VTK's order.
pub fn corners(half: [f64; 3], centre: [f64; 3], q: [f64; 4]) -> [[f64; 3]; 8] {
    let rotation = DQuat::from_array(q).normalize();
    let (h, c) = (DVec3::from_array(half), DVec3::from_array(centre));
    CORNERS.map(|s| (c + rotation * (DVec3::from_array(s) * h)).to_array())
}

/// A recording's time series in a folder: `DIR/<stem>.pvd` and
/// `DIR/<stem>_NNNNN.vtu`, one per frame.
pub struct Series {
    dir: PathBuf,
    stem: String,
    frames: usize,
}

impl Series {
    pub fn of(rec: &Recording, dir: &Path) -> Series {
        Series {
            dir: dir.to_path_buf(),
            stem: rec
                .path()
                .file_stem()
                .map_or("recording".into(), |s| s.to_string_lossy().into_owned()),
            frames: rec.frame_count(),
        }
    }

    fn grid_name(&self, index: usize) -> String {
        format!("{}_{index:05}.vtu", self.stem)
    }

    fn collection_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.stem))
    }

    /// Every file the export writes, the collection last.
    pub fn files(&self) -> Vec<PathBuf> {
        (0..self.frames)
            .map(|k| self.dir.join(self.grid_name(k)))
            .chain([self.collection_path()])
            .collect()
    }

    /// Writes the grids and then the collection, each under a temporary name
    /// moved into place when complete (so a stopped export never leaves a
    /// collection naming grids it did not write); returns the collection's
    /// path and the number of frames.
    pub fn export(
        &self,
        rec: &Recording,
        overwrite: Overwrite,
    ) -> anyhow::Result<(PathBuf, usize)> {
        let dir = &self.dir;
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let model = &rec.header().model;
        let mut steps = Vec::with_capacity(self.frames);
        for index in 0..self.frames {
            let frame = rec.frame(index)?;
            let name = self.grid_name(index);
            outputs::write_atomically(&dir.join(&name), overwrite, |partial| {
                Ok(grid(model, &frame).export(partial)?)
            })?;
            steps.push((frame.time, name));
        }
        let pvd = self.collection_path();
        outputs::write_atomically(&pvd, overwrite, |partial| {
            let mut out = std::io::BufWriter::new(std::fs::File::create(partial)?);
            collection(&mut out, &steps)?;
            Ok(std::io::Write::flush(&mut out)?)
        })?;
        Ok((pvd, steps.len()))
    }
}

/// One frame as an unstructured grid of hexahedra with the cell arrays.
fn grid(model: &ModelRecord, frame: &Frame) -> Vtk {
    let n = model.blocks.len();
    let mut points = Vec::with_capacity(n * 24);
    for (i, b) in model.blocks.iter().enumerate() {
        let centre = frame.positions.get(i).copied().unwrap_or_default();
        let q = frame
            .orientations
            .get(i)
            .copied()
            .unwrap_or([0.0, 0.0, 0.0, 1.0]);
        points.extend(corners(b.half_extents, centre, q).into_iter().flatten());
    }
    let damage = viewer::damage::block_index(model, frame);
    let state: Vec<u8> = (0..n)
        .map(|i| frame.block_state.get(i).copied().unwrap_or(0))
        .collect();
    let kind: Vec<u8> = model.blocks.iter().map(|b| b.kind as u8).collect();
    let storey: Vec<u32> = model.blocks.iter().map(|b| b.storey).collect();
    let speed: Vec<f64> = (0..n)
        .map(|i| {
            frame
                .velocities
                .get(i)
                .map_or(0.0, |v| DVec3::from_array(*v).length())
        })
        .collect();
    let block: Vec<u32> = (0..n as u32).collect();
    let [d, s, k, st, sp, bl] = CELL_ARRAYS;
    let cell = vec![
        scalars(d, damage),
        scalars(s, state),
        scalars(k, kind),
        scalars(st, storey),
        scalars(sp, speed),
        scalars(bl, block),
    ];
    let n32 = n as u32;
    let piece = UnstructuredGridPiece {
        points: points.into(),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n32 * 8).map(u64::from).collect(),
                offsets: (1..=n32).map(|c| u64::from(c) * 8).collect(),
            },
            types: vec![CellType::Hexahedron; n],
        },
        data: Attributes {
            point: Vec::new(),
            cell,
        },
    };
    Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    }
}

fn scalars(name: &str, data: impl Into<vtkio::IOBuffer>) -> Attribute {
    Attribute::DataArray(DataArray::scalars(name, 1).with_data(data))
}

/// The `.pvd` collection: one `DataSet` per frame with its time [s].
fn collection(out: impl std::io::Write, steps: &[(f64, String)]) -> anyhow::Result<()> {
    let mut w = Writer::new_with_indent(out, b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", None, None)))?;
    let mut root = BytesStart::new("VTKFile");
    root.push_attribute(("type", "Collection"));
    root.push_attribute(("version", "0.1"));
    root.push_attribute(("byte_order", "LittleEndian"));
    w.write_event(Event::Start(root))?;
    w.write_event(Event::Start(BytesStart::new("Collection")))?;
    for (time, file) in steps {
        let mut set = BytesStart::new("DataSet");
        // Shortest text that reads back as the same f64: ParaView's time is the recording's.
        set.push_attribute(("timestep", format!("{time:?}").as_str()));
        set.push_attribute(("part", "0"));
        set.push_attribute(("file", file.as_str()));
        w.write_event(Event::Empty(set))?;
    }
    w.write_event(Event::End(BytesEnd::new("Collection")))?;
    w.write_event(Event::End(BytesEnd::new("VTKFile")))?;
    let mut out = w.into_inner();
    out.write_all(b"\n")?;
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_of_a_turned_block_follow_its_orientation() {
        // A quarter turn about z: local x goes to world y.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let c = corners([2.0, 1.0, 0.5], [10.0, 20.0, 30.0], [0.0, 0.0, s, s]);
        let near = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        // Local (-2, -1, -0.5) -> world (+1, -2, -0.5) from the centre.
        assert!(near(c[0], [11.0, 18.0, 29.5]), "{:?}", c[0]);
        // Local (2, 1, 0.5) -> world (-1, 2, 0.5).
        assert!(near(c[6], [9.0, 22.0, 30.5]), "{:?}", c[6]);
    }

    #[test]
    fn collection_lists_every_step_with_its_time() {
        let mut out = Vec::new();
        let steps = [(-0.5, "a_00000.vtu".into()), (0.1, "a_00001.vtu".into())];
        collection(&mut out, &steps).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains(r#"<VTKFile type="Collection""#), "{text}");
        assert!(
            text.contains(r#"<DataSet timestep="-0.5" part="0" file="a_00000.vtu"/>"#),
            "{text}"
        );
        assert!(text.contains(r#"timestep="0.1""#), "{text}");
    }
}
