//! The discrete model: blocks, interfaces and the springs on them.

pub mod blocks;
pub mod build;
pub mod cuboids;
pub mod frame;
pub mod interfaces;
pub mod lattice;
pub mod size;

pub use blocks::{BlockInfo, BlockSet, angular_velocity};
pub use interfaces::{InterfaceSet, SpringSet};

use crate::record::{BlockRecord, InterfaceRecord, MemberRecord, ModelRecord, SpringRecord};
use crate::scene::{MemberEnd, Scene, SceneError, Selection};

/// Interfaces touching each block, compressed rows: block `b`'s entries are
/// `entries[offsets[b]..offsets[b + 1]]`, each `(interface, block is side A)`.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Adjacency {
    pub offsets: Vec<u32>,
    pub entries: Vec<(u32, bool)>,
}

impl Adjacency {
    pub fn of(&self, block: usize) -> &[(u32, bool)] {
        &self.entries[self.offsets[block] as usize..self.offsets[block + 1] as usize]
    }
}

/// A generated model, ready to simulate.
#[derive(Clone, Debug, Default)]
pub struct Model {
    pub blocks: BlockSet,
    pub interfaces: InterfaceSet,
    pub springs: SpringSet,
    pub members: Vec<MemberRecord>,
    pub adjacency: Adjacency,
}

impl Model {
    /// Generates the model of a scene's frame, then its loose cuboids.
    pub fn from_scene(scene: &Scene) -> Model {
        let mut model = if scene.frame.storeys.is_empty() {
            Model::default()
        } else {
            frame::generate(scene)
        };
        if !scene.cuboids.is_empty() {
            cuboids::append(&mut model, &scene.cuboids);
            model.build_adjacency();
        }
        model
    }

    pub(crate) fn build_adjacency(&mut self) {
        let n = self.blocks.len();
        let mut lists: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
        for i in 0..self.interfaces.len() {
            lists[self.interfaces.block_a[i] as usize].push((i as u32, true));
            lists[self.interfaces.block_b[i] as usize].push((i as u32, false));
        }
        let mut adj = Adjacency {
            offsets: Vec::with_capacity(n + 1),
            entries: Vec::new(),
        };
        adj.offsets.push(0);
        for l in lists {
            adj.entries.extend(l);
            adj.offsets.push(adj.entries.len() as u32);
        }
        self.adjacency = adj;
    }

    /// Number of springs in use (not counting padding slots).
    pub fn spring_count(&self) -> usize {
        self.interfaces
            .spring_count
            .iter()
            .map(|&c| c as usize)
            .sum()
    }

    /// Slot index in the spring arrays of spring `k` of interface `i`.
    pub fn slot(&self, interface: usize, k: usize) -> usize {
        interface * self.springs.stride + k
    }

    /// Blocks matched by a selection ([`select`]).
    pub fn select(&self, sel: &Selection) -> Result<Vec<usize>, SceneError> {
        select(&self.blocks, sel)
    }

    /// Static description for recordings and the viewer.
    pub fn record(&self) -> ModelRecord {
        let b = &self.blocks;
        let blocks = (0..b.len())
            .map(|i| BlockRecord {
                half_extents: b.half_extents[i].into(),
                mass: b.mass[i],
                kind: b.info[i].kind,
                member: b.info[i].member,
                storey: b.info[i].storey,
                grid: b.info[i].grid,
                kinematic: b.kinematic[i],
            })
            .collect();
        let ifs = &self.interfaces;
        let interfaces = (0..ifs.len())
            .map(|i| InterfaceRecord {
                block_a: ifs.block_a[i],
                block_b: ifs.block_b[i],
                spring_start: ifs.first_spring[i],
                spring_count: ifs.spring_count[i],
            })
            .collect();
        let mut springs = Vec::with_capacity(self.spring_count());
        for i in 0..ifs.len() {
            for k in 0..ifs.spring_count[i] as usize {
                let s = self.slot(i, k);
                springs.push(SpringRecord {
                    interface: i as u32,
                    kind: self.springs.kind[s],
                    local: self.springs.local[s],
                    area: self.springs.area[s],
                });
            }
        }
        ModelRecord {
            blocks,
            interfaces,
            springs,
            members: self.members.clone(),
            initial_positions: b.position.iter().map(|p| (*p).into()).collect(),
        }
    }
}

/// Blocks matched by a selection; an empty match is an error naming the
/// selection's place in the scene file.
pub fn select(b: &BlockSet, sel: &Selection) -> Result<Vec<usize>, SceneError> {
    let mut out: Vec<usize> = (0..b.len())
        .filter(|&i| {
            let info = &b.info[i];
            sel.kind.is_none_or(|k| k == info.kind)
                && sel
                    .storeys
                    .as_ref()
                    .is_none_or(|s| s.contains(&info.storey))
                && sel.grid.is_none_or(|g| g == info.grid)
                && sel.line_x.is_none_or(|x| x == info.grid[0])
                && sel.line_y.is_none_or(|y| y == info.grid[1])
                && sel
                    .blocks
                    .as_ref()
                    .is_none_or(|ids| ids.contains(&(i as u32)))
        })
        .collect();
    if let Some(end) = sel.end {
        // Blocks of a member are numbered from its start (bottom) to its end.
        let mut keep = Vec::new();
        for &i in &out {
            let m = b.info[i].member;
            let same: Vec<usize> = out
                .iter()
                .copied()
                .filter(|&j| b.info[j].member == m)
                .collect();
            let pick = match end {
                MemberEnd::Bottom => same.iter().min(),
                MemberEnd::Top => same.iter().max(),
            };
            if pick == Some(&i) {
                keep.push(i);
            }
        }
        out = keep;
    }
    if let Some(ids) = &sel.blocks
        && let Some(bad) = ids.iter().find(|&&id| id as usize >= b.len())
    {
        return Err(sel.origin.error(format!(
            "block {bad} does not exist (the model has {})",
            b.len()
        )));
    }
    if out.is_empty() {
        return Err(sel
            .origin
            .error("the selection matches no block of the model"));
    }
    Ok(out)
}
