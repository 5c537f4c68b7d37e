//! The bond stage's walk over the interfaces, in parallel. Each interface's
//! slots (states, forces) lie at a fixed stride, but its histories are
//! stored per law with no padding, so an interface's share of each history
//! array has its own length: the walk halves the run of interfaces with
//! `rayon::join`, cutting every array where the second half's first
//! interface starts ([`HistoryStart`]), down to runs of a few dozen
//! interfaces taken in order. No allocation, no unsafe code.

use crate::bond::{ConcreteHistory, ShearHistory, SteelHistory};
use crate::model::SpringSet;
use crate::model::interfaces::HistoryStart;
use crate::record::SpringState;

/// The mutable spring arrays of a run of consecutive interfaces.
pub struct Springs<'a> {
    pub state: &'a mut [SpringState],
    pub force: &'a mut [[f64; 3]],
    pub concrete: &'a mut [ConcreteHistory],
    pub steel: &'a mut [SteelHistory],
    pub shear: &'a mut [ShearHistory],
}

impl<'a> Springs<'a> {
    /// All of `sp`'s mutable arrays, and where each interface's histories start.
    pub fn of(sp: &'a mut SpringSet) -> (Self, &'a [HistoryStart]) {
        let springs = Springs {
            state: &mut sp.state,
            force: &mut sp.force,
            concrete: &mut sp.concrete,
            steel: &mut sp.steel,
            shear: &mut sp.shear,
        };
        (springs, &sp.history_start)
    }

    /// The first `slots` slots and the first entries of each history (as
    /// many as `to − from` counts), and the rest.
    fn split(self, slots: usize, from: HistoryStart, to: Option<HistoryStart>) -> (Self, Self) {
        let n = |a: u32, b: Option<u32>, len: usize| b.map_or(len, |b| (b - a) as usize);
        let c = n(from.concrete, to.map(|t| t.concrete), self.concrete.len());
        let s = n(from.steel, to.map(|t| t.steel), self.steel.len());
        let h = n(from.shear, to.map(|t| t.shear), self.shear.len());
        let slots = slots.min(self.state.len());
        let (state, state_rest) = self.state.split_at_mut(slots);
        let (force, force_rest) = self.force.split_at_mut(slots);
        let (concrete, concrete_rest) = self.concrete.split_at_mut(c);
        let (steel, steel_rest) = self.steel.split_at_mut(s);
        let (shear, shear_rest) = self.shear.split_at_mut(h);
        (
            Springs {
                state,
                force,
                concrete,
                steel,
                shear,
            },
            Springs {
                state: state_rest,
                force: force_rest,
                concrete: concrete_rest,
                steel: steel_rest,
                shear: shear_rest,
            },
        )
    }
}

/// Calls `f(i, &mut out[i − first], springs of i)` for the interfaces
/// `first .. first + out.len()`, whose arrays are `springs`, in parallel over
/// runs of at most `leaf` interfaces. `starts` are the history starts of
/// every interface of the set and `stride` its slots per interface.
pub fn for_each_interface<T, F>(
    starts: &[HistoryStart],
    stride: usize,
    first: usize,
    out: &mut [T],
    springs: Springs<'_>,
    leaf: usize,
    f: &F,
) where
    T: Send,
    F: Fn(usize, &mut T, Springs<'_>) + Sync,
{
    let n = out.len();
    if n > leaf.max(1) {
        let mid = n / 2;
        let (a, b) = springs.split(mid * stride, starts[first], Some(starts[first + mid]));
        let (out_a, out_b) = out.split_at_mut(mid);
        rayon::join(
            || for_each_interface(starts, stride, first, out_a, a, leaf, f),
            || for_each_interface(starts, stride, first + mid, out_b, b, leaf, f),
        );
        return;
    }
    let mut rest = springs;
    for (j, o) in out.iter_mut().enumerate() {
        let i = first + j;
        let (one, tail) = rest.split(stride, starts[i], starts.get(i + 1).copied());
        f(i, o, one);
        rest = tail;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::SpringKind;

    /// Over many interfaces of different mixes (more than one run, so the
    /// halving runs), every interface gets exactly its own slots and history
    /// entries, each once.
    #[test]
    fn every_interface_gets_its_own_entries() {
        let (concrete, steel) = crate::bond::unit_laws();
        let mut sp = SpringSet {
            stride: 6,
            ..Default::default()
        };
        let interfaces = 37;
        for i in 0..interfaces {
            let springs: Vec<_> = (0..(i % 7).min(6))
                .map(|k| {
                    let law = if (i + k) % 3 == 0 { steel } else { concrete };
                    (SpringKind::ConcreteShell, [0.0; 2], 1.0, law)
                })
                .collect();
            sp.push_interface(&springs);
        }
        let mut out = vec![0usize; interfaces];
        let (springs, starts) = Springs::of(&mut sp);
        for_each_interface(
            starts,
            6,
            0,
            &mut out,
            springs,
            4,
            &|i, o: &mut usize, s| {
                *o = i + 1;
                for x in s.force.iter_mut() {
                    x[0] += (i + 1) as f64;
                }
                for h in s.concrete.iter_mut() {
                    h.d_cmax += (i + 1) as f64;
                }
                for h in s.steel.iter_mut() {
                    h.d_p += (i + 1) as f64;
                }
                for h in s.shear.iter_mut() {
                    h.slip[0] += (i + 1) as f64;
                }
            },
        );
        assert_eq!(out, (1..=interfaces).collect::<Vec<_>>());
        for i in 0..interfaces {
            let tag = (i + 1) as f64;
            let r = sp.history_ranges(i);
            assert!(sp.force[i * 6..(i + 1) * 6].iter().all(|f| f[0] == tag));
            assert!(sp.concrete[r.concrete].iter().all(|h| h.d_cmax == tag));
            assert!(sp.steel[r.steel].iter().all(|h| h.d_p == tag));
            assert!(sp.shear[r.shear].iter().all(|h| h.slip[0] == tag));
        }
    }
}
