//! The η^β cache of the ACS: by grid offset when η depends on the offset only (segment heuristic
//! on a uniform grid), else per source window, recomputed only when β changes.

use super::Heuristic;
use super::kernels::{Move, Weight, pow};
use crate::graph::for_each_in_window;
use crate::model::Scenario;

/// η for a move (eq. (3.3), or the goal-aware option); `from` and `to` in the ant's direction.
#[inline]
pub(super) fn eta(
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
    let cost = match heuristic {
        Heuristic::Segment => segment,
        Heuristic::Goal if forward => {
            segment + sc.distance(a + 1, to, sc.segments(), sc.goal_slot())
        }
        Heuristic::Goal => segment + sc.distance(a, to, 0, sc.start_slot()),
    };
    1.0 / cost.max(f64::MIN_POSITIVE)
}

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
    /// η^β per source window when it is not a function of the offset (goal heuristic, book
    /// fitness): rows laid out in window order, `row_start` by (direction, plane, source),
    /// `row_beta` the β each row holds (NaN: never computed).
    rows: Vec<Weight>,
    row_start: Vec<usize>,
    row_beta: Vec<f64>,
}

impl<'a> EtaCache<'a> {
    pub(super) fn new(sc: &'a Scenario, heuristic: Heuristic) -> EtaCache<'a> {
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
            rows: Vec::new(),
            row_start: Vec::new(),
            row_beta: Vec::new(),
        };
        if offset_lengths.is_none() {
            let (segments, slots) = (sc.segments(), sc.slots());
            let mut starts = Vec::with_capacity(2 * segments * slots + 1);
            let mut total = 0;
            for forward in [true, false] {
                for a in 0..segments {
                    for from in 0..slots {
                        starts.push(total);
                        total += if forward {
                            sc.forward_window(a, from).area()
                        } else {
                            sc.backward_window(a, from).area()
                        };
                    }
                }
            }
            starts.push(total);
            cache.rows = vec![0.0; total];
            cache.row_start = starts;
            cache.row_beta = vec![f64::NAN; 2 * segments * slots];
        }
        cache
    }

    /// Whether η^β is read from the offset table (else from the per-source rows).
    #[inline]
    pub(super) fn by_offset(&self) -> bool {
        self.offset_lengths.is_some()
    }

    /// Brings the offset table to β (nothing to do for per-source rows, which refresh lazily).
    pub(super) fn refresh(&mut self, sc: &Scenario, beta: f64) {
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

    /// η^β of `len` entries of a per-source row from `start` (see [`EtaCache::source_row`]).
    #[inline]
    pub(super) fn row_entries(&self, start: usize, len: usize) -> &[Weight] {
        &self.rows[start..start + len]
    }

    /// Where η^β of `from`'s window starts in the per-source rows, (re)computed when β has
    /// changed since it was last used: the general heuristic then costs one `powf` per candidate
    /// per β, not per move. Values are those the transition rule would compute.
    pub(super) fn source_row(&mut self, sc: &Scenario, mv: &Move, beta: f64) -> usize {
        let Move {
            forward,
            a,
            from,
            window,
            mask,
        } = *mv;
        let source = (usize::from(!forward) * sc.segments() + a) * sc.slots() + from;
        let start = self.row_start[source];
        if self.row_beta[source] != beta {
            let heuristic = self.heuristic;
            for_each_in_window(window, sc.grid().1, |position, to| {
                let value = if mask[position] == 0 {
                    0.0
                } else {
                    pow(eta(sc, heuristic, forward, a, from, to), beta) as Weight
                };
                self.rows[start + position] = value;
            });
            self.row_beta[source] = beta;
        }
        start
    }
}
