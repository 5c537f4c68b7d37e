//! Cracking and first-yield loads of an RC cantilever column from the springs of
//! its base interface at the default lattice, against the section's closed forms:
//! the transformed section for cracking, a fine fibre section with the same
//! material laws for first yield of the tension steel, without and with axial
//! load. The base interface of a cantilever carries the whole moment `P L`, and
//! its springs deform as plane sections (`d = u + θ z`), so the load at which a
//! spring there first cracks or yields is the column's.

use engine::bond::{ConcreteHistory, ConcreteLaw, SteelHistory, SteelLaw};
use engine::model::Model;
use engine::record::{SpringKind, SpringState};
use engine::scene::{self, Section};
use engine::study::C30_HRB335;

/// A 400 × 600 mm column 3 m high, bent about its 600 mm depth (load along y);
/// the reference problems' materials are added to it.
const SCENE: &str = r#"
[scene]
name = "column strength"
end_time_s = 0.1
output_interval_s = 0.01

[effects]
gravity = false
spring_failure = true

[frame]
division = "beam-column-joint"
storeys_m = [3.0]
blocks_per_column = 4
column_section = "column"

[sections.column]
b_mm = 400
h_mm = 600
cover_mm = 30
concrete = "C30"
steel = "HRB335"
bars = { layout = "perimeter", count = 10, diameter_mm = 20 }
stirrups = { diameter_mm = 8, legs = 2, spacing_mm = 100 }
"#;

/// One normal spring of a section model: lever arm `z` and its law.
#[derive(Clone, Copy)]
enum Law {
    Concrete(ConcreteLaw),
    Steel(SteelLaw),
}

#[derive(Clone, Copy, Default)]
struct State {
    concrete: ConcreteHistory,
    steel: SteelHistory,
    state: SpringState,
}

impl Law {
    fn force(&self, d: f64, s: &mut State) -> f64 {
        match self {
            Law::Concrete(l) => l.force(d, &mut s.concrete, &mut s.state).0,
            Law::Steel(l) => l.force(d, &mut s.steel, &mut s.state).0,
        }
    }
}

