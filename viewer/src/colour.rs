//! How blocks are coloured: by damage state (the default), member kind, storey or
//! speed, and the legend that explains each mode.

use engine::record::{BlockState, MemberKind, ModelRecord};

/// Linear RGB in 0..1 (the renderer writes to an sRGB target).
pub type Rgb = [f32; 3];

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColourMode {
    #[default]
    Damage,
    Kind,
    Storey,
    Speed,
}

impl ColourMode {
    pub const ALL: [ColourMode; 4] = [
        ColourMode::Damage,
        ColourMode::Kind,
        ColourMode::Storey,
        ColourMode::Speed,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ColourMode::Damage => "damage",
            ColourMode::Kind => "kind",
            ColourMode::Storey => "storey",
            ColourMode::Speed => "speed",
        }
    }
}

impl std::str::FromStr for ColourMode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ColourMode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown colour mode {s:?} (damage, kind, storey or speed)"))
    }
}

/// sRGB bytes to linear, so the palette below reads as the colours it names.
const fn srgb(r: u8, g: u8, b: u8) -> [u8; 3] {
    [r, g, b]
}

fn linear(c: [u8; 3]) -> Rgb {
    c.map(|v| {
        let v = v as f32 / 255.0;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// Damage palette, ordered like [`BlockState`]: grey concrete turning yellow, orange,
/// red; loose debris a dark brown so it reads as rubble. Removed blocks are not
/// drawn; their entry only keeps the table total.
pub const DAMAGE_SRGB: [[u8; 3]; 6] = [
    srgb(190, 190, 185),
    srgb(235, 200, 40),
    srgb(240, 120, 20),
    srgb(200, 30, 30),
    srgb(110, 70, 45),
    srgb(0, 0, 0),
];

pub const KIND_SRGB: [[u8; 3]; 5] = [
    srgb(70, 120, 200),  // column
    srgb(60, 170, 90),   // beam
    srgb(160, 90, 190),  // joint
    srgb(180, 180, 170), // slab
    srgb(120, 95, 70),   // foundation
];

pub fn damage_colour(state: BlockState) -> Rgb {
    linear(DAMAGE_SRGB[state as usize])
}

pub fn kind_colour(kind: MemberKind) -> Rgb {
    linear(KIND_SRGB[kind as usize])
}

/// Storeys cycle through a short hue wheel so neighbours differ.
pub fn storey_colour(storey: u32) -> Rgb {
    const WHEEL: [[u8; 3]; 6] = [
        srgb(120, 95, 70),
        srgb(70, 120, 200),
        srgb(60, 170, 90),
        srgb(235, 170, 40),
        srgb(200, 70, 70),
        srgb(150, 90, 190),
    ];
    linear(WHEEL[storey as usize % WHEEL.len()])
}

/// Speed on a blue → yellow → red ramp, saturating at `max_speed`.
pub fn speed_colour(speed: f64, max_speed: f64) -> Rgb {
    let s = if max_speed > 0.0 {
        (speed / max_speed).clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    let stops = [
        linear(srgb(40, 60, 150)),
        linear(srgb(40, 170, 190)),
        linear(srgb(240, 210, 50)),
        linear(srgb(210, 40, 30)),
    ];
    let x = s * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    std::array::from_fn(|k| stops[i][k] * (1.0 - f) + stops[i + 1][k] * f)
}

/// Speed at which the speed ramp saturates [m/s]: free fall over one storey (~3 m).
pub const DEFAULT_MAX_SPEED: f64 = 8.0;

/// Per-block colours for one instant.
pub fn block_colours(
    mode: ColourMode,
    model: &ModelRecord,
    block_state: &[u8],
    velocities: &[[f64; 3]],
) -> Vec<Rgb> {
    (0..model.blocks.len())
        .map(|i| {
            let block = &model.blocks[i];
            match mode {
                ColourMode::Damage => damage_colour(
                    block_state
                        .get(i)
                        .and_then(|&s| BlockState::from_u8(s))
                        .unwrap_or_default(),
                ),
                ColourMode::Kind => kind_colour(block.kind),
                ColourMode::Storey => storey_colour(block.storey),
                ColourMode::Speed => {
                    let v = velocities.get(i).copied().unwrap_or_default();
                    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                    speed_colour(speed, DEFAULT_MAX_SPEED)
                }
            }
        })
        .collect()
}

/// One legend entry: a swatch in sRGB bytes and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    pub srgb: [u8; 3],
    pub label: String,
}

pub fn legend(mode: ColourMode, max_storey: u32) -> Vec<LegendEntry> {
    let to_srgb = |c: Rgb| {
        c.map(|v| {
            let v = if v <= 0.003_130_8 {
                v * 12.92
            } else {
                1.055 * v.powf(1.0 / 2.4) - 0.055
            };
            (v * 255.0).round().clamp(0.0, 255.0) as u8
        })
    };
    match mode {
        ColourMode::Damage => [
            BlockState::Intact,
            BlockState::Cracked,
            BlockState::Yielded,
            BlockState::Broken,
            BlockState::FreeDebris,
        ]
        .into_iter()
        .map(|s| LegendEntry {
            srgb: DAMAGE_SRGB[s as usize],
            label: s.name().into(),
        })
        .collect(),
        ColourMode::Kind => MemberKind::ALL
            .into_iter()
            .map(|k| LegendEntry {
                srgb: KIND_SRGB[k as usize],
                label: k.name().into(),
            })
            .collect(),
        ColourMode::Storey => (0..=max_storey)
            .map(|s| LegendEntry {
                srgb: to_srgb(storey_colour(s)),
                label: if s == 0 {
                    "foundation".into()
                } else {
                    format!("storey {s}")
                },
            })
            .collect(),
        ColourMode::Speed => [0.0, 0.25, 0.5, 0.75, 1.0]
            .into_iter()
            .map(|f| LegendEntry {
                srgb: to_srgb(speed_colour(f * DEFAULT_MAX_SPEED, DEFAULT_MAX_SPEED)),
                label: format!("{:.0} m/s", f * DEFAULT_MAX_SPEED),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damage_states_have_distinct_colours() {
        let l = legend(ColourMode::Damage, 0);
        assert_eq!(l.len(), 5);
        for i in 0..l.len() {
            for j in 0..i {
                assert_ne!(l[i].srgb, l[j].srgb);
            }
        }
        assert_eq!(l[3].label, "crushed/fractured");
    }

    #[test]
    fn speed_ramp_saturates() {
        assert_eq!(speed_colour(100.0, 8.0), speed_colour(8.0, 8.0));
        assert_ne!(speed_colour(0.0, 8.0), speed_colour(8.0, 8.0));
    }

    #[test]
    fn unknown_block_state_falls_back_to_intact() {
        let model = crate::store::tests::header(2).model;
        let c = block_colours(ColourMode::Damage, &model, &[200], &[]);
        assert_eq!(c[0], damage_colour(BlockState::Intact));
        assert_eq!(c[1], damage_colour(BlockState::Intact));
    }

    #[test]
    fn mode_parses_from_its_name() {
        for m in ColourMode::ALL {
            assert_eq!(m.name().parse::<ColourMode>().unwrap(), m);
        }
        assert!("rainbow".parse::<ColourMode>().is_err());
    }
}
