//! Reachability marks: which allowed moves lie on some start → goal path, so that a colony can
//! keep its ants out of dead ends.
//!
//! Without a turn limit a move `from → to` between planes a and a + 1 lies on a start → goal
//! path iff `from` is reachable from the start and `to` reaches the goal, so two bits per node
//! say it for every move (one forward and one backward pass over the windows, row by row). Under
//! a turn limit whether a move can be continued depends on the move that led into it, so the
//! marks are one bit per window entry of each direction: the pair programme of the optimum
//! already knows which moves have a turn-allowed prefix, and one backward pass over moves,
//! junction by junction ([`crate::junction`]), finds which of those continue to the goal.

use crate::env::{TurnLimit, Window};
use crate::graph::{DirectionIndex, for_each_window_row};
use crate::junction::{Junction, Layout, any_compatible, junction_bytes};

/// A fixed-size bit vector; reading past its end reads 0.
#[derive(Debug, Clone, Default)]
pub(crate) struct Bits(Vec<u64>);

impl Bits {
    pub(crate) fn new(len: usize) -> Bits {
        Bits(vec![0; len.div_ceil(64)])
    }

    /// The `len` bits `flag(0)`, `flag(1)`, ….
    pub(crate) fn from_fn(len: usize, flag: impl Fn(usize) -> bool) -> Bits {
        Bits(
            (0..len.div_ceil(64))
                .map(|w| {
                    (0..64.min(len - 64 * w))
                        .fold(0u64, |word, i| word | (u64::from(flag(64 * w + i)) << i))
                })
                .collect(),
        )
    }

    /// The bits of `flags` (bit i set iff `flags[i] == on`), 64 to a word.
    fn pack(flags: &[u8], on: u8) -> Bits {
        Bits(
            flags
                .chunks(64)
                .map(|chunk| {
                    chunk
                        .iter()
                        .enumerate()
                        .fold(0u64, |word, (i, &f)| word | (u64::from(f == on) << i))
                })
                .collect(),
        )
    }

    #[inline]
    fn get(&self, i: usize) -> bool {
        self.0.get(i / 64).is_some_and(|w| w >> (i % 64) & 1 == 1)
    }

    /// The `len` (≤ 64) bits from bit `start` on, bit `start` lowest; bits past the end read 0.
    #[inline]
    fn word(&self, start: usize, len: usize) -> u64 {
        let (w, b) = (start / 64, start % 64);
        let low = self.0.get(w).map_or(0, |x| x >> b);
        let high = if b == 0 {
            0
        } else {
            self.0.get(w + 1).map_or(0, |x| x << (64 - b))
        };
        let word = low | high;
        if len >= 64 {
            word
        } else {
            word & ((1 << len) - 1)
        }
    }

    /// Calls `clear(c)` for every `c < len` whose bit `start + c` is 0, 64 bits at a time.
    #[inline]
    fn for_each_zero(&self, start: usize, len: usize, mut clear: impl FnMut(usize)) {
        let mut c0 = 0;
        while c0 < len {
            let n = (len - c0).min(64);
            let full = if n == 64 { u64::MAX } else { (1 << n) - 1 };
            let mut zeros = !self.word(start + c0, n) & full;
            while zeros != 0 {
                clear(c0 + zeros.trailing_zeros() as usize);
                zeros &= zeros - 1;
            }
            c0 += 64;
        }
    }

    #[inline]
    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }

    pub(crate) fn bytes(&self) -> usize {
        self.0.capacity() * 8
    }
}

/// Bytes of a bit vector of `len` bits.
fn bits_bytes(len: usize) -> u64 {
    len.div_ceil(64) as u64 * 8
}

#[derive(Debug, Clone)]
enum Form {
    /// Per node (plane · slots + slot): reachable from the start, and reaching the goal.
    Nodes {
        reached: Bits,
        reaches: Bits,
        /// Per source (a · slots + from) of each direction: every allowed target is marked, so
        /// the filter has nothing to clear.
        clean: [Bits; 2],
        slots: usize,
    },
    /// Per window entry of each direction's layout: the move lies on a turn-limited path.
    Pairs { forward: Bits, backward: Bits },
}

