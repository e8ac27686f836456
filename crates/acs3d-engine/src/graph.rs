//! Windowed allowed sets: per source node a window (bounding box of its allowed targets) and a
//! byte mask inside it, for both directions; work and memory grow with the windows, not nodes².
//! The backward side (the transpose, made at build or on demand) is in `graph/backward.rs`; the
//! memory estimate is the next piece to move out (`graph/estimate.rs`) when this file grows.

use thiserror::Error;

use crate::budget::{BYTES_PER_ENTRY, BYTES_PER_NODE, BudgetError, RECENT_ETA_ROWS};
use crate::env::{Environment, Window};

mod backward;

pub(crate) use backward::AllowedSets;

/// What the layered graph refuses: a grid it cannot index or a scenario above the memory limit
/// (the budget's refusals), or a build its observer cancelled.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraphError {
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// The build's observer asked it to stop ([`BuildProgress::cancelled`]).
    #[error("the build of scenario {scenario} was cancelled")]
    Cancelled { scenario: String },
}

/// Watches a long scenario build; the engine calls it and does no I/O itself.
pub trait BuildProgress {
    /// `done` of `total` plane pairs have their allowed sets.
    fn advance(&self, done: usize, total: usize);

    /// Whether the build should stop (the user interrupted it), asked after each plane pair: the
    /// build then returns [`GraphError::Cancelled`] instead of running to its end.
    fn cancelled(&self) -> bool {
        false
    }
}

/// Options of a scenario build.
#[derive(Clone, Copy)]
pub struct BuildOptions<'a> {
    /// Refuse a scenario whose build plus one run is estimated to need more than this.
    pub max_memory_bytes: u64,
    pub progress: Option<&'a dyn BuildProgress>,
}

/// The default memory limit of a build: 4 GiB.
pub const DEFAULT_MAX_MEMORY_BYTES: u64 = 4 << 30;

impl Default for BuildOptions<'_> {
    fn default() -> Self {
        BuildOptions {
            max_memory_bytes: DEFAULT_MAX_MEMORY_BYTES,
            progress: None,
        }
    }
}

impl std::fmt::Debug for BuildOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BuildOptions")
            .field("max_memory_bytes", &self.max_memory_bytes)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// A colony weighs a window whose allowed targets span more than half the vertical range as whole
/// rows, so that the window is one contiguous run of slots.
#[inline]
pub(crate) fn widen_to_rows(mut w: Window, nk: usize) -> Window {
    if 2 * (w.k1 - w.k0) as usize > nk {
        w.k0 = 0;
        w.k1 = nk as u16;
    }
    w
}

/// Visits the rows of a window in the row-major order colonies weigh them: for each row, the
/// position of its first candidate in the window, its index i and the slot of its first candidate
/// (each row holds `window.k1 - window.k0` consecutive slots). The one window iteration of the
/// crate: [`for_each_in_window`] visits single candidates with it, and the weighing loops take
/// whole rows so that each row is one contiguous run.
#[inline(always)]
pub fn for_each_window_row(window: Window, nk: usize, mut f: impl FnMut(usize, usize, usize)) {
    let width = (window.k1 - window.k0) as usize;
    let mut position = 0;
    for i in window.i0 as usize..window.i1 as usize {
        f(position, i, i * nk + window.k0 as usize);
        position += width;
    }
}

/// Visits every target slot of a window in the row-major order colonies weigh them, with its
/// position in the window.
#[inline]
pub fn for_each_in_window(window: Window, nk: usize, mut f: impl FnMut(usize, usize)) {
    let width = (window.k1 - window.k0) as usize;
    for_each_window_row(window, nk, |first, _, row_start| {
        for c in 0..width {
            f(first + c, row_start + c);
        }
    });
}

/// Asks the CPU to bring `value`'s cache line in: a hint with no effect on any result, issued
/// for the next ant's per-source records while the current ant weighs its window, so that the
/// (otherwise random) misses on them overlap with work.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing the program sees and cannot fault; the address is that
    // of a live reference.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            (value as *const T).cast::<i8>(),
        );
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

/// Above one exception per this many candidates a colony masks instead of zeroing, so longer
/// exception lists are not kept.
pub const EXCEPTIONS_PER_MASK: usize = 16;

