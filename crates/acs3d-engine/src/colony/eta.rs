//! The η^β cache of the ACS: by grid offset when η depends on the offset only (segment heuristic
//! on a uniform grid), else per source window. Rows of η^β are recomputed only when β changes:
//! for the segment heuristic off uniform grids with `powf` per candidate as it always was, for
//! the goal heuristic with steady β as 2^(−β·log2 cost) over the whole window in vector loops
//! (`powers.rs`). While β follows the schedule (it changes every iteration) a goal-heuristic
//! source instead has β-independent exponents, filled once per source and scenario and shared by
//! every run on it ([`SharedExponents`]), raised to the β in force into a small set of recent
//! rows shared by the ants of a step.

use super::Heuristic;
use super::exponents::{ExponentRow, SharedExponents};
use super::kernels::{Move, Weight, pow};
use super::powers::{exp2, exponents_of_costs, powers_of_exponents, powers_of_inverse};
use crate::budget::RECENT_ETA_ROWS;
use crate::graph::{for_each_in_window, for_each_window_row};
use crate::model::Scenario;

/// The cost behind η for a move (eq. (3.3), or the goal-aware option); `from` and `to` in the
/// ant's direction.
#[inline]
fn heuristic_cost(
    sc: &Scenario,
    heuristic: Heuristic,
    forward: bool,
    a: usize,
    from: usize,
    to: usize,
) -> f64 {
    let segment = if forward {
        sc.edge_cost(a, from, to)
    } else {
        sc.edge_cost(a, to, from)
    };
    match heuristic {
        Heuristic::Segment => segment,
        Heuristic::Goal if forward => {
            segment + sc.rest_cost(a + 1, to, sc.segments(), sc.goal_slot())
        }
        Heuristic::Goal => segment + sc.rest_cost(a, to, 0, sc.start_slot()),
    }
}

/// η for a move: 1 / cost ([`heuristic_cost`]).
#[inline]
pub(super) fn eta(
    sc: &Scenario,
    heuristic: Heuristic,
    forward: bool,
    a: usize,
    from: usize,
    to: usize,
) -> f64 {
    1.0 / heuristic_cost(sc, heuristic, forward, a, from, to).max(f64::MIN_POSITIVE)
}

/// Where per-source rows of η^β come from when the offset table does not apply.
enum RowSource {
    /// `powf(eta(..), β)` per candidate (the segment heuristic off uniform grids).
    Powf,
    /// exp2(−β·log2 cost) over each window row at once (the goal heuristic), or the exponents
    /// of that cost ([`exponents_of_costs`]) while β follows the schedule, with the cost
    /// L(from, to) + D(to): L from the offset table on uniform grids (else per candidate), D
    /// the distance of the target to the goal (forward ants) or to the start (backward ants).
    Goal {
        to_goal: Vec<f64>,
        to_start: Vec<f64>,
        /// One window's costs, overwritten with the exponents −β·log2 cost.
        costs: Vec<f64>,
    },
}

/// Where the η^β of a move's window are: at a position of the per-source rows, or (goal
/// heuristic while β follows the schedule, when those rows hold exponents) of the recent rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum EtaRow {
    Source(usize),
    Recent(usize),
}

/// Rows of η^β kept for the β in force while the per-source rows hold exponents, direct-mapped
/// by source: the ants of one step often leave from the same few sources, and a row is raised
/// to β once for all of them.
const RECENT_ROWS: usize = RECENT_ETA_ROWS;

pub(super) struct EtaCache<'a> {
    heuristic: Heuristic,
    /// Segment lengths by grid offset, when η^β depends on the offset only.
    offset_lengths: Option<&'a [f64]>,
    /// η^β by grid offset for the β in force (`table_beta`).
    table: Vec<Weight>,
    /// ln of the offset lengths, so that a new β costs one exp per offset.
    log_lengths: Vec<f64>,
    /// The same values laid out per source vertical index fk as [fk][Δi][tk], so that a window
    /// spanning whole rows reads η^β as one contiguous run (one flat loop per step).
    by_source_k: Vec<Weight>,
    table_beta: f64,
    /// η^β per source window when it is not a function of the offset (goal heuristic, segment
    /// heuristic off uniform grids): rows laid out in window order, found through `sources`
    /// by (direction, plane, source).
    row_source: RowSource,
    rows: Vec<Weight>,
    sources: Vec<SourceRow<'a>>,
    /// The scenario's goal-heuristic exponents (shared by every run on it).
    shared: &'a SharedExponents,
    /// Whether β stays as it is for the rest of the run (constant β, or the schedule past t):
    /// then goal-heuristic rows hold η^β, else the recent rows are raised from exponents.
    steady: bool,
    /// [`RECENT_ROWS`] rows of `recent_area` η^β each, tagged by (source, β).
    recent: Vec<Weight>,
    recent_tags: Vec<(usize, f64)>,
    recent_area: usize,
}

