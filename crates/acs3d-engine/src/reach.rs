//! Reachability marks: one bit per allowed-set entry (each direction's own layout) saying whether
//! the move lies on some start → goal path, so that a colony can keep its ants out of dead ends.
//!
//! Without a turn limit a move `from → to` between planes a and a + 1 lies on a start → goal
//! path iff `from` is reachable from the start and `to` reaches the goal: one forward and one
//! backward pass over the nodes. Under a turn limit whether a move can be continued depends on
//! the move that led into it, so both passes run over moves (pairs of nodes) instead: a move is
//! continued by a next move whose turn at their shared node is allowed.

use crate::graph::{AllowedSets, DirectionIndex, for_each_in_window, position_in};

/// A fixed-size bit vector.
#[derive(Debug, Clone, Default)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(len: usize) -> Bits {
        Bits(vec![0; len.div_ceil(64)])
    }

    #[inline]
    fn get(&self, i: usize) -> bool {
        self.0[i / 64] >> (i % 64) & 1 == 1
    }

    #[inline]
    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }

    fn bytes(&self) -> usize {
        self.0.len() * 8
    }
}

/// The marks of both directions: bit `offset(source) + position` of a direction is set iff the
/// allowed move from `source` to the target at `position` of its window lies on a start → goal
/// path (a turn-limited path when the scenario has a turn limit).
#[derive(Debug, Clone, Default)]
pub struct Marks {
    forward: Bits,
    backward: Bits,
}

impl Marks {
    /// Whether the forward entry at `index` (forward offset of the source plus the position in its
    /// window) lies on a start → goal path.
    #[inline]
    pub fn forward(&self, index: usize) -> bool {
        self.forward.get(index)
    }

    /// As [`Marks::forward`], for the backward sets' layout.
    #[inline]
    pub fn backward(&self, index: usize) -> bool {
        self.backward.get(index)
    }

    /// Bytes held: one bit per entry of each direction's windows.
    pub fn bytes(&self) -> usize {
        self.forward.bytes() + self.backward.bytes()
    }
}

/// The layered graph as the passes see it.
pub(crate) struct Layout<'a> {
    pub sets: &'a AllowedSets,
    pub segments: usize,
    pub slots: usize,
    pub nk: usize,
    pub start: usize,
    pub goal: usize,
}

/// Whether the turn at the middle node (plane `plane`, slot `mid`) of prev → mid → next is allowed.
pub(crate) type TurnTest<'a> = &'a dyn Fn(usize, usize, usize, usize) -> bool;

/// The marks of a built graph; `turn` is the turn test when the scenario has a turn limit.
pub(crate) fn mark(g: &Layout<'_>, turn: Option<TurnTest<'_>>) -> Marks {
    match turn {
        None => node_marks(g),
        Some(turn) => {
            let forward = pair_marks(g, turn);
            let backward = transpose(g, &forward);
            Marks { forward, backward }
        }
    }
}

/// Sets bit `offset(source) + position` of every allowed entry of `index` whose source and
/// target pass `keep` (source node and target node, by plane · slots + slot).
fn entry_bits(
    index: &DirectionIndex,
    g: &Layout<'_>,
    target_shift: isize,
    keep: impl Fn(usize, usize) -> bool,
) -> Bits {
    let (slots, nk) = (g.slots, g.nk);
    let mut bits = Bits::new(index.total_area());
    for source in 0..g.segments * slots {
        let window = index.window(source);
        if window.is_empty() {
            continue;
        }
        let target_base = ((source / slots) as isize + target_shift) as usize * slots;
        let (mask, offset) = (index.mask(source), index.offset(source));
        for_each_in_window(window, nk, |position, to| {
            if mask[position] == 1 && keep(source, target_base + to) {
                bits.set(offset + position);
            }
        });
    }
    bits
}

/// Without a turn limit: nodes reachable from the start and nodes that reach the goal, then one
/// bit per entry of each direction.
fn node_marks(g: &Layout<'_>) -> Marks {
    let Layout {
        sets,
        segments,
        slots,
        nk,
        start,
        goal,
    } = *g;
    let f = &sets.forward;
    let mut reached = vec![false; (segments + 1) * slots];
    reached[start] = true;
    for a in 0..segments {
        for from in 0..slots {
            if !reached[a * slots + from] {
                continue;
            }
            let source = a * slots + from;
            let mask = f.mask(source);
            for_each_in_window(f.window(source), nk, |position, to| {
                if mask[position] == 1 {
                    reached[(a + 1) * slots + to] = true;
                }
            });
        }
    }
    let mut reaches = vec![false; (segments + 1) * slots];
    reaches[segments * slots + goal] = true;
    for a in (0..segments).rev() {
        for from in 0..slots {
            let source = a * slots + from;
            let mask = f.mask(source);
            let mut any = false;
            for_each_in_window(f.window(source), nk, |position, to| {
                any |= mask[position] == 1 && reaches[(a + 1) * slots + to];
            });
            reaches[source] = any;
        }
    }
    // A move lies on a start → goal path iff its tail is reached and its head reaches the goal;
    // the backward sets' source is the head (plane a + 1), their target the tail (plane a).
    let forward = entry_bits(f, g, 1, |tail, head| reached[tail] && reaches[head]);
    let backward = entry_bits(&sets.backward, g, 0, |head, tail| {
        reached[tail] && reaches[head + slots]
    });
    Marks { forward, backward }
}