/// Per source node, for one direction: its window, its mask inside the window (row-major,
/// 1 = allowed), and the active targets inside the window that are nevertheless not allowed.
#[derive(Debug, Clone, Default)]
pub(crate) struct DirectionIndex {
    windows: Vec<Window>,
    /// Offset of each source's mask in `mask`; also the layout of per-edge colony state.
    start: Vec<usize>,
    mask: Vec<u8>,
    exception_start: Vec<usize>,
    exception_slots: Vec<u32>,
    /// Sources with more exceptions than [`EXCEPTIONS_PER_MASK`] allows (none kept).
    many_exceptions: Vec<bool>,
}

impl DirectionIndex {
    #[inline]
    pub fn window(&self, source: usize) -> Window {
        self.windows[source]
    }

    #[inline]
    pub fn offset(&self, source: usize) -> usize {
        self.start[source]
    }

    #[inline]
    pub fn mask(&self, source: usize) -> &[u8] {
        &self.mask[self.start[source]..self.start[source + 1]]
    }

    /// Prefetches `source`'s window, mask offsets and exception range ([`prefetch`]).
    #[inline(always)]
    pub fn prefetch(&self, source: usize) {
        prefetch(&self.windows[source]);
        prefetch(&self.start[source]);
        prefetch(&self.exception_start[source]);
        prefetch(&self.many_exceptions[source]);
    }

    /// Every source's mask, one after the other (the layout of [`DirectionIndex::offset`]).
    #[inline]
    pub fn masks(&self) -> &[u8] {
        &self.mask
    }

    /// Bytes its tables hold (their capacities).
    pub fn heap_bytes(&self) -> usize {
        self.windows.capacity() * std::mem::size_of::<Window>()
            + (self.start.capacity() + self.exception_start.capacity()) * 8
            + self.mask.capacity()
            + self.exception_slots.capacity() * 4
            + self.many_exceptions.capacity()
    }

    pub fn total_area(&self) -> usize {
        self.mask.len()
    }

    /// `None` when there are too many to be worth zeroing one by one.
    #[inline]
    pub fn exceptions(&self, source: usize) -> Option<&[u32]> {
        if self.many_exceptions[source] {
            None
        } else {
            Some(
                &self.exception_slots
                    [self.exception_start[source]..self.exception_start[source + 1]],
            )
        }
    }

    /// Fills the exception lists once windows and masks are final.
    fn index_exceptions(&mut self, active: &[bool], slots: usize, nk: usize, target_shift: usize) {
        let sources = self.windows.len();
        self.exception_start = Vec::with_capacity(sources + 1);
        self.many_exceptions = vec![false; sources];
        for source in 0..sources {
            self.exception_start.push(self.exception_slots.len());
            let w = self.windows[source];
            if w.is_empty() {
                continue;
            }
            let target_plane = source / slots + target_shift;
            let first = self.exception_slots.len();
            let (mask_start, area) = (self.start[source], w.area());
            let mask = &self.mask[mask_start..mask_start + area];
            let width = (w.k1 - w.k0) as usize;
            let target_active = &active[target_plane * slots..(target_plane + 1) * slots];
            let count = |mask: &[u8], active: &[bool]| -> usize {
                mask.iter()
                    .zip(active)
                    .map(|(&m, &on)| usize::from(m == 0 && on))
                    .sum()
            };
            // A whole-row window is one run of slots: one vectorisable pass over mask and
            // activity; other windows row by row.
            let whole_rows = width == nk;
            let run_start = w.i0 as usize * nk;
            let exceptions = if whole_rows {
                count(mask, &target_active[run_start..run_start + area])
            } else {
                let mut exceptions = 0;
                for_each_window_row(w, nk, |position, _, row_start| {
                    exceptions += count(
                        &mask[position..position + width],
                        &target_active[row_start..row_start + width],
                    );
                });
                exceptions
            };
            if exceptions * EXCEPTIONS_PER_MASK > area {
                self.many_exceptions[source] = true;
                continue;
            }
            if exceptions > 0 && whole_rows {
                let run = mask.iter().zip(&target_active[run_start..run_start + area]);
                for (position, (&m, &on)) in run.enumerate() {
                    if m == 0 && on {
                        self.exception_slots.push((run_start + position) as u32);
                    }
                }
            } else if exceptions > 0 {
                for_each_in_window(w, nk, |position, to| {
                    if mask[position] == 0 && target_active[to] {
                        self.exception_slots.push(to as u32);
                    }
                });
            }
            debug_assert_eq!(self.exception_slots.len() - first, exceptions);
        }
        self.exception_start.push(self.exception_slots.len());
    }
}

