//! Which blocks are shown: hidden member kinds, the storeys shown, and a section
//! plane that hides every block whose centre lies beyond it (to look inside a
//! collapsed frame). One filter serves the window (drawing and picking) and
//! `rubble render`, so a picture shows what the window shows.

use std::collections::BTreeSet;

use types::{BlockRecord, BlockState, MemberKind, ModelRecord};

use crate::store::Snapshot;

/// A plane normal to a world axis; blocks whose centre lies on its far side are hidden.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionPlane {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Where the plane cuts the axis \[m\].
    pub position: f64,
    /// Hide the blocks below the plane instead of those above it.
    pub flipped: bool,
}

pub const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

impl SectionPlane {
    /// Whether a block centred at `centre` stays in view (a centre on the plane does).
    pub fn keeps(&self, centre: [f64; 3]) -> bool {
        let c = centre[self.axis];
        if self.flipped {
            c >= self.position
        } else {
            c <= self.position
        }
    }
}

impl std::fmt::Display for SectionPlane {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let sign = if self.flipped { "-" } else { "" };
        write!(f, "{sign}{}={}", AXIS_NAMES[self.axis], self.position)
    }
}

impl std::str::FromStr for SectionPlane {
    type Err = String;

    /// `x=3.5` hides the blocks beyond x = 3.5 m (centre x > 3.5); `-x=3.5` hides
    /// those before it (x < 3.5); `+x=3.5` is `x=3.5`. Axes x, y, z.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| {
            format!("section {s:?}: {why} (expected AXIS=POSITION such as x=3.5 or -y=2)")
        };
        let (axis, position) = s
            .split_once('=')
            .ok_or_else(|| bad("no '=' between axis and position"))?;
        let axis = axis.trim();
        let (flipped, name) = match axis.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, axis.strip_prefix('+').unwrap_or(axis)),
        };
        let axis = AXIS_NAMES
            .iter()
            .position(|a| a.eq_ignore_ascii_case(name))
            .ok_or_else(|| bad(&format!("axis {name:?} is not x, y or z")))?;
        let position: f64 = position
            .trim()
            .parse()
            .map_err(|_| bad(&format!("position {:?} is not a number", position.trim())))?;
        if !position.is_finite() {
            return Err(bad("the position must be finite"));
        }
        Ok(SectionPlane {
            axis,
            position,
            flipped,
        })
    }
}

/// Parses a member kind by name (`column`, `beam`, `joint`, `slab`, `foundation`).
pub fn parse_kind(s: &str) -> Result<MemberKind, String> {
    MemberKind::ALL
        .into_iter()
        .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
        .ok_or_else(|| {
            let names: Vec<&str> = MemberKind::ALL.iter().map(|k| k.name()).collect();
            format!("member kind {s:?}: expected one of {}", names.join(", "))
        })
}

/// Parses a list of storeys: `1,2,5` or ranges `2-4`, mixed (`0,2-3`).
pub fn parse_storeys(s: &str) -> Result<BTreeSet<u32>, String> {
    let mut storeys = BTreeSet::new();
    for part in s.split(',') {
        let part = part.trim();
        let number = |t: &str| {
            t.trim().parse::<u32>().map_err(|_| {
                format!("storeys {s:?}: {t:?} is not a storey number (expected e.g. 1,3 or 2-4)")
            })
        };
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if a > b {
                    return Err(format!(
                        "storeys {s:?}: the range {part:?} runs backwards (write {b}-{a})"
                    ));
                }
                storeys.extend(a..=b);
            }
            None => {
                storeys.insert(number(part)?);
            }
        }
    }
    Ok(storeys)
}

/// What is hidden. The default shows everything.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BlockFilter {
    /// Member kinds not drawn, indexed by `MemberKind as usize`.
    pub hidden_kinds: [bool; MemberKind::ALL.len()],
    /// The storeys drawn; `None` draws all.
    pub storeys: Option<BTreeSet<u32>>,
    pub section: Option<SectionPlane>,
}

impl BlockFilter {
    /// Whether anything is hidden at all.
    pub fn is_active(&self) -> bool {
        self.hidden_kinds.iter().any(|&h| h) || self.storeys.is_some() || self.section.is_some()
    }

    pub fn hides_kind(&self, kind: MemberKind) -> bool {
        self.hidden_kinds[kind as usize]
    }