impl<'a> EtaCache<'a> {
    pub(super) fn new(
        sc: &'a Scenario,
        shared: &'a SharedExponents,
        heuristic: Heuristic,
    ) -> EtaCache<'a> {
        let offset_lengths = match heuristic {
            Heuristic::Segment => sc.offset_lengths(),
            Heuristic::Goal => None,
        };
        let (ni, nk) = sc.grid();
        let mut cache = EtaCache {
            heuristic,
            offset_lengths,
            table: vec![0.0; offset_lengths.map_or(0, <[f64]>::len)],
            log_lengths: offset_lengths
                .map_or_else(Vec::new, |lengths| lengths.iter().map(|l| l.ln()).collect()),
            by_source_k: vec![0.0; offset_lengths.map_or(0, |_| nk * (2 * ni - 1) * nk)],
            table_beta: f64::NAN,
            row_source: match heuristic {
                Heuristic::Segment => RowSource::Powf,
                Heuristic::Goal => {
                    let nodes = 0..sc.planes() * sc.slots();
                    let slots = sc.slots();
                    let (segments, goal, start) = (sc.segments(), sc.goal_slot(), sc.start_slot());
                    RowSource::Goal {
                        to_goal: nodes
                            .clone()
                            .map(|node| sc.rest_cost(node / slots, node % slots, segments, goal))
                            .collect(),
                        to_start: nodes
                            .map(|node| sc.rest_cost(node / slots, node % slots, 0, start))
                            .collect(),
                        costs: vec![0.0; slots],
                    }
                }
            },
            rows: Vec::new(),
            sources: Vec::new(),
            shared,
            steady: true,
            recent: Vec::new(),
            recent_tags: Vec::new(),
            recent_area: 0,
        };
        if offset_lengths.is_none() {
            let (segments, slots) = (sc.segments(), sc.slots());
            let mut sources = Vec::with_capacity(2 * segments * slots);
            let (mut total, mut largest) = (0, 0);
            for forward in [true, false] {
                for a in 0..segments {
                    for from in 0..slots {
                        sources.push(SourceRow {
                            start: total,
                            beta: f64::NAN,
                            reference: 0.0,
                            exponents: None,
                        });
                        let area = if forward {
                            sc.forward_window(a, from).area()
                        } else {
                            sc.backward_window(a, from).area()
                        };
                        total += area;
                        largest = largest.max(area);
                    }
                }
            }
            cache.rows = vec![0.0; total];
            cache.sources = sources;
            if heuristic == Heuristic::Goal {
                cache.recent_area = largest;
                cache.recent = vec![0.0; RECENT_ROWS * cache.recent_area];
                cache.recent_tags = vec![(usize::MAX, f64::NAN); RECENT_ROWS];
            }
        }
        cache
    }

    /// Whether η^β is read from the offset table (else from the per-source rows).
    #[inline]
    pub(super) fn by_offset(&self) -> bool {
        self.offset_lengths.is_some()
    }

    /// Brings the offset table to β (nothing to do for per-source rows, which refresh lazily);
    /// `steady`: β stays at this value for the rest of the run.
    pub(super) fn refresh(&mut self, sc: &Scenario, beta: f64, steady: bool) {
        self.steady = steady;
        if let Some(lengths) = self.offset_lengths
            && beta != self.table_beta
        {
            let exact = beta == 1.0 || beta == 2.0;
            for ((value, &length), &log_length) in
                self.table.iter_mut().zip(lengths).zip(&self.log_lengths)
            {
                // (1/L)^β = exp(−β·ln L): one exp per offset while β follows the schedule.
                *value = if length <= 0.0 {
                    0.0
                } else if exact {
                    pow(1.0 / length, beta) as Weight
                } else {
                    (-beta * log_length).exp() as Weight
                };
            }
            let (ni, nk) = sc.grid();
            let offsets_per_row = 2 * nk - 1;
            let mut out = 0;
            for fk in 0..nk {
                for di in 0..(2 * ni - 1) {
                    let row = &self.table[di * offsets_per_row + (nk - 1 - fk)..][..nk];
                    self.by_source_k[out..out + nk].copy_from_slice(row);
                    out += nk;
                }
            }
            self.table_beta = beta;
        }
    }

    /// η^β of `len` slots from whole row `i0` on, seen from grid index (fi, fk) (offset table).
    #[inline]
    pub(super) fn whole_rows(
        &self,
        sc: &Scenario,
        (fi, fk): (usize, usize),
        i0: usize,
        len: usize,
    ) -> &[Weight] {
        let (ni, nk) = sc.grid();
        let start = (fk * (2 * ni - 1) + (i0 + ni - 1 - fi)) * nk;
        &self.by_source_k[start..start + len]
    }

    /// η^β of the slots (i, k0..k0 + width) seen from grid index (fi, fk) (offset table).
    #[inline]
    pub(super) fn offset_row(
        &self,
        sc: &Scenario,
        (fi, fk): (usize, usize),
        i: usize,
        k0: usize,
        width: usize,
    ) -> &[Weight] {
        let (ni, nk) = sc.grid();
        let start = (i + ni - 1 - fi) * (2 * nk - 1) + (k0 + nk - 1 - fk);
        &self.table[start..start + width]
    }

    /// η^β of `len` entries of a row, `offset` positions into it (see [`EtaCache::source_row`]).
    #[inline]
    pub(super) fn row_entries(&self, row: EtaRow, offset: usize, len: usize) -> &[Weight] {
        match row {
            EtaRow::Source(start) => &self.rows[start + offset..][..len],
            EtaRow::Recent(start) => &self.recent[start + offset..][..len],
        }
    }

    /// Prefetches the per-source record a move from `from` reads first.
    #[inline(always)]
    pub(super) fn prefetch(&self, sc: &Scenario, forward: bool, a: usize, from: usize) {
        let source = (usize::from(!forward) * sc.segments() + a) * sc.slots() + from;
        if let Some(record) = self.sources.get(source) {
            crate::graph::prefetch(record);
        }
    }

    /// Where η^β of `mv`'s window is, (re)computed when needed. Rows of η^β are recomputed
    /// when β has changed since they were last used (log2 and exp2 of the goal heuristic, or one
    /// `powf`, per candidate of the source). While β follows the schedule, goal-heuristic
    /// sources use exponents instead (log2 and a reference, once per source and scenario, in
    /// [`SharedExponents`]), raised to β (one single-precision exp2 per candidate) into the
    /// recent row of the source unless it holds them for this β already; once β is steady, the
    /// exponents of a source first seen on the schedule are raised to β into its row, once.
    pub(super) fn source_row(&mut self, sc: &'a Scenario, mv: &Move, beta: f64) -> EtaRow {
        let Move {
            forward,
            a,
            from,
            window,
            mask,
        } = *mv;
        let source = (usize::from(!forward) * sc.segments() + a) * sc.slots() + from;
        let SourceRow {
            start,
            beta: held,
            reference,
            exponents: held_exponents,
        } = self.sources[source];
        if held == beta {
            return EtaRow::Source(start);
        }
        let len = window.area();
        let row = &mut self.rows[start..start + len];
        match &mut self.row_source {
            RowSource::Goal {
                to_goal,
                to_start,
                costs,
            } => {
                let (reference, exponents) = match held_exponents {
                    Some(exponents) => (reference, exponents),
                    None => {
                        let (target_plane, rest) = if forward {
                            (a + 1, &to_goal[..])
                        } else {
                            (a, &to_start[..])
                        };
                        let rest = &rest[target_plane * sc.slots()..][..sc.slots()];
                        if self.steady {
                            let costs = &mut costs[..len];
                            goal_costs(sc, mv, rest, costs);
                            powers_of_inverse(costs, mask, beta, row);
                            self.sources[source].beta = beta;
                            return EtaRow::Source(start);
                        }
                        // A source first seen while β follows the schedule: its exponents,
                        // filled by this run or found filled by another.
                        let shared = self.shared.row_or_fill(source, sc, || {
                            let costs = &mut costs[..len];
                            goal_costs(sc, mv, rest, costs);
                            let mut exponents = vec![0.0; len].into_boxed_slice();
                            let reference = exponents_of_costs(costs, mask, &mut exponents);
                            ExponentRow {
                                reference,
                                exponents,
                            }
                        });
                        let held = &mut self.sources[source];
                        held.reference = shared.reference;
                        held.exponents = Some(&shared.exponents);
                        (shared.reference, &shared.exponents[..])
                    }
                };
                let recent_start = (source % RECENT_ROWS) * self.recent_area;
                let recent = &mut self.recent[recent_start..recent_start + len];
                let tag = &mut self.recent_tags[source % RECENT_ROWS];
                if *tag != (source, beta) {
                    powers_of_exponents(exponents, mask, exponent_scale(beta, reference), recent);
                    *tag = (source, beta);
                }
                if !self.steady {
                    return EtaRow::Recent(recent_start);
                }
                // β is steady now: the row of a source first seen on the schedule is raised from
                // its exponents, once, as it always was.
                row.copy_from_slice(recent);
                self.sources[source].beta = beta;
                EtaRow::Source(start)
            }
            RowSource::Powf => {
                let heuristic = self.heuristic;
                for_each_in_window(window, sc.grid().1, |position, to| {
                    row[position] = if mask[position] == 0 {
                        0.0
                    } else {
                        pow(eta(sc, heuristic, forward, a, from, to), beta) as Weight
                    };
                });
                self.sources[source].beta = beta;
                EtaRow::Source(start)
            }
        }
    }
}