/// An upper bound on the memory a build plus one run needs, from the candidate windows alone
/// (before anything large is allocated), plus the environment's own data
/// ([`Environment::data_bytes`]: a current field), and the total candidate-window area.
///
/// The count stops once it passes `limit` (the build is refused then, and counting every window
/// of 200 million nodes once took 150 s before the refusal). The figure returned is then not the
/// count so far, which grew with the limit ("needs 301.1 MiB" under 300 MiB, "603.9" under 600),
/// but the whole scenario's, a function of the scenario alone: the first and last segments
/// counted, the others extrapolated from [`SAMPLED_SEGMENTS`] spread evenly between them (never
/// below what was counted exactly).
pub(crate) fn estimate_memory(env: &dyn Environment, active: &[bool], limit: u64) -> (u64, u64) {
    let (ni, nk) = env.grid();
    let slots = ni * nk;
    let segments = env.planes() - 1;
    let nodes = (env.planes() * slots) as u64;
    let recent_rows = (RECENT_ETA_ROWS * slots * 4) as u64;
    let fixed = nodes * BYTES_PER_NODE + recent_rows;
    let total = |entries: u64| {
        entries
            .saturating_mul(BYTES_PER_ENTRY)
            .saturating_add(fixed)
            .saturating_add(env.data_bytes())
    };
    let segment_entries = |a: usize| -> u64 {
        let mut entries = 0u64;
        for from in 0..slots {
            if !active[a * slots + from] {
                continue;
            }
            let w = env.candidate_window(a, (from / nk, from % nk));
            if !w.is_empty() {
                entries += widen_to_rows(w, nk).area() as u64;
            }
        }
        entries
    };
    let mut entries = 0u64;
    for a in 0..segments {
        if fixed.saturating_add(entries.saturating_mul(BYTES_PER_ENTRY)) > limit {
            let whole = sampled_entries(segments, &segment_entries).max(entries);
            return (total(whole), whole);
        }
        entries += segment_entries(a);
    }
    (total(entries), entries)
}

/// Interior segments the refused estimate counts to extrapolate the rest ([`estimate_memory`]).
const SAMPLED_SEGMENTS: usize = 32;

/// The candidate entries of all `segments`: the first and the last counted (a start and a goal
/// make them unlike the others), the interior ones extrapolated from [`SAMPLED_SEGMENTS`] of them
/// spread evenly, or all counted when there are no more.
fn sampled_entries(segments: usize, count: &dyn Fn(usize) -> u64) -> u64 {
    if segments <= SAMPLED_SEGMENTS + 2 {
        return (0..segments).map(count).sum();
    }
    let interior = segments - 2;
    let sampled: u64 = (0..SAMPLED_SEGMENTS)
        .map(|j| count(1 + j * interior / SAMPLED_SEGMENTS))
        .sum();
    let extrapolated = (sampled as f64 * interior as f64 / SAMPLED_SEGMENTS as f64).ceil() as u64;
    count(0) + count(segments - 1) + extrapolated
}