/// Moments at which the first concrete spring cracks and the first steel spring
/// yields, bending the springs `(z, law)` monotonically by rotation `θ` at a
/// constant axial compression `n` [N]; `scale` is the deformation at 1 ‰ strain.
fn first_events(springs: &[(f64, Law)], n: f64, scale: f64) -> (f64, f64) {
    let mut states = vec![State::default(); springs.len()];
    let depth = springs.iter().map(|s| s.0.abs()).fold(0.0, f64::max);
    let evaluate = |u: f64, theta: f64, st: &mut [State]| -> (f64, f64) {
        let (mut f, mut m) = (0.0, 0.0);
        for ((z, law), s) in springs.iter().zip(st.iter_mut()) {
            let p = law.force(u + theta * z, s);
            f += p;
            m += p * z;
        }
        (f, m)
    };
    let (mut cracked, mut yielded) = (None, None);
    // Steps of 0.0005 ‰ of strain at the extreme fibre: under 1 % of the
    // cracking strain.
    let step = scale * 0.0005 / depth;
    let mut trial = states.clone();
    let mut last = 0.0;
    for k in 1..20_000 {
        let theta = step * k as f64;
        // Axial equilibrium Σ f = −n by bisection on the uniform deformation.
        let (mut lo, mut hi) = (-5.0 * scale, 5.0 * scale);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            trial.copy_from_slice(&states);
            if evaluate(mid, theta, &mut trial).0 > -n {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let (_, m) = evaluate(0.5 * (lo + hi), theta, &mut states);
        let has = |want: SpringState, concrete: bool| {
            springs
                .iter()
                .zip(&states)
                .any(|((_, law), s)| s.state == want && matches!(law, Law::Concrete(_)) == concrete)
        };
        // The moment of the last step before the event: a cracked spring drops
        // its force at once.
        if cracked.is_none() && has(SpringState::Cracked, true) {
            cracked = Some(last);
        }
        if yielded.is_none() && has(SpringState::Yielded, false) {
            yielded = Some(last);
        }
        last = m;
        if let (Some(c), Some(y)) = (cracked, yielded) {
            return (c, y);
        }
    }
    panic!("no cracking or no yield: {cracked:?} {yielded:?}");
}

/// The springs of the column's base interface, normal laws only.
fn lattice(model: &Model) -> (Vec<(f64, Law)>, f64) {
    let ifs = &model.interfaces;
    let base = (0..ifs.len())
        .find(|&i| model.blocks.kinematic[ifs.block_a[i] as usize])
        .unwrap();
    let mut out = Vec::new();
    for k in 0..ifs.spring_count[base] as usize {
        let s = model.slot(base, k);
        let z = model.springs.local[s][1];
        let law = match model.springs.law[s] {
            engine::bond::SpringLaw::Concrete { normal, .. } => Law::Concrete(normal),
            engine::bond::SpringLaw::Steel { normal, .. } => Law::Steel(normal),
            engine::bond::SpringLaw::Unused => continue,
        };
        debug_assert!(model.springs.kind[s] != SpringKind::Steel || matches!(law, Law::Steel(_)));
        out.push((z, law));
    }
    (out, ifs.l_r[base])
}

/// A fibre section of the same materials: 2 mm strips through the depth, cover
/// and confined core separate, bars at their positions (strain = deformation).
fn fibres(s: &Section) -> Vec<(f64, Law)> {
    let (b, h, c) = (s.b, s.h, s.cover);
    let strips = (h * 500.0).round() as usize;
    let dz = h / strips as f64;
    let mut out = Vec::new();
    for k in 0..strips {
        let z = -h / 2.0 + dz * (k as f64 + 0.5);
        let in_core = z.abs() < h / 2.0 - c;
        let (core_w, shell_w) = if in_core {
            (b - 2.0 * c, 2.0 * c)
        } else {
            (0.0, b)
        };
        if shell_w > 0.0 {
            out.push((
                z,
                Law::Concrete(ConcreteLaw::new(&s.concrete, shell_w * dz, 1.0, None)),
            ));
        }
        if core_w > 0.0 {
            out.push((
                z,
                Law::Concrete(ConcreteLaw::new(
                    &s.concrete,
                    core_w * dz,
                    1.0,
                    Some(s.rho_sv()),
                )),
            ));
        }
    }
    for bar in &s.bars {
        out.push((bar.z, Law::Steel(SteelLaw::new(&s.steel, bar.area(), 1.0))));
    }
    out
}

/// Cracking moment of the uncracked transformed section under compression `n`.
fn transformed_cracking(s: &Section, n: f64) -> f64 {
    let ratio = s.steel.es / s.concrete.ec;
    let a_s: f64 = s.bars.iter().map(|b| b.area()).sum();
    let i_s: f64 = s.bars.iter().map(|b| b.area() * b.z * b.z).sum();
    let area = s.b * s.h + (ratio - 1.0) * a_s;
    let inertia = s.b * s.h.powi(3) / 12.0 + (ratio - 1.0) * i_s;
    (s.concrete.ft + n / area) * inertia / (s.h / 2.0)
}

#[test]
fn column_cracks_and_yields_at_the_closed_form_loads() {
    let scene = scene::parse(&format!("{SCENE}{C30_HRB335}"), "column.toml").unwrap();
    let model = Model::from_scene(&scene);
    let section = &scene.sections[0];
    let (springs, l_r) = lattice(&model);

    // Lever arm of a tip load at the top of the 3 m column.
    let arm = 3.0;
    for n in [0.0, 0.1 * section.concrete.fc * section.area()] {
        let (crack, yields) = first_events(&springs, n, 1e-3 * l_r);
        let (fibre_crack, fibre_yield) = first_events(&fibres(section), n, 1e-3);
        let closed = transformed_cracking(section, n);
        let kn = |m: f64| m / arm / 1e3;
        println!(
            "N = {:.0} kN: cracking {:.1} kN (closed form {:.1}, fibres {:.1}); \
             first yield {:.1} kN (fibres {:.1})",
            n / 1e3,
            kn(crack),
            kn(closed),
            kn(fibre_crack),
            kn(yields),
            kn(fibre_yield)
        );
        assert!(
            (fibre_crack / closed - 1.0).abs() < 0.02,
            "the fibre reference cracks at the closed form: {fibre_crack} vs {closed}"
        );
        assert!(
            (crack / closed - 1.0).abs() < 0.05,
            "N = {n}: lattice cracks at {:.2} kN, closed form {:.2} kN",
            kn(crack),
            kn(closed)
        );
        assert!(
            (yields / fibre_yield - 1.0).abs() < 0.05,
            "N = {n}: lattice yields at {:.2} kN, fibre section {:.2} kN",
            kn(yields),
            kn(fibre_yield)
        );
    }
}
