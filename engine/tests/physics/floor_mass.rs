//! The floor mass rule (docs/scene-format.md, floor mass) against a hand
//! computation: slab over the gross plan to the outer column faces, less the
//! plan of the full-depth beams and joints.

use engine::model::Model;
use engine::record::MemberKind;

fn floor_masses(division: &str) -> Vec<f64> {
    let text = format!(
        "[scene]\nname = \"one bay\"\nend_time_s = 0.1\noutput_interval_s = 0.05\n\
         [effects]\ngravity = true\n\
         [frame]\ndivision = \"{division}\"\nbays_x_m = [6.0]\nbays_y_m = [6.0]\n\
         storeys_m = [3.0, 3.0]\nblocks_per_column = 2\nblocks_per_beam = 2\n\
         column_section = \"column\"\nbeam_section = \"beam\"\nslab_thickness_mm = 120\n\
         floor_extra_mass_kg_m2 = 200\n{}",
        engine::study::MATERIALS
    );
    let scene = engine::scene::parse(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    let m = Model::from_scene(&scene);
    let b = &m.blocks;
    (1..=2)
        .map(|k| {
            (0..b.len())
                .filter(|&i| {
                    b.info[i].storey == k
                        && matches!(
                            b.info[i].kind,
                            MemberKind::Beam | MemberKind::Joint | MemberKind::Slab
                        )
                })
                .map(|i| b.mass[i])
                .sum()
        })
        .collect()
}

/// One 6 x 6 m bay, 500 x 500 columns, 250 x 600 beams, 120 mm slab at
/// 2500 kg/m³ and 200 kg/m² on top.
fn by_hand() -> f64 {
    let joints = 4.0 * 0.5 * 0.5 * 0.6 * 2500.0; // 1500
    let beams = 4.0 * 5.5 * 0.25 * 0.6 * 2500.0; // 8250
    let gross = 6.5 * 6.5;
    let slab = (gross - 4.0 * 0.25 - 4.0 * 5.5 * 0.25) * 0.12 * 2500.0; // 10725
    let extra = gross * 200.0; // 8450
    joints + beams + slab + extra
}

#[test]
fn a_beam_column_joint_floor_weighs_what_the_drawings_say() {
    for m in floor_masses("beam-column-joint") {
        assert!(
            (m - by_hand()).abs() < 1e-6 * by_hand(),
            "{m} kg vs {} kg",
            by_hand()
        );
    }
}

#[test]
fn a_slab_column_floor_weighs_the_same() {
    for m in floor_masses("slab-column") {
        assert!(
            (m - by_hand()).abs() < 1e-6 * by_hand(),
            "{m} kg vs {} kg",
            by_hand()
        );
    }
}
