//! The backward allowed sets: per target node, the sources that may move to it, the forward
//! sets transposed, at build for small graphs and on first request for large ones.

use std::sync::OnceLock;

use super::{DirectionIndex, for_each_window_row, widen_to_rows};
use crate::env::Window;

/// Forward areas up to this many entries have their backward sets transposed at build; larger
/// ones when first asked for.
const EAGER_TRANSPOSE_ENTRIES: usize = 1 << 24;

/// Both directions' allowed sets of a scenario. The backward sets are the forward ones
/// transposed. A large graph makes them when something first asks for them (a two-ended
/// colony, the marks of a pruned run, the pair programme): a build with its exact optimum reads
/// only the forward ones, and the backward masks and exceptions are half of a large seabed's
/// memory. A small one makes them at build, so that the colonies' reads of them are plain loads
/// (a `OnceLock` read is an acquire load, which cost a two-ended colony 3 % more instructions).
#[derive(Debug, Clone)]
pub(crate) struct AllowedSets {
    pub forward: DirectionIndex,
    eager_backward: Option<DirectionIndex>,
    backward: OnceLock<DirectionIndex>,
    /// The backward windows, found at build (one pass over the forward masks; the memory
    /// estimate counts their area), and their total area.
    backward_windows: Vec<Window>,
    backward_area: usize,
    /// Segments, lateral and vertical grid sizes: what the transpose needs besides the masks.
    shape: (usize, usize, usize),
}

impl AllowedSets {
    /// The sets of a build: the forward ones (exceptions indexed) and the backward windows
    /// found from them; the backward sets themselves transposed now if the graph is small.
    /// `shape` is (segments, lateral, vertical grid sizes).
    pub(super) fn new(
        forward: DirectionIndex,
        active: &[bool],
        (segments, ni, nk): (usize, usize, usize),
    ) -> Self {
        let backward_windows = backward_windows(&forward, segments, ni, nk);
        let backward_area = backward_windows.iter().map(Window::area).sum();
        let mut sets = AllowedSets {
            forward,
            eager_backward: None,
            backward: OnceLock::new(),
            backward_windows,
            backward_area,
            shape: (segments, ni, nk),
        };
        if sets.forward.total_area() <= EAGER_TRANSPOSE_ENTRIES {
            let windows = std::mem::take(&mut sets.backward_windows);
            let mut backward = transpose(&sets.forward, windows, segments, ni, nk);
            backward.index_exceptions(active, ni * nk, nk, 0);
            sets.eager_backward = Some(backward);
        }
        sets
    }

    /// The backward sets, transposed from the forward ones at build or on the first call.
    /// `active` is the scenario's node activity, the one the sets were built with.
    #[inline]
    pub fn backward(&self, active: &[bool]) -> &DirectionIndex {
        match &self.eager_backward {
            Some(backward) => backward,
            None => self.lazy_backward(active),
        }
    }

    #[cold]
    #[inline(never)]
    fn lazy_backward(&self, active: &[bool]) -> &DirectionIndex {
        self.backward.get_or_init(|| {
            let (segments, ni, nk) = self.shape;
            let mut backward = transpose(
                &self.forward,
                self.backward_windows.clone(),
                segments,
                ni,
                nk,
            );
            backward.index_exceptions(active, ni * nk, nk, 0);
            backward
        })
    }

    /// Bytes the backward side holds: its windows, and its tables once transposed.
    pub fn backward_heap_bytes(&self) -> usize {
        self.backward_windows.capacity() * std::mem::size_of::<Window>()
            + self
                .eager_backward
                .as_ref()
                .map_or(0, DirectionIndex::heap_bytes)
            + self.backward.get().map_or(0, DirectionIndex::heap_bytes)
    }

    pub fn backward_area(&self) -> usize {
        self.backward_area
    }
}

/// The backward windows: per target of a forward move, the bounding box of the sources that
/// may move to it, widened as [`widen_to_rows`] says (empty where none may).
fn backward_windows(
    forward: &DirectionIndex,
    segments: usize,
    ni: usize,
    nk: usize,
) -> Vec<Window> {
    let slots = ni * nk;
    let sources = segments * slots;
    let mut boxes = vec![
        Window {
            i0: u16::MAX,
            i1: 0,
            k0: u16::MAX,
            k1: 0,
        };
        sources
    ];
    for a in 0..segments {
        for from in 0..slots {
            let source = a * slots + from;
            let w = forward.windows[source];
            if w.is_empty() {
                continue;
            }
            let mask = forward.mask(source);
            let (fi, fk) = ((from / nk) as u16, (from % nk) as u16);
            let width = (w.k1 - w.k0) as usize;
            // Row by row over slices, so that the inner loop has no index to check.
            for_each_window_row(w, nk, |position, _, row_start| {
                let targets = &mut boxes[a * slots + row_start..][..width];
                for (b, &allowed) in targets.iter_mut().zip(&mask[position..position + width]) {
                    if allowed == 1 {
                        b.i0 = b.i0.min(fi);
                        b.i1 = b.i1.max(fi + 1);
                        b.k0 = b.k0.min(fk);
                        b.k1 = b.k1.max(fk + 1);
                    }
                }
            });
        }
    }
    for b in &mut boxes {
        *b = if b.i1 == 0 {
            Window::default()
        } else {
            widen_to_rows(*b, nk)
        };
    }
    boxes
}

/// The backward sets: `to` on plane a + 1 may move to `from` on plane a iff the forward move
/// `from` → `to` is allowed; `windows` are [`backward_windows`].
fn transpose(
    forward: &DirectionIndex,
    windows: Vec<Window>,
    segments: usize,
    ni: usize,
    nk: usize,
) -> DirectionIndex {
    let slots = ni * nk;
    let sources = segments * slots;
    let mut backward = DirectionIndex {
        windows,
        start: Vec::with_capacity(sources + 1),
        ..DirectionIndex::default()
    };
    let mut total = 0;
    for w in &backward.windows {
        backward.start.push(total);
        total += w.area();
    }
    backward.start.push(total);
    backward.mask = vec![0; total];
    for a in 0..segments {
        for from in 0..slots {
            let source = a * slots + from;
            let w = forward.windows[source];
            if w.is_empty() {
                continue;
            }
            let (fi, fk) = (from / nk, from % nk);
            let mask = forward.mask(source);
            let width = (w.k1 - w.k0) as usize;
            // Row by row over slices of the targets' windows and offsets (no index to check).
            for_each_window_row(w, nk, |position, _, row_start| {
                let back = a * slots + row_start;
                let windows = &backward.windows[back..][..width];
                let starts = &backward.start[back..][..width];
                let row = &mask[position..position + width];
                for ((bw, &start), &allowed) in windows.iter().zip(starts).zip(row) {
                    if allowed == 1 {
                        let back_width = (bw.k1 - bw.k0) as usize;
                        let inside = (fi - bw.i0 as usize) * back_width + (fk - bw.k0 as usize);
                        backward.mask[start + inside] = 1;
                    }
                }
            });
        }
    }
    backward
}