/// Under a turn limit: per forward entry, whether some turn-allowed continuation reaches the goal
/// (a pass from the last plane back) and whether some turn-allowed prefix reaches it from the
/// start (a pass from the first plane on); an entry is marked when both hold.
fn pair_marks(g: &Layout<'_>, turn: TurnTest<'_>) -> Bits {
    let Layout {
        sets,
        segments,
        slots,
        nk,
        ..
    } = *g;
    let f = &sets.forward;
    let b = &sets.backward;
    let area = f.total_area();
    // Moves into the goal plane end a path; every allowed one continues.
    let mut ahead = Bits::new(area);
    for a in (0..segments).rev() {
        for from in 0..slots {
            let source = a * slots + from;
            let (mask, offset) = (f.mask(source), f.offset(source));
            for_each_in_window(f.window(source), nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                let ok = a + 1 == segments
                    || any_next(f, nk, slots, a + 1, to, |next, index| {
                        ahead.get(index) && turn(a + 1, from, to, next)
                    });
                if ok {
                    ahead.set(offset + position);
                }
            });
        }
    }
    let mut behind = Bits::new(area);
    let mut marks = Bits::new(area);
    for a in 0..segments {
        for from in 0..slots {
            let source = a * slots + from;
            let (mask, offset) = (f.mask(source), f.offset(source));
            let window = f.window(source);
            if window.is_empty() {
                continue;
            }
            for_each_in_window(window, nk, |position, to| {
                if mask[position] == 0 {
                    return;
                }
                // Plane 0 holds only the start, so every move out of it has its prefix.
                let ok = a == 0
                    || any_previous(f, b, nk, slots, a, from, |prev, index| {
                        behind.get(index) && turn(a, prev, from, to)
                    });
                if ok {
                    behind.set(offset + position);
                    if ahead.get(offset + position) {
                        marks.set(offset + position);
                    }
                }
            });
        }
    }
    marks
}

/// Whether some allowed move out of `from` on plane `a` (target, its forward entry index)
/// satisfies `test`.
fn any_next(
    f: &DirectionIndex,
    nk: usize,
    slots: usize,
    a: usize,
    from: usize,
    mut test: impl FnMut(usize, usize) -> bool,
) -> bool {
    let source = a * slots + from;
    let (mask, offset) = (f.mask(source), f.offset(source));
    let mut any = false;
    for_each_in_window(f.window(source), nk, |position, to| {
        any = any || (mask[position] == 1 && test(to, offset + position));
    });
    any
}

/// Whether some allowed move into `to` on plane `a` from plane `a − 1` (its source, the forward
/// entry index of the move) satisfies `test`.
fn any_previous(
    f: &DirectionIndex,
    b: &DirectionIndex,
    nk: usize,
    slots: usize,
    a: usize,
    to: usize,
    mut test: impl FnMut(usize, usize) -> bool,
) -> bool {
    let back = (a - 1) * slots + to;
    let mask = b.mask(back);
    let mut any = false;
    for_each_in_window(b.window(back), nk, |position, prev| {
        if any || mask[position] == 0 {
            return;
        }
        let source = (a - 1) * slots + prev;
        if let Some(inside) = position_in(f.window(source), nk, to) {
            any = test(prev, f.offset(source) + inside);
        }
    });
    any
}

/// The backward layout's bits: the backward entry `to → from` (plane a + 1 to a) is marked iff
/// the forward entry `from → to` is.
fn transpose(g: &Layout<'_>, forward: &Bits) -> Bits {
    let Layout {
        sets,
        segments,
        slots,
        nk,
        ..
    } = *g;
    let (f, b) = (&sets.forward, &sets.backward);
    let mut bits = Bits::new(b.total_area());
    for a in 0..segments {
        for from in 0..slots {
            let source = a * slots + from;
            let offset = f.offset(source);
            for_each_in_window(f.window(source), nk, |position, to| {
                if forward.get(offset + position) {
                    let back = a * slots + to;
                    if let Some(inside) = position_in(b.window(back), nk, from) {
                        bits.set(b.offset(back) + inside);
                    }
                }
            });
        }
    }
    bits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_set_and_read_back_across_words() {
        let mut bits = Bits::new(130);
        for i in [0, 63, 64, 129] {
            bits.set(i);
        }
        let set: Vec<usize> = (0..130).filter(|&i| bits.get(i)).collect();
        assert_eq!(set, [0, 63, 64, 129]);
        assert_eq!(bits.bytes(), 24);
    }
}
