//! Junctions under a turn limit: the allowed moves into and out of one node with their segment
//! vectors and lengths computed once, so that the pair programme and the pair marks test a turn
//! with one dot product instead of three position reads and two square roots.
//!
//! A junction's verdicts are those of [`TurnLimit::allows`] bit for bit: the vectors are the same
//! differences of the same positions, and [`TurnLimit::allows_normed`] is the expression
//! `allows` evaluates, with the two norms passed in.

use crate::env::TurnLimit;
use crate::graph::{DirectionIndex, for_each_in_window};

/// The layered graph as the passes over it see it.
#[derive(Clone, Copy)]
pub(crate) struct Layout<'a> {
    /// The allowed sets of both directions.
    pub forward: &'a DirectionIndex,
    pub backward: &'a DirectionIndex,
    pub segments: usize,
    pub slots: usize,
    pub nk: usize,
    pub start: usize,
    pub goal: usize,
    /// Model position and activity of every node, by plane · slots + slot.
    pub positions: &'a [[f64; 3]],
    pub active: &'a [bool],
}

/// One allowed move at a junction: the slot at its other end, its forward entry index, its
/// backward entry index (moves in only), and its segment vector (towards the later plane) with
/// that vector's length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Move {
    pub slot: u32,
    pub entry: usize,
    pub back: usize,
    pub d: [f64; 3],
    pub norm: f64,
}

/// The moves into and out of one node, gathered again for each node (their buffers reused).
#[derive(Debug, Default)]
pub(crate) struct Junction {
    pub incoming: Vec<Move>,
    pub outgoing: Vec<Move>,
}

/// The bytes of the buffers of one junction: at most one plane of slots each way.
pub(crate) fn junction_bytes(slots: usize) -> u64 {
    2 * (slots * std::mem::size_of::<Move>()) as u64
}

fn difference(to: [f64; 3], from: [f64; 3]) -> [f64; 3] {
    [to[0] - from[0], to[1] - from[1], to[2] - from[2]]
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Junction {
    /// Bytes its buffers hold (their capacities).
    pub fn bytes(&self) -> u64 {
        ((self.incoming.capacity() + self.outgoing.capacity()) * std::mem::size_of::<Move>()) as u64
    }

    /// The allowed moves from plane `plane − 1` into `mid` on `plane` that pass `keep` (by
    /// forward entry index), in ascending slot order of their tail.
    pub fn gather_incoming(
        &mut self,
        g: &Layout<'_>,
        plane: usize,
        mid: usize,
        keep: impl Fn(usize) -> bool,
    ) {
        self.incoming.clear();
        let (f, b, slots, nk) = (g.forward, g.backward, g.slots, g.nk);
        let back = (plane - 1) * slots + mid;
        let (mask, offset) = (b.mask(back), b.offset(back));
        let m = g.positions[plane * slots + mid];
        let (mi, mk) = (mid / nk, mid % nk);
        for_each_in_window(b.window(back), nk, |position, from| {
            if mask[position] == 0 {
                return;
            }
            let source = (plane - 1) * slots + from;
            // The backward entry exists only for an allowed forward move, so `mid` lies inside the
            // source's window: its position there needs no bounds test (nor a division per move).
            let w = f.window(source);
            let inside = (mi - w.i0 as usize) * (w.k1 - w.k0) as usize + (mk - w.k0 as usize);
            let entry = f.offset(source) + inside;
            if keep(entry) {
                let d = difference(m, g.positions[source]);
                self.incoming.push(Move {
                    slot: from as u32,
                    entry,
                    back: offset + position,
                    d,
                    norm: norm(d),
                });
            }
        });
    }

    /// The allowed moves out of `mid` on `plane` to plane `plane + 1` that pass `keep` (by forward
    /// entry index), in ascending slot order of their head.
    pub fn gather_outgoing(
        &mut self,
        g: &Layout<'_>,
        plane: usize,
        mid: usize,
        keep: impl Fn(usize) -> bool,
    ) {
        self.outgoing.clear();
        let (f, slots, nk) = (g.forward, g.slots, g.nk);
        let source = plane * slots + mid;
        let (mask, offset) = (f.mask(source), f.offset(source));
        let m = g.positions[source];
        for_each_in_window(f.window(source), nk, |position, next| {
            let entry = offset + position;
            if mask[position] == 0 || !keep(entry) {
                return;
            }
            let d = difference(g.positions[(plane + 1) * slots + next], m);
            self.outgoing.push(Move {
                slot: next as u32,
                entry,
                back: usize::MAX,
                d,
                norm: norm(d),
            });
        });
    }
}

/// Whether the turn from move `into` to move `out` at their shared node is within `limit`.
#[inline(always)]
pub(crate) fn turn_ok(limit: &TurnLimit, into: &Move, out: &Move) -> bool {
    limit.allows_normed(into.d, into.norm, out.d, out.norm)
}

/// Whether some move of `candidates` turns within `limit` from (`outward`: into) `one`, trying
/// first the candidate at `*hint` (neighbouring moves mostly share a compatible partner) and
/// leaving there the one found.
#[inline]
pub(crate) fn any_compatible(
    limit: &TurnLimit,
    one: &Move,
    candidates: &[Move],
    outward: bool,
    hint: &mut usize,
) -> bool {
    let ok = |c: &Move| {
        if outward {
            turn_ok(limit, one, c)
        } else {
            turn_ok(limit, c, one)
        }
    };
    if candidates.get(*hint).is_some_and(ok) {
        return true;
    }
    match candidates.iter().position(ok) {
        Some(found) => {
            *hint = found;
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment(d: [f64; 3]) -> Move {
        Move {
            slot: 0,
            entry: 0,
            back: 0,
            d,
            norm: norm(d),
        }
    }

    #[test]
    fn junction_turn_test_equals_the_turn_rule_of_the_limit() {
        let limit = TurnLimit::new(45.0);
        let into = segment([1.0, 0.0, 0.0]);
        for (d, expected) in [
            ([1.0, 1.0, 0.0], true),
            ([1.0, 1.0 + 1e-6, 0.0], false),
            ([3.0, 0.0, 3.0], true),
            ([1.0, -2.0, 0.5], false),
        ] {
            let out = segment(d);
            assert_eq!(turn_ok(&limit, &into, &out), expected, "{d:?}");
            assert_eq!(limit.allows(into.d, d), expected, "{d:?}");
        }
    }

    #[test]
    fn any_compatible_finds_a_partner_wherever_it_lies_and_remembers_it() {
        let limit = TurnLimit::new(30.0);
        let candidates = [
            segment([1.0, 3.0, 0.0]),
            segment([1.0, -3.0, 0.0]),
            segment([1.0, 0.1, 0.0]),
        ];
        let mut hint = 0;
        assert!(any_compatible(
            &limit,
            &segment([1.0, 0.0, 0.0]),
            &candidates,
            true,
            &mut hint
        ));
        assert_eq!(hint, 2);
        assert!(!any_compatible(
            &limit,
            &segment([0.0, 0.0, 1.0]),
            &candidates,
            false,
            &mut hint
        ));
    }
}
