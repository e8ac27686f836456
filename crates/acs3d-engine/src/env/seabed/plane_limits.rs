//! The candidate windows and vehicle-limit verdicts of one plane's sources, computed once and
//! shared by every segment with the same forward step.
//!
//! On a table seabed the window of a source and the limit test of a move depend on the source's
//! and the target's grid indices and on the forward step only, not on the plane: a seabed of 201
//! planes used to compute the same 10 000 windows and the same limit verdicts 200 times (a quarter
//! and a seventh of its build). The heading and pitch limits leave, in each row of a window, one
//! interval of levels around the source's (|dz| grows away from the source's level), so a row is
//! kept as that interval.

use crate::env::{Window, lattice_candidate_window, limits::PreparedLimits};

/// Above this many window rows in a plane (4 bytes each) the table is not kept and every segment
/// computes its windows and verdicts itself.
const MAX_ROWS: usize = 1 << 24;

/// The table of one forward step, by source slot (i·nk + k).
#[derive(Debug)]
pub(super) struct PlaneLimits {
    /// The forward step's bits and the step limit the table was made for: with the axes, all a
    /// window and a limit verdict depend on.
    dx_bits: u64,
    step_limit: Option<usize>,
    windows: Vec<Window>,
    /// Where each slot's rows start in `rows` (one entry more than slots).
    row_start: Vec<u32>,
    /// Per row of a window: the levels [lo, hi) the limits allow (lo = hi: none).
    rows: Vec<(u16, u16)>,
}

/// What the table is made from: a seabed's axes, its forward step and its rules.
pub(super) struct Lattice<'a> {
    pub lateral: &'a [f64],
    pub vertical: &'a [f64],
    pub dx: f64,
    pub step_limit: Option<usize>,
    pub limits: &'a PreparedLimits,
}

impl PlaneLimits {
    /// The windows and the allowed interval of every row, from `allows(from, to)`, the exact
    /// per-target test. `None` if a row's allowed levels are not one interval (the per-target test
    /// is kept then) or the table would pass [`MAX_ROWS`].
    pub(super) fn new(
        lattice: &Lattice<'_>,
        allows: impl Fn((usize, usize), (usize, usize)) -> bool,
    ) -> Option<Self> {
        let (ni, nk) = (lattice.lateral.len(), lattice.vertical.len());
        let slots = ni * nk;
        let mut table = PlaneLimits {
            dx_bits: lattice.dx.to_bits(),
            step_limit: lattice.step_limit,
            windows: Vec::with_capacity(slots),
            row_start: Vec::with_capacity(slots + 1),
            rows: Vec::new(),
        };
        for slot in 0..slots {
            let from = (slot / nk, slot % nk);
            let w = lattice_candidate_window(
                lattice.lateral,
                lattice.vertical,
                from,
                lattice.dx,
                lattice.step_limit,
                lattice.limits,
            );
            table.windows.push(w);
            table.row_start.push(u32::try_from(table.rows.len()).ok()?);
            if w.is_empty() {
                continue;
            }
            if table.rows.len() + (w.i1 - w.i0) as usize > MAX_ROWS {
                return None;
            }
            for ti in w.i0..w.i1 {
                let allowed = |tk: u16| allows(from, (ti as usize, tk as usize));
                let Some(lo) = (w.k0..w.k1).find(|&tk| allowed(tk)) else {
                    table.rows.push((w.k1, w.k1));
                    continue;
                };
                let hi = (lo..w.k1)
                    .rev()
                    .find(|&tk| allowed(tk))
                    .map_or(lo, |tk| tk + 1);
                if !(lo..hi).all(allowed) {
                    return None;
                }
                table.rows.push((lo, hi));
            }
        }
        table.row_start.push(u32::try_from(table.rows.len()).ok()?);
        Some(table)
    }

    /// Whether the table holds the segments of forward step `dx` under `step_limit`.
    pub(super) fn serves(&self, dx: f64, step_limit: Option<usize>) -> bool {
        self.dx_bits == dx.to_bits() && self.step_limit == step_limit
    }

    pub(super) fn window(&self, slot: usize) -> Window {
        self.windows[slot]
    }

    /// The allowed level intervals of the rows of `slot`'s window, in row order.
    pub(super) fn rows(&self, slot: usize) -> &[(u16, u16)] {
        &self.rows[self.row_start[slot] as usize..self.row_start[slot + 1] as usize]
    }
}