/// The marks of a built graph: whether an allowed move lies on a start → goal path (a
/// turn-limited path when the scenario has a turn limit). What they say of a move that is not
/// allowed means nothing (it reads as marked).
#[derive(Debug, Clone)]
pub struct Marks {
    form: Form,
}

impl Marks {
    /// Whether the allowed move from `from` on plane `a` to `to` on plane `a + 1`, the forward
    /// entry at `index` (forward offset of the source plus the position in its window), lies on a
    /// start → goal path.
    #[inline]
    pub fn forward(&self, a: usize, from: usize, to: usize, index: usize) -> bool {
        match &self.form {
            Form::Nodes {
                reached,
                reaches,
                slots,
                ..
            } => reached.get(a * slots + from) && reaches.get((a + 1) * slots + to),
            Form::Pairs { forward, .. } => forward.get(index),
        }
    }

    /// As [`Marks::forward`], for the allowed move from `from` on plane `a + 1` back to `to` on
    /// plane `a`, the backward entry at `index`.
    #[inline]
    pub fn backward(&self, a: usize, from: usize, to: usize, index: usize) -> bool {
        match &self.form {
            Form::Nodes {
                reached,
                reaches,
                slots,
                ..
            } => reached.get(a * slots + to) && reaches.get((a + 1) * slots + from),
            Form::Pairs { backward, .. } => backward.get(index),
        }
    }

    /// Whether every allowed move out of `from` (forward across segment `a`, or backward) is
    /// marked, so that [`Marks::clear_unmarked`] would change nothing: one bit per source
    /// without a turn limit; under one (marks per move) never claimed.
    #[inline]
    pub fn all_marked(&self, forward: bool, a: usize, from: usize) -> bool {
        match &self.form {
            Form::Nodes { clean, slots, .. } => clean[usize::from(!forward)].get(a * slots + from),
            Form::Pairs { .. } => false,
        }
    }

    /// Zeroes the weight of every candidate of the move out of `from` whose move is not marked:
    /// forward (plane `a` → `a + 1`) or backward (`a + 1` → `a`), over the move's `window`
    /// (row-major weights) whose entries start at `offset` of that direction's layout. Row by
    /// row, 64 targets a word, so that a row whose targets are all marked costs one test.
    pub fn clear_unmarked<W: Copy + Default>(
        &self,
        forward: bool,
        (a, from): (usize, usize),
        window: Window,
        nk: usize,
        offset: usize,
        weights: &mut [W],
    ) {
        let zero = W::default();
        let width = (window.k1 - window.k0) as usize;
        match &self.form {
            Form::Nodes {
                reached,
                reaches,
                clean,
                slots,
            } => {
                if clean[usize::from(!forward)].get(a * slots + from) {
                    return;
                }
                // The ant's node and the targets' plane, in the direction it moves.
                let (here, there, target_plane) = if forward {
                    (reached.get(a * slots + from), reaches, a + 1)
                } else {
                    (reaches.get((a + 1) * slots + from), reached, a)
                };
                if !here {
                    weights[..window.area()].fill(zero);
                    return;
                }
                for_each_window_row(window, nk, |position, _, first| {
                    let row = &mut weights[position..position + width];
                    there.for_each_zero(target_plane * slots + first, width, |c| row[c] = zero);
                });
            }
            Form::Pairs {
                forward: f,
                backward: b,
            } => {
                let bits = if forward { f } else { b };
                let area = window.area();
                bits.for_each_zero(offset, area, |c| weights[c] = zero);
            }
        }
    }

    /// Bytes held: two bits per node, or under a turn limit one bit per window entry of each
    /// direction.
    pub fn bytes(&self) -> usize {
        match &self.form {
            Form::Nodes {
                reached,
                reaches,
                clean,
                ..
            } => reached.bytes() + reaches.bytes() + clean[0].bytes() + clean[1].bytes(),
            Form::Pairs { forward, backward } => forward.bytes() + backward.bytes(),
        }
    }
}