    pub fn set_kind_shown(&mut self, kind: MemberKind, shown: bool) {
        self.hidden_kinds[kind as usize] = !shown;
    }

    pub fn shows_storey(&self, storey: u32) -> bool {
        self.storeys.as_ref().is_none_or(|s| s.contains(&storey))
    }

    /// Shows or hides one storey of a model whose storeys are `all`.
    pub fn set_storey_shown(&mut self, storey: u32, shown: bool, all: &BTreeSet<u32>) {
        let mut set = self.storeys.take().unwrap_or_else(|| all.clone());
        if shown {
            set.insert(storey);
        } else {
            set.remove(&storey);
        }
        // Every storey shown is no storey filter (new storeys need no re-ticking).
        self.storeys = (!all.is_subset(&set)).then_some(set);
    }

    /// Whether `block` centred at `centre` is drawn.
    pub fn shows(&self, block: &BlockRecord, centre: [f64; 3]) -> bool {
        !self.hides_kind(block.kind)
            && self.shows_storey(block.storey)
            && self.section.is_none_or(|s| s.keeps(centre))
    }

    /// What the filter hides, for a caption: `None` when it hides nothing.
    pub fn describe(&self) -> Option<String> {
        let mut parts = Vec::new();
        if let Some(s) = &self.section {
            let axis = AXIS_NAMES[s.axis];
            let side = if s.flipped { "<" } else { ">" };
            parts.push(format!(
                "section at {axis} = {} m ({axis} {side} {} hidden)",
                s.position, s.position
            ));
        }
        let hidden: Vec<&str> = MemberKind::ALL
            .into_iter()
            .filter(|k| self.hides_kind(*k))
            .map(|k| k.name())
            .collect();
        if !hidden.is_empty() {
            parts.push(format!("hidden: {}", hidden.join(", ")));
        }
        if let Some(storeys) = &self.storeys {
            let list: Vec<String> = storeys.iter().map(|s| s.to_string()).collect();
            parts.push(if list.is_empty() {
                "no storey shown".to_owned()
            } else {
                format!("storeys {}", list.join(", "))
            });
        }
        (!parts.is_empty()).then(|| parts.join(" · "))
    }

    /// Checks the filter against `model`: the storeys named must exist in it.
    pub fn check(&self, model: &ModelRecord) -> Result<(), String> {
        let present = storeys_of(model);
        if let Some(shown) = &self.storeys
            && let Some(missing) = shown.iter().find(|s| !present.contains(s))
        {
            let list: Vec<String> = present.iter().map(|s| s.to_string()).collect();
            return Err(format!(
                "storey {missing} is not in the model (its storeys: {})",
                list.join(", ")
            ));
        }
        Ok(())
    }
}

/// The storeys the model's blocks carry (0 = foundations).
pub fn storeys_of(model: &ModelRecord) -> BTreeSet<u32> {
    model.blocks.iter().map(|b| b.storey).collect()
}

/// The member kinds present in the model, in [`MemberKind::ALL`] order.
pub fn kinds_of(model: &ModelRecord) -> Vec<MemberKind> {
    MemberKind::ALL
        .into_iter()
        .filter(|k| model.blocks.iter().any(|b| b.kind == *k))
        .collect()
}