/// Builds the allowed sets: per active source, the environment's verdict on every target of its
/// candidate window; the window kept is the bounding box of the allowed targets (widened to whole
/// rows past half the vertical range), so every colony weighs exactly the candidates it always has.
pub(crate) fn build(
    env: &dyn Environment,
    active: &[bool],
    progress: Option<&dyn BuildProgress>,
) -> Result<AllowedSets, Cancelled> {
    let (ni, nk) = env.grid();
    let slots = ni * nk;
    let segments = env.planes() - 1;
    let sources = segments * slots;
    let mut forward = DirectionIndex {
        windows: vec![Window::default(); sources],
        start: Vec::with_capacity(sources + 1),
        ..DirectionIndex::default()
    };
    let mut verdicts = Vec::new();
    for a in 0..segments {
        let target_free = &active[(a + 1) * slots..(a + 2) * slots];
        for from in 0..slots {
            forward.start.push(forward.mask.len());
            if !active[a * slots + from] {
                continue;
            }
            let (fi, fk) = (from / nk, from % nk);
            let candidates = env.candidate_window(a, (fi, fk));
            if candidates.is_empty() {
                continue;
            }
            env.allowed_targets(a, (fi, fk), candidates, target_free, &mut verdicts);
            let mut w = Window {
                i0: u16::MAX,
                i1: 0,
                k0: u16::MAX,
                k1: 0,
            };
            let candidate_width = (candidates.k1 - candidates.k0) as usize;
            for_each_window_row(candidates, nk, |position, ti, _| {
                let row = &verdicts[position..position + candidate_width];
                // The first and last allowed levels of the row bound the box; no per-target division.
                if let Some(first) = row.iter().position(|&v| v == 1) {
                    let last = row.iter().rposition(|&v| v == 1).unwrap_or(first);
                    let ti = ti as u16;
                    w.i0 = w.i0.min(ti);
                    w.i1 = w.i1.max(ti + 1);
                    w.k0 = w.k0.min(candidates.k0 + first as u16);
                    w.k1 = w.k1.max(candidates.k0 + last as u16 + 1);
                }
            });
            if w.i1 == 0 {
                continue;
            }
            let w = widen_to_rows(w, nk);
            forward.windows[a * slots + from] = w;
            let base = forward.mask.len();
            forward.mask.resize(base + w.area(), 0);
            let width = (w.k1 - w.k0) as usize;
            for_each_window_row(candidates, nk, |position, ti, _| {
                if ti < w.i0 as usize || ti >= w.i1 as usize {
                    return;
                }
                let row = &verdicts[position..position + candidate_width];
                let inside = base + (ti - w.i0 as usize) * width;
                // Allowed levels lie inside the box and inside the candidates: the row's part in
                // both is copied as one run (the rest of the box stays 0).
                let (lo, hi) = (w.k0.max(candidates.k0), w.k1.min(candidates.k1));
                if lo >= hi {
                    return;
                }
                let (lo, hi) = (lo as usize, hi as usize);
                let from_row = &row[lo - candidates.k0 as usize..hi - candidates.k0 as usize];
                let into = &mut forward.mask[inside + lo - w.k0 as usize..][..hi - lo];
                for (m, &verdict) in into.iter_mut().zip(from_row) {
                    *m = u8::from(verdict == 1);
                }
            });
        }
        if let Some(p) = progress {
            p.advance(a + 1, segments);
            if p.cancelled() {
                return Err(Cancelled);
            }
        }
    }
    forward.start.push(forward.mask.len());
    forward.index_exceptions(active, slots, nk, 1);
    Ok(AllowedSets::new(forward, active, (segments, ni, nk)))
}

/// The observer of [`build`] asked it to stop.
#[derive(Debug)]
pub(crate) struct Cancelled;

/// Position of `to` inside `window` (row-major), if it lies inside.
#[inline]
pub fn position_in(window: Window, nk: usize, to: usize) -> Option<usize> {
    let (ti, tk) = (to / nk, to % nk);
    if ti < window.i0 as usize
        || ti >= window.i1 as usize
        || tk < window.k0 as usize
        || tk >= window.k1 as usize
    {
        return None;
    }
    Some((ti - window.i0 as usize) * (window.k1 - window.k0) as usize + (tk - window.k0 as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_rows_and_candidates_are_visited_in_row_major_order() {
        let window = Window {
            i0: 1,
            i1: 3,
            k0: 2,
            k1: 5,
        };
        let nk = 6;
        let mut rows = Vec::new();
        for_each_window_row(window, nk, |position, i, first| {
            rows.push((position, i, first))
        });
        assert_eq!(rows, [(0, 1, 8), (3, 2, 14)]);
        let mut candidates = Vec::new();
        for_each_in_window(window, nk, |position, to| candidates.push((position, to)));
        let expected: Vec<(usize, usize)> =
            [8, 9, 10, 14, 15, 16].into_iter().enumerate().collect();
        assert_eq!(candidates, expected);
        assert_eq!(position_in(window, nk, 15), Some(4));
        assert_eq!(position_in(window, nk, 11), None);
    }
}