/// Where a source's per-run row is, the β its η^β are for (NaN: none yet), and, for a goal
/// heuristic source first seen while β follows the schedule, its shared exponents.
/// The reference of the exponents is copied here so that raising a row reads one record and
/// the exponents, not the shared cell as well.
#[derive(Clone, Copy)]
struct SourceRow<'a> {
    start: usize,
    beta: f64,
    reference: f64,
    exponents: Option<&'a [Weight]>,
}

/// (β, 2^(−β·r)) in single precision for a row of exponents with reference r (the factor
/// held at most at the largest f32, so that it stays finite).
fn exponent_scale(beta: f64, reference: f64) -> (Weight, Weight) {
    let scale = exp2(-beta * reference).min(f64::from(Weight::MAX));
    (beta as Weight, scale as Weight)
}

/// The goal heuristic's costs over `mv`'s window, in window order (as [`heuristic_cost`]
/// computes them), with the segment lengths read from the offset table as
/// [`Scenario::edge_cost`] does, without its divisions, when the grid has one. `rest` holds the
/// target plane's distances to the goal (start).
fn goal_costs(sc: &Scenario, mv: &Move, rest: &[f64], costs: &mut [f64]) {
    let Move {
        forward,
        a,
        from,
        window,
        ..
    } = *mv;
    let (ni, nk) = sc.grid();
    let (fi, fk) = sc.grid_index(from);
    let (k0, width) = (window.k0 as usize, (window.k1 - window.k0) as usize);
    for_each_window_row(window, nk, |position, i, row_start| {
        let rest = &rest[row_start..row_start + width];
        let costs = &mut costs[position..position + width];
        match sc.offset_lengths() {
            Some(lengths) if forward => {
                let first = (i + ni - 1 - fi) * (2 * nk - 1) + (k0 + nk - 1 - fk);
                let lengths = &lengths[first..first + width];
                for c in 0..width {
                    costs[c] = lengths[c] + rest[c];
                }
            }
            Some(lengths) => {
                // The move runs from target to source, so the offset falls as k rises.
                let last = (fi + ni - 1 - i) * (2 * nk - 1) + (fk + nk - 1 - (k0 + width - 1));
                let lengths = &lengths[last..last + width];
                for c in 0..width {
                    costs[c] = lengths[width - 1 - c] + rest[c];
                }
            }
            None => {
                for c in 0..width {
                    let to = row_start + c;
                    let segment = if forward {
                        sc.edge_cost(a, from, to)
                    } else {
                        sc.edge_cost(a, to, from)
                    };
                    costs[c] = segment + rest[c];
                }
            }
        }
    });
}

#[cfg(test)]
#[path = "eta_tests.rs"]
mod tests;
