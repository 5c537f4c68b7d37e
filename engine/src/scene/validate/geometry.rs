//! Checks that the frame's dimensions give every generated block a positive
//! size and mass. The block formulas live in `model::frame`; each check here
//! mirrors one of them and names the field a user would change.

use super::{Checker, Division, FrameSpec, R, ToSeg, path};
use crate::model::frame::floor_depths;
use crate::scene::Section;

/// Refuses a frame whose columns, joints, floor blocks or beams would come out
/// with zero or negative length (and so zero or negative mass).
pub(super) fn check(c: &Checker, f: &FrameSpec, sections: &[Section]) -> R<()> {
    let depths = floor_depths(f, sections);
    for (k, (&storey, &depth)) in f.storeys.iter().zip(&depths).enumerate() {
        let level = k + 1;
        // Column blocks of storey k run from the floor below to the underside
        // of floor k: length (storey height − floor depth) / blocks_per_column.
        if storey <= depth {
            let what = if f.bays_x.is_empty() && f.bays_y.is_empty() {
                format!("the {:.0} mm slab", depth * 1e3)
            } else {
                format!("the {:.0} mm deep beams", depth * 1e3)
            };
            return Err(c.err(
                &at!["frame", "storeys_m", k],
                format!(
                    "storey {level} is {storey} m high, no higher than {what} of floor {level}: \
                     its columns would have no length (the storey height is measured floor top \
                     to floor top and must exceed the floor depth)"
                ),
            ));
        }
        // The slab is part of the floor depth that the beams set: a thicker slab
        // would overlap the columns below it.
        if depth > 0.0 && f.slab_thickness > depth {
            return Err(c.err(
                &at!["frame", "slab_thickness_mm"],
                format!(
                    "a {:.0} mm slab is deeper than the {:.0} mm beams of floor {level}; \
                     the floor blocks are as deep as the beams, so the slab must not exceed them",
                    f.slab_thickness * 1e3,
                    depth * 1e3
                ),
            ));
        }
        // Beam blocks: (bay − column face) / blocks_per_beam, with the face of
        // this storey's column (checked for every column section elsewhere too,
        // here against the column actually met at this level).
        if f.division == Division::BeamColumnJoint {
            let col = &sections[f.column_section[k]];
            for (bays, key, face) in [
                (&f.bays_x, "bays_x_m", col.b),
                (&f.bays_y, "bays_y_m", col.h),
            ] {
                for (i, &bay) in bays.iter().enumerate() {
                    if bay <= face {
                        return Err(c.err(
                            &at!["frame", key, i],
                            format!(
                                "bay of {bay} m is not wider than the {:.0} mm column of storey \
                                 {level}: its beams would have no length",
                                face * 1e3
                            ),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::model::Model;
    use crate::scene::{SceneError, parse};

    const PORTAL: &str = include_str!("../../../../models/portal-frame.toml");

    fn refused(text: &str) -> crate::scene::error::Located {
        match parse(text, "bad.toml") {
            Err(SceneError::Invalid(l)) => *l,
            Err(e) => panic!("unexpected error kind: {e}"),
            Ok(_) => panic!("accepted a frame with a block of no size"),
        }
    }

    fn line_of(text: &str, needle: &str) -> usize {
        text.lines().position(|l| l.contains(needle)).unwrap() + 1
    }

    /// Every generated block of `text` has a positive size and mass.
    fn builds_positive(text: &str) -> Model {
        let scene = parse(text, "edge.toml").unwrap_or_else(|e| panic!("{e}"));
        let model = Model::from_scene(&scene);
        let b = &model.blocks;
        for i in 0..b.len() {
            assert!(b.mass[i] > 0.0, "block {i} mass {}", b.mass[i]);
            assert!(
                b.half_extents[i].min() > 0.0,
                "block {i} {:?}",
                b.half_extents[i]
            );
        }
        model
    }

    #[test]
    fn storey_no_higher_than_the_beams_is_refused_at_the_storey() {
        // The portal's beams are 600 mm deep.
        for h in ["0.6", "0.45"] {
            let text = PORTAL.replace("storeys_m = [3.6]", &format!("storeys_m = [{h}]"));
            let e = refused(&text);
            assert_eq!(e.field, "frame.storeys_m[0]");
            assert_eq!(e.line, line_of(&text, "storeys_m"));
            assert!(e.reason.contains("600 mm deep beams"), "{}", e.reason);
        }
    }

    #[test]
    fn storey_just_above_the_beams_still_builds() {
        let text = PORTAL.replace("storeys_m = [3.6]", "storeys_m = [0.62]");
        let m = builds_positive(&text);
        let col = (0..m.blocks.len())
            .find(|&i| m.blocks.info[i].kind == crate::record::MemberKind::Column)
            .unwrap();
        // 20 mm of clear height shared by 4 blocks.
        assert!((m.blocks.half_extents[col].z - 0.0025).abs() < 1e-12);
    }

    #[test]
    fn slab_column_storey_no_higher_than_the_slab_is_refused() {
        let column = include_str!("../../../../models/column.toml");
        let text = column
            .replace(
                "division = \"beam-column-joint\"",
                "division = \"slab-column\"",
            )
            .replace("storeys_m = [4.0]", "storeys_m = [0.2]");
        let text = if text.contains("slab_thickness_mm") {
            text
        } else {
            text.replace(
                "storeys_m = [0.2]",
                "storeys_m = [0.2]\nslab_thickness_mm = 250",
            )
        };
        let e = refused(&text);
        assert_eq!(e.field, "frame.storeys_m[0]");
        assert!(e.reason.contains("slab"), "{}", e.reason);
    }

    #[test]
    fn slab_deeper_than_the_beams_is_refused_at_the_slab() {
        let text = PORTAL.replace("slab_thickness_mm = 120", "slab_thickness_mm = 700");
        let e = refused(&text);
        assert_eq!(e.field, "frame.slab_thickness_mm");
        assert_eq!(e.line, line_of(&text, "slab_thickness_mm"));
    }

    #[test]
    fn bay_no_wider_than_the_column_is_refused_at_the_bay() {
        // 400 mm columns.
        let text = PORTAL.replace("bays_x_m = [6.0]", "bays_x_m = [0.4]");
        let e = refused(&text);
        assert_eq!(e.field, "frame.bays_x_m[0]");
        assert_eq!(e.line, line_of(&text, "bays_x_m"));
        let ok = PORTAL.replace("bays_x_m = [6.0]", "bays_x_m = [0.45]");
        builds_positive(&ok);
    }

    #[test]
    fn cover_that_leaves_no_core_or_no_room_for_bars_is_refused() {
        let text = PORTAL.replacen("cover_mm = 30", "cover_mm = 200", 1);
        assert_eq!(refused(&text).field, "sections.column.cover_mm");
        // 20 mm bars and 8 mm stirrups inside a 185 mm cover of a 400 mm column
        // would put the bar centres past the section centre.
        let text = PORTAL.replacen("cover_mm = 30", "cover_mm = 185", 1);
        assert_eq!(refused(&text).field, "sections.column.bars.diameter_mm");
    }
}

/// A 0 mm cover is valid: the whole section is core, and the frame runs.
#[cfg(test)]
mod zero_cover {
    use crate::model::Model;
    use crate::pipeline::Simulation;
    use crate::record::SpringKind;
    use crate::scene::parse;

    #[test]
    fn a_section_without_cover_has_no_shell_and_runs() {
        let text = include_str!("../../../../models/portal-frame.toml")
            .replace("cover_mm = 30", "cover_mm = 0")
            .replace("end_time_s = 1.0", "end_time_s = 0.05")
            .replace("duration_s = 1.0", "duration_s = 0.05")
            .replace("ramp_s = 0.4", "ramp_s = 0.02");
        let scene = parse(&text, "no-cover.toml").unwrap_or_else(|e| panic!("{e}"));
        let model = Model::from_scene(&scene);
        assert!(
            model
                .springs
                .kind
                .iter()
                .zip(&model.springs.area)
                .all(|(k, &a)| *k != SpringKind::ConcreteShell || a == 0.0)
        );
        assert!(
            model
                .springs
                .area
                .iter()
                .all(|a| a.is_finite() && *a >= 0.0)
        );
        let mut sim = Simulation::new(&scene, model).unwrap();
        let stop = std::sync::atomic::AtomicBool::new(false);
        let s = sim.run(&mut Vec::new(), &stop, &mut |_| {});
        assert_eq!(s.status, crate::record::RunStatus::Completed, "{s:?}");
        assert!(
            sim.world
                .bodies
                .blocks
                .position
                .iter()
                .all(|p| p.iter().all(|v| v.is_finite()))
        );
    }
}
