//! How blocks are coloured: by damage index (the default), worst spring state,
//! member kind, storey or speed, and the legend that explains each mode.

use types::{BlockState, Frame, MemberKind, ModelRecord};

/// Linear RGB in 0..1 (the renderer writes to an sRGB target).
pub type Rgb = [f32; 3];

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColourMode {
    /// The continuous damage index ([`crate::damage`]) on [`DAMAGE_RAMP`].
    #[default]
    Damage,
    /// The worst state among the springs of the block's interfaces.
    State,
    Kind,
    Storey,
    Speed,
}

impl ColourMode {
    pub const ALL: [ColourMode; 5] = [
        ColourMode::Damage,
        ColourMode::State,
        ColourMode::Kind,
        ColourMode::Storey,
        ColourMode::Speed,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ColourMode::Damage => "damage",
            ColourMode::State => "state",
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
            .ok_or_else(|| {
                format!("unknown colour mode {s:?} (damage, state, kind, storey or speed)")
            })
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

/// The damage-index ramp: (index, sRGB) stops, interpolated in Oklab so equal steps
/// of the index look like equal steps of colour. Grey concrete at 0, yellow at
/// 0.1, orange at 0.3, red at 0.6, dark red at 1; lightness falls from yellow on,
/// so the ramp also reads in grey scale. The stops crowd the low end because most
/// damaged blocks have lost a small share of their capacity.
pub const DAMAGE_RAMP: [(f32, [u8; 3]); 5] = [
    (0.0, srgb(190, 190, 185)),
    (0.1, srgb(235, 200, 40)),
    (0.3, srgb(240, 120, 20)),
    (0.6, srgb(200, 30, 30)),
    (1.0, srgb(90, 15, 25)),
];

/// The colour of damage index `d` (0..1, clamped) in sRGB bytes.
pub fn damage_index_srgb(d: f32) -> [u8; 3] {
    let d = if d.is_finite() {
        d.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = DAMAGE_RAMP
        .windows(2)
        .position(|w| d <= w[1].0)
        .unwrap_or(DAMAGE_RAMP.len() - 2);
    let ((d0, c0), (d1, c1)) = (DAMAGE_RAMP[k], DAMAGE_RAMP[k + 1]);
    let f = ((d - d0) / (d1 - d0)).clamp(0.0, 1.0);
    let (a, b) = (oklab(linear(c0)), oklab(linear(c1)));
    to_srgb(from_oklab(std::array::from_fn(|i| {
        a[i] + (b[i] - a[i]) * f
    })))
}

pub fn damage_index_colour(d: f32) -> Rgb {
    linear(damage_index_srgb(d))
}

/// Linear sRGB to Oklab (Björn Ottosson's matrices).
fn oklab(c: Rgb) -> [f32; 3] {
    let l = 0.412_221_46 * c[0] + 0.536_332_55 * c[1] + 0.051_445_995 * c[2];
    let m = 0.211_903_5 * c[0] + 0.680_699_5 * c[1] + 0.107_396_96 * c[2];
    let s = 0.088_302_46 * c[0] + 0.281_718_85 * c[1] + 0.629_978_7 * c[2];
    let (l, m, s) = (l.cbrt(), m.cbrt(), s.cbrt());
    [
        0.210_454_26 * l + 0.793_617_8 * m - 0.004_072_047 * s,
        1.977_998_5 * l - 2.428_592_2 * m + 0.450_593_7 * s,
        0.025_904_037 * l + 0.782_771_77 * m - 0.808_675_77 * s,
    ]
}

fn from_oklab(c: [f32; 3]) -> Rgb {
    let l = c[0] + 0.396_337_78 * c[1] + 0.215_803_76 * c[2];
    let m = c[0] - 0.105_561_346 * c[1] - 0.063_854_17 * c[2];
    let s = c[0] - 0.089_484_18 * c[1] - 1.291_485_5 * c[2];
    let (l, m, s) = (l * l * l, m * m * m, s * s * s);
    [
        4.076_741_7 * l - 3.307_711_6 * m + 0.230_969_94 * s,
        -1.268_438 * l + 2.609_757_4 * m - 0.341_319_38 * s,
        -0.004_196_086_3 * l - 0.703_418_6 * m + 1.707_614_7 * s,
    ]
}

/// Linear RGB to sRGB bytes.
pub fn to_srgb(c: Rgb) -> [u8; 3] {
    c.map(|v| {
        let v = v.clamp(0.0, 1.0);
        let v = if v <= 0.003_130_8 {
            v * 12.92
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        };
        (v * 255.0).round().clamp(0.0, 255.0) as u8
    })
}

/// Per-block colours for one instant: `frame` gives the damage (spring states and
/// block states), `velocities` the (interpolated) speeds.
pub fn block_colours(
    mode: ColourMode,
    model: &ModelRecord,
    frame: &Frame,
    velocities: &[[f64; 3]],
) -> Vec<Rgb> {
    let index = match mode {
        ColourMode::Damage => crate::damage::block_index(model, frame),
        _ => Vec::new(),
    };
    (0..model.blocks.len())
        .map(|i| {
            let block = &model.blocks[i];
            match mode {
                ColourMode::Damage => damage_index_colour(index[i]),
                ColourMode::State => damage_colour(
                    frame
                        .block_state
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

/// A continuous legend: a colour bar with labelled ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct Ramp {
    pub title: &'static str,
    /// Colours along the bar from its low to its high end, evenly spaced.
    pub colours: Vec<[u8; 3]>,
    /// (position 0..1 along the bar, label).
    pub ticks: Vec<(f32, String)>,
}

/// The colour bar of a continuous mode (damage, speed); `None` for the others.
pub fn ramp(mode: ColourMode) -> Option<Ramp> {
    const STEPS: usize = 64;
    let at = |k: usize| k as f32 / (STEPS - 1) as f32;
    match mode {
        ColourMode::Damage => Some(Ramp {
            title: "damage index",
            colours: (0..STEPS).map(|k| damage_index_srgb(at(k))).collect(),
            ticks: [0.0, 0.1, 0.3, 0.6, 1.0]
                .into_iter()
                .map(|d| (d, format!("{:.0} %", d * 100.0)))
                .collect(),
        }),
        ColourMode::Speed => Some(Ramp {
            title: "speed",
            colours: (0..STEPS)
                .map(|k| {
                    to_srgb(speed_colour(
                        at(k) as f64 * DEFAULT_MAX_SPEED,
                        DEFAULT_MAX_SPEED,
                    ))
                })
                .collect(),
            ticks: [0.0, 0.25, 0.5, 0.75, 1.0]
                .into_iter()
                .map(|f| (f, format!("{:.0} m/s", f as f64 * DEFAULT_MAX_SPEED)))
                .collect(),
        }),
        _ => None,
    }
}

/// One legend entry: a swatch in sRGB bytes and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    pub srgb: [u8; 3],
    pub label: String,
}

/// Swatches explaining `mode` (for the continuous modes, samples of the ramp).
pub fn legend(mode: ColourMode, max_storey: u32) -> Vec<LegendEntry> {
    match mode {
        ColourMode::Damage => [0.0f32, 0.1, 0.3, 0.6, 1.0]
            .into_iter()
            .map(|d| LegendEntry {
                srgb: damage_index_srgb(d),
                label: if d == 0.0 {
                    "0 % (intact)".into()
                } else if d == 1.0 {
                    "100 % (all springs lost)".into()
                } else {
                    format!("{:.0} % of capacity lost", d * 100.0)
                },
            })
            .collect(),
        ColourMode::State => [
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
        let l = legend(ColourMode::State, 0);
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
        let frame = Frame {
            block_state: vec![200],
            ..Frame::default()
        };
        let c = block_colours(ColourMode::State, &model, &frame, &[]);
        assert_eq!(c[0], damage_colour(BlockState::Intact));
        assert_eq!(c[1], damage_colour(BlockState::Intact));
    }

    #[test]
    fn damage_ramp_hits_its_stops_and_darkens_from_yellow_on() {
        for (d, c) in DAMAGE_RAMP {
            let got = damage_index_srgb(d);
            assert!(
                (0..3).all(|k| got[k].abs_diff(c[k]) <= 1),
                "{d}: {got:?} vs {c:?}"
            );
        }
        assert_eq!(damage_index_srgb(-1.0), damage_index_srgb(0.0));
        assert_eq!(damage_index_srgb(f32::NAN), damage_index_srgb(0.0));
        assert_eq!(damage_index_srgb(7.0), damage_index_srgb(1.0));
        // Oklab lightness decreases monotonically from the yellow stop to 1.
        let lightness = |d: f32| oklab(linear(damage_index_srgb(d)))[0];
        let mut last = lightness(0.1);
        for k in 11..=100 {
            let l = lightness(k as f32 / 100.0);
            assert!(l <= last + 1e-3, "lightness rises at {k} %");
            last = l;
        }
    }

    #[test]
    fn damage_mode_colours_by_index_and_state_mode_by_worst_spring() {
        use types::{InterfaceRecord, SpringKind, SpringRecord};
        let mut model = crate::store::tests::header(2).model;
        model.interfaces = vec![InterfaceRecord {
            block_a: 0,
            block_b: 1,
            spring_start: 0,
            spring_count: 10,
        }];
        model.springs = (0..10)
            .map(|_| SpringRecord {
                interface: 0,
                kind: SpringKind::ConcreteCore,
                local: [0.0, 0.0],
                area: 0.01,
            })
            .collect();
        // One spring of ten crushed: the worst state says "crushed", the index 10 %.
        let mut states = vec![0u8; 10];
        states[0] = 3;
        let frame = Frame {
            spring_states: states,
            block_state: vec![BlockState::Broken as u8; 2],
            ..Frame::default()
        };
        let by_index = block_colours(ColourMode::Damage, &model, &frame, &[]);
        assert_eq!(by_index[0], damage_index_colour(0.1));
        let by_state = block_colours(ColourMode::State, &model, &frame, &[]);
        assert_eq!(by_state[0], damage_colour(BlockState::Broken));
        assert_ne!(
            to_srgb(by_index[0]),
            DAMAGE_SRGB[BlockState::Broken as usize]
        );
    }

    #[test]
    fn mode_parses_from_its_name() {
        for m in ColourMode::ALL {
            assert_eq!(m.name().parse::<ColourMode>().unwrap(), m);
        }
        assert!("rainbow".parse::<ColourMode>().is_err());
    }
}