/// An upper bound on the bytes [`mark`] allocates while it runs (what it keeps included), for
/// `nodes` nodes of `slots` per plane and window areas `forward_area` and `backward_area`.
pub(crate) fn marks_memory_bytes(
    turn: bool,
    nodes: usize,
    slots: usize,
    forward_area: usize,
    backward_area: usize,
) -> u64 {
    if turn {
        // The marks in each direction's layout, and one junction.
        bits_bytes(forward_area) + bits_bytes(backward_area) + junction_bytes(slots)
    } else {
        // A byte per node for each pass and for the clean sources, then their bits.
        3 * nodes as u64 + 4 * bits_bytes(nodes)
    }
}

/// The marks of a built graph; `turn` is the scenario's turn limit, if any, and `prefixes` the
/// forward entries that have a turn-allowed prefix from the start (the pair programme's entries
/// of finite value; `None` before it has run, when no move is known to have one).
pub(crate) fn mark(g: &Layout<'_>, turn: Option<TurnLimit>, prefixes: Option<&Bits>) -> Marks {
    match (turn, prefixes) {
        (None, _) => node_marks(g),
        (Some(limit), Some(prefixes)) => pair_marks(g, &limit, prefixes),
        (Some(limit), None) => pair_marks(g, &limit, &Bits::new(0)),
    }
}

/// Without a turn limit: nodes reachable from the start (a pass from the first plane on) and
/// nodes that reach the goal (a pass from the last plane back), each a byte-wise pass over the
/// rows of the windows, which the compiler vectorises.
fn node_marks(g: &Layout<'_>) -> Marks {
    let Layout {
        forward: f,
        backward,
        segments,
        slots,
        nk,
        start,
        goal,
        ..
    } = *g;
    let mut clean_bits = [Bits::default(), Bits::default()];
    let mut reached = vec![0u8; (segments + 1) * slots];
    reached[start] = 1;
    for a in 0..segments {
        let (here, next) = reached.split_at_mut((a + 1) * slots);
        let next = &mut next[..slots];
        for from in 0..slots {
            if here[a * slots + from] == 0 {
                continue;
            }
            let source = a * slots + from;
            let (window, mask) = (f.window(source), f.mask(source));
            let width = (window.k1 - window.k0) as usize;
            for_each_window_row(window, nk, |position, _, first| {
                let row = &mut next[first..first + width];
                for (r, &m) in row.iter_mut().zip(&mask[position..position + width]) {
                    *r |= m;
                }
            });
        }
    }
    let mut reaches = vec![0u8; (segments + 1) * slots];
    reaches[segments * slots + goal] = 1;
    for a in (0..segments).rev() {
        let (here, next) = reaches.split_at_mut((a + 1) * slots);
        let next = &next[..slots];
        for (from, out) in here[a * slots..].iter_mut().enumerate() {
            let source = a * slots + from;
            *out = u8::from(reaches_any(f, source, nk, next));
        }
    }
    // A node that is not active is never the end of an allowed move, so its bits are free: set,
    // they let the filter skip it (its weight is 0 already) and test only the real dead ends.
    for (node, &on) in g.active.iter().enumerate() {
        if !on {
            reached[node] = 1;
            reaches[node] = 1;
        }
    }
    let sources = segments * slots;
    let mut clean = vec![0u8; sources];
    for (direction, index) in [f, backward].into_iter().enumerate() {
        for a in 0..segments {
            let (here, targets) = if direction == 0 {
                (
                    &reached[a * slots..],
                    &reaches[(a + 1) * slots..(a + 2) * slots],
                )
            } else {
                (
                    &reaches[(a + 1) * slots..],
                    &reached[a * slots..(a + 1) * slots],
                )
            };
            for (from, &on) in here[..slots].iter().enumerate() {
                let source = a * slots + from;
                clean[source] = u8::from(on == 1 && all_marked(index, source, nk, targets));
            }
        }
        clean_bits[direction] = Bits::pack(&clean, 1);
    }
    Marks {
        form: Form::Nodes {
            reached: Bits::pack(&reached, 1),
            reaches: Bits::pack(&reaches, 1),
            clean: clean_bits,
            slots,
        },
    }
}

