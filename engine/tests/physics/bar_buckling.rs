//! `[effects] bar_buckling`: the bundled column's bars, squeezed with the
//! base interface past the crushing of their cover, lose compressive capacity
//! to Dhakal & Maekawa's buckled envelope (engine/src/bond/buckling.rs); the
//! same column without the key keeps the hardening bilinear law.

use engine::bond::SpringHistory;
use engine::model::Model;
use engine::record::{SpringKind, SpringState};

fn column(buckling: bool) -> Model {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/column.toml"
    ))
    .unwrap();
    let text = if buckling {
        text.replace("[effects]\n", "[effects]\nbar_buckling = true\n")
    } else {
        text
    };
    let scene = engine::scene::parse(&text, "column.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.effects.bar_buckling, buckling);
    Model::from_scene(&scene)
}

/// Every spring of the column's base interface squeezed together, monotonically,
/// to compressive strain `eps`: the bars' stress \[MPa\] and whether a cover
/// (shell) spring crushed on the way.
fn squeeze_base(m: &Model, eps: f64) -> (Vec<f64>, bool) {
    let i = 0;
    let l_r = m.interfaces.l_r[i];
    let sp = &m.springs;
    let mut bars = Vec::new();
    let mut cover_crushed = false;
    for k in 0..m.interfaces.spring_count[i] as usize {
        let slot = m.slot(i, k);
        let mut h = SpringHistory::default();
        let mut state = SpringState::Elastic;
        let mut f = [0.0; 3];
        for n in 1..=4000 {
            let d = -eps * l_r * f64::from(n) / 4000.0;
            f = sp.law[slot]
                .update([d, 0.0, 0.0], &mut h, &mut state, false)
                .0;
            if state.is_removed() {
                break;
            }
        }
        match sp.kind[slot] {
            SpringKind::Steel => bars.push(-f[0] / sp.area[slot] / 1e6),
            SpringKind::ConcreteShell => cover_crushed |= state == SpringState::Crushed,
            SpringKind::ConcreteCore => {}
        }
    }
    (bars, cover_crushed)
}

#[test]
fn bars_whose_cover_crushed_lose_compressive_capacity() {
    let (plain, buckled) = (column(false), column(true));
    // Below ε_cu = 0.0033 the cover holds: both give 335 + 2000 × (0.003 −
    // 0.001675) = 337.65 MPa.
    for m in [&plain, &buckled] {
        let (bars, crushed) = squeeze_base(m, 0.003);
        assert!(!crushed);
        assert_eq!(bars.len(), 8);
        assert!(bars.iter().all(|s| (s - 337.65).abs() < 0.05), "{bars:?}");
    }
    // Ties at 100 mm, 22 mm bars (L/D = 4.545): ε* = 35.865 ε_y = 0.0600739,
    // σ* = 0.725165 × 451.798 = 327.628 MPa; at ε = 0.08 the buckled bar is
    // on the descending branch, 327.628 − 4000 × (0.08 − 0.0600739) =
    // 247.924 MPa, where the unbuckled one hardens to 335 + 2000 × 0.078325 =
    // 491.65 MPa.
    let (bars, crushed) = squeeze_base(&plain, 0.08);
    assert!(crushed);
    assert!(bars.iter().all(|s| (s - 491.65).abs() < 0.05), "{bars:?}");
    let (bars, crushed) = squeeze_base(&buckled, 0.08);
    assert!(crushed);
    assert!(bars.iter().all(|s| (s - 247.924).abs() < 0.05), "{bars:?}");
    // ε = 0.01, between yield and ε*: 351.65 × 0.960821 = 337.873 MPa.
    let (bars, _) = squeeze_base(&buckled, 0.01);
    assert!(bars.iter().all(|s| (s - 337.873).abs() < 0.05), "{bars:?}");
}

#[test]
fn buckling_needs_ties_in_every_section() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/column.toml"
    ))
    .unwrap()
    .replace("[effects]\n", "[effects]\nbar_buckling = true\n")
    .replace(
        "stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 150 }\n",
        "",
    );
    let err = engine::scene::parse(&text, "column.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("column.toml") && err.contains("sections.beam") && err.contains("stirrups"),
        "{err}"
    );
}