/// Indices of the blocks drawn at `snapshot`: not removed by a blast, with a
/// finite pose, and passing `filter`. Drawing and picking both use it.
pub fn visible_blocks<'a>(
    model: &'a ModelRecord,
    snapshot: &'a Snapshot,
    filter: &'a BlockFilter,
) -> impl Iterator<Item = usize> + 'a {
    model.blocks.iter().enumerate().filter_map(move |(i, b)| {
        if snapshot.frame.block_state.get(i) == Some(&(BlockState::Removed as u8)) {
            return None;
        }
        let p = *snapshot.positions.get(i)?;
        snapshot.orientations.get(i)?;
        (p.iter().all(|v| v.is_finite()) && filter.shows(b, p)).then_some(i)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(kind: MemberKind, storey: u32) -> BlockRecord {
        BlockRecord {
            half_extents: [0.5; 3],
            mass: 1.0,
            kind,
            member: 0,
            storey,
            grid: [0, 0],
            kinematic: false,
        }
    }

    #[test]
    fn sections_parse_with_their_side() {
        let s: SectionPlane = "x=3.5".parse().unwrap();
        assert_eq!((s.axis, s.position, s.flipped), (0, 3.5, false));
        let s: SectionPlane = "-y = -2".parse().unwrap();
        assert_eq!((s.axis, s.position, s.flipped), (1, -2.0, true));
        assert_eq!("+Z=1".parse::<SectionPlane>().unwrap().axis, 2);
        assert_eq!(
            "-y=-2".parse::<SectionPlane>().unwrap().to_string(),
            "-y=-2"
        );
        for bad in ["x", "w=1", "x=abc", "x=inf", "=2"] {
            let e = bad.parse::<SectionPlane>().unwrap_err();
            assert!(e.contains(&format!("{bad:?}")), "{e}");
        }
    }

    #[test]
    fn a_section_keeps_one_side_and_the_plane_itself() {
        let s = SectionPlane {
            axis: 0,
            position: 3.5,
            flipped: false,
        };
        assert!(s.keeps([3.4, 100.0, -5.0]));
        assert!(s.keeps([3.5, 0.0, 0.0]));
        assert!(!s.keeps([3.6, 0.0, 0.0]));
        let f = SectionPlane { flipped: true, ..s };
        assert!(!f.keeps([3.4, 0.0, 0.0]));
        assert!(f.keeps([3.6, 0.0, 0.0]));
        let z = SectionPlane { axis: 2, ..s };
        assert!(z.keeps([99.0, 99.0, 1.0]) && !z.keeps([0.0, 0.0, 4.0]));
    }

    #[test]
    fn kinds_and_storeys_parse_and_reject_bad_names() {
        assert_eq!(parse_kind("Slab"), Ok(MemberKind::Slab));
        assert!(parse_kind("wall").unwrap_err().contains("column, beam"));
        assert_eq!(
            parse_storeys("0, 2-4").unwrap(),
            BTreeSet::from([0, 2, 3, 4])
        );
        assert_eq!(parse_storeys("3").unwrap(), BTreeSet::from([3]));
        assert!(parse_storeys("4-2").unwrap_err().contains("backwards"));
        assert!(parse_storeys("1,x").unwrap_err().contains("\"x\""));
        assert!(parse_storeys("").is_err());
    }

    #[test]
    fn the_filter_hides_kinds_storeys_and_the_far_side() {
        let mut f = BlockFilter::default();
        let beam = block(MemberKind::Beam, 2);
        let column = block(MemberKind::Column, 1);
        assert!(!f.is_active());
        assert!(f.shows(&beam, [0.0; 3]) && f.shows(&column, [0.0; 3]));
        f.set_kind_shown(MemberKind::Beam, false);
        assert!(f.is_active());
        assert!(!f.shows(&beam, [0.0; 3]) && f.shows(&column, [0.0; 3]));
        f.set_kind_shown(MemberKind::Beam, true);
        let all = BTreeSet::from([0, 1, 2]);
        f.set_storey_shown(1, false, &all);
        assert_eq!(f.storeys, Some(BTreeSet::from([0, 2])));
        assert!(f.shows(&beam, [0.0; 3]) && !f.shows(&column, [0.0; 3]));
        // Ticking the last storey back clears the storey filter.
        f.set_storey_shown(1, true, &all);
        assert_eq!(f.storeys, None);
        f.section = Some("z=2".parse().unwrap());
        assert!(f.shows(&column, [0.0, 0.0, 1.5]) && !f.shows(&column, [0.0, 0.0, 2.5]));
        assert_eq!(BlockFilter::default().describe(), None);
        f.set_kind_shown(MemberKind::Slab, false);
        f.set_storey_shown(0, false, &all);
        assert_eq!(
            f.describe().unwrap(),
            "section at z = 2 m (z > 2 hidden) · hidden: slab · storeys 1, 2"
        );
    }

    #[test]
    fn storeys_named_must_be_in_the_model() {
        let model = ModelRecord {
            blocks: vec![block(MemberKind::Column, 1), block(MemberKind::Slab, 2)],
            ..ModelRecord::default()
        };
        assert_eq!(kinds_of(&model), vec![MemberKind::Column, MemberKind::Slab]);
        let mut f = BlockFilter {
            storeys: Some(BTreeSet::from([2])),
            ..BlockFilter::default()
        };
        assert!(f.check(&model).is_ok());
        f.storeys = Some(BTreeSet::from([1, 7]));
        let e = f.check(&model).unwrap_err();
        assert!(e.contains("storey 7") && e.contains("1, 2"), "{e}");
    }
}