/// Whether every allowed target of `source` is set in `targets` (the target plane's flags).
#[inline]
fn all_marked(index: &DirectionIndex, source: usize, nk: usize, targets: &[u8]) -> bool {
    let (window, mask) = (index.window(source), index.mask(source));
    let width = (window.k1 - window.k0) as usize;
    let mut all = true;
    for_each_window_row(window, nk, |position, _, first| {
        // A fold rather than `all`, so that the row is one vectorised pass.
        let missed = mask[position..position + width]
            .iter()
            .zip(&targets[first..first + width])
            .fold(0u8, |acc, (&m, &t)| acc | (m & !t));
        all &= missed & 1 == 0;
    });
    all
}

/// Whether some allowed target of `source` is set in `next` (the target plane's flags).
#[inline]
fn reaches_any(f: &DirectionIndex, source: usize, nk: usize, next: &[u8]) -> bool {
    let (window, mask) = (f.window(source), f.mask(source));
    let width = (window.k1 - window.k0) as usize;
    let mut any = false;
    for_each_window_row(window, nk, |position, _, first| {
        any = any
            || mask[position..position + width]
                .iter()
                .zip(&next[first..first + width])
                .any(|(&m, &r)| m & r != 0);
    });
    any
}

/// Under a turn limit: a move lies on a turn-limited start → goal path iff it has a turn-allowed
/// prefix from the start (`prefixes`, the pair programme's moves of finite value) and a
/// turn-allowed continuation to the goal. One pass from the last plane back, junction by
/// junction, marks a move with a prefix when some marked move out of its head continues it:
/// a continuation of a move with a prefix has a prefix itself, so continuations among the marked
/// moves are all there is to try, and moves without a prefix are never gathered.
fn pair_marks(g: &Layout<'_>, limit: &TurnLimit, prefixes: &Bits) -> Marks {
    let Layout {
        forward: f,
        backward: b,
        segments,
        slots,
        ..
    } = *g;
    // Entries that are not allowed are never weighed, so their bits are free: set, they let the
    // filter skip them and test only the allowed moves that lead nowhere.
    let mut forward = Bits::pack(f.masks(), 0);
    let mut backward = Bits::pack(b.masks(), 0);
    let mut junction = Junction::default();
    for plane in (1..=segments).rev() {
        for mid in 0..slots {
            if b.window((plane - 1) * slots + mid).is_empty() {
                continue;
            }
            let last = plane == segments;
            if !last {
                if f.window(plane * slots + mid).is_empty() {
                    continue;
                }
                junction.gather_outgoing(g, plane, mid, |e| forward.get(e));
                if junction.outgoing.is_empty() {
                    continue;
                }
            }
            junction.gather_incoming(g, plane, mid, |e| prefixes.get(e));
            let mut hint = 0;
            for into in &junction.incoming {
                // Moves into the goal end a path: every one with a prefix is on one.
                if last || any_compatible(limit, into, &junction.outgoing, true, &mut hint) {
                    forward.set(into.entry);
                    backward.set(into.back);
                }
            }
        }
    }
    Marks {
        form: Form::Pairs { forward, backward },
    }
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
        let mut flags = vec![0u8; 130];
        for i in [0, 63, 64, 129] {
            flags[i] = 1;
        }
        let packed = Bits::pack(&flags, 1);
        assert_eq!((0..130).filter(|&i| packed.get(i)).collect::<Vec<_>>(), set);
        assert_eq!(bits_bytes(130), 24);
        let mut zeros = Vec::new();
        bits.for_each_zero(60, 70, |c| zeros.push(60 + c));
        let expected: Vec<usize> = (60..130).filter(|i| ![63, 64, 129].contains(i)).collect();
        assert_eq!(zeros, expected);
        assert_eq!(bits.word(63, 2), 0b11);
        assert_eq!(bits.word(120, 64), 1 << 9);
        let odd = Bits::from_fn(130, |i| i % 63 == 0);
        assert_eq!(
            (0..140).filter(|&i| odd.get(i)).collect::<Vec<_>>(),
            [0, 63, 126]
        );
    }
}
