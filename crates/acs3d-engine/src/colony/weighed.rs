//! The weighed windows of the random-proportional rule (AS and MMAS), kept per source until the
//! trails under them change, with what a roulette draw over them needs: the weight sum and the
//! roulette's running sum at the end of every block of 32 weights.
//!
//! AS and MMAS have no local update, so the weights τ'^α·η^β of a window (ACOTSP's `total`
//! matrix) stay the same for every ant of an iteration, and, where no ant deposited, longer.
//! ACOTSP recomputes the whole matrix once per iteration; the layered graph's edge store is ten
//! times the construction of an iteration on paper-seabed, so a row is weighed here when an ant
//! first needs it and kept until a deposit on it, or a change of the whole store (a new lower
//! limit, a fold of the scale, a clamp or a reset), makes it stale. A draw then reads the same f32
//! weights and the same lane sum, and finds the position `kernels::roulette` finds (the running
//! sums at the block ends are its own), so runs stay bit-identical; it scans one block instead of
//! the window up to the target.

use super::kernels::Weight;
use crate::model::Scenario;

/// Weights per block of the running sums (a multiple of 4, the lanes of `kernels::sum`).
const BLOCK: usize = 32;

/// 2^28, the exact-sum ratio of `kernels::roulette_weights`.
const EXACT_SUM_RATIO: f64 = (1u64 << 28) as f64;

/// Rows kept at once, direct-mapped by source: the sources one iteration's ants leave from
/// (at most ants × planes, a few hundred on the paper's scenarios) mostly find a row of their
/// own, and the table stays small enough for the caches, where a row per source would spread
/// the weights over a store as large as the pheromone's.
const TABLE_ROWS: usize = 1024;

/// What a draw over one weighed window needs besides its weights.
#[derive(Clone, Copy)]
struct Row {
    /// The source whose window the row holds.
    source: usize,
    /// The epoch the row was weighed in; 0: never, or stale after a deposit.
    stamp: u32,
    /// The lane sum of the weights ([`super::kernels::sum`]), in f64.
    total: f64,
    /// The last position with a positive weight (where rounding at the very end falls).
    last_positive: u32,
}

/// The weighed windows of one run: [`TABLE_ROWS`] rows of the largest window's area.
pub(super) struct WeighedRows {
    weights: Vec<Weight>,
    rows: Vec<Row>,
    /// Per row and block, the running sum of `roulette` over the row at the end of the block.
    cumulative: Vec<f64>,
    /// The largest window's area, and its number of blocks.
    capacity: usize,
    blocks: usize,
    epoch: u32,
    /// The lower limit in stored units the rows were weighed with.
    floor: Weight,
}

impl WeighedRows {
    pub(super) fn new(sc: &Scenario) -> WeighedRows {
        let capacity = (0..sc.segments())
            .flat_map(|a| (0..sc.slots()).map(move |from| sc.forward_window(a, from).area()))
            .max()
            .unwrap_or(0);
        Self::with_capacity(capacity)
    }

    /// A table for windows of at most `capacity` candidates.
    fn with_capacity(capacity: usize) -> WeighedRows {
        let blocks = capacity.div_ceil(BLOCK);
        WeighedRows {
            weights: vec![0.0; TABLE_ROWS * capacity],
            rows: vec![
                Row {
                    source: usize::MAX,
                    stamp: 0,
                    total: 0.0,
                    last_positive: 0,
                };
                TABLE_ROWS
            ],
            cumulative: vec![0.0; TABLE_ROWS * blocks],
            capacity,
            blocks,
            epoch: 1,
            floor: 0.0,
        }
    }

    /// The table row of `source` (Fibonacci hashing, so that neighbouring sources spread).
    #[inline(always)]
    fn slot(source: usize) -> usize {
        const SHIFT: u32 = u64::BITS - TABLE_ROWS.trailing_zeros();
        ((source as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> SHIFT) as usize
    }

    /// Every row is stale (the stored trails changed everywhere).
    pub(super) fn clear(&mut self) {
        self.epoch += 1;
    }

    /// The lower limit in stored units for the coming construction; rows weighed with another
    /// one are stale.
    pub(super) fn set_floor(&mut self, floor: Weight) {
        if floor.to_bits() != self.floor.to_bits() {
            self.floor = floor;
            self.clear();
        }
    }

    /// The lower limit the fresh rows were weighed with.
    #[inline(always)]
    pub(super) fn floor(&self) -> Weight {
        self.floor
    }

    /// The row of `source` (a·slots + from) is stale (a deposit changed one of its trails).
    #[inline]
    pub(super) fn invalidate(&mut self, source: usize) {
        let row = &mut self.rows[Self::slot(source)];
        if row.source == source {
            row.stamp = 0;
        }
    }

    /// Whether the table holds the current weights of `source`'s window.
    #[inline(always)]
    pub(super) fn is_fresh(&self, source: usize) -> bool {
        let row = &self.rows[Self::slot(source)];
        row.source == source && row.stamp == self.epoch
    }

    /// The `area` weights of `source`'s row (taking it from the source it held), to be weighed
    /// and then handed to [`WeighedRows::seal`].
    #[inline(always)]
    pub(super) fn slot_mut(&mut self, source: usize, area: usize) -> &mut [Weight] {
        let slot = Self::slot(source);
        self.rows[slot] = Row {
            source,
            stamp: 0,
            total: 0.0,
            last_positive: 0,
        };
        &mut self.weights[slot * self.capacity..][..area]
    }

    /// Marks the row of `source` (weights at `offset`, `area` of them) fresh, in one pass over
    /// its weights when their cumulative sums are exact (the test of `roulette_weights`, where
    /// the order of the additions changes nothing), else in a second, one weight after another:
    /// their lane sum (in the order of [`super::kernels::sum`]) and the running sum at the end of
    /// every block.
    #[inline(always)]
    pub(super) fn seal(&mut self, source: usize, area: usize) {
        let slot = Self::slot(source);
        let weights = &self.weights[slot * self.capacity..][..area];
        let cumulative = &mut self.cumulative[slot * self.blocks..][..area.div_ceil(BLOCK)];
        // BLOCK is a multiple of 4, so the lane sum's groups of four never straddle two blocks
        // and its remainder is the last block's.
        let mut lanes: [Weight; 4] = [0.0; 4];
        let mut least = [Weight::INFINITY; 4];
        let mut acc = 0.0;
        for (cell, block) in cumulative.iter_mut().zip(weights.chunks(BLOCK)) {
            let mut sums = [0.0f64; 4];
            let mut groups = block.chunks_exact(4);
            for group in &mut groups {
                for lane in 0..4 {
                    let w = group[lane];
                    lanes[lane] += w;
                    sums[lane] += f64::from(w);
                    least[lane] = if w > 0.0 && w < least[lane] {
                        w
                    } else {
                        least[lane]
                    };
                }
            }
            let mut rest = 0.0;
            for &w in groups.remainder() {
                rest += f64::from(w);
                least[0] = if w > 0.0 && w < least[0] { w } else { least[0] };
            }
            // In any order: when the row is exact every partial sum is (see `roulette_weights`).
            acc += (sums[0] + sums[1]) + (sums[2] + sums[3]) + rest;
            *cell = acc;
        }
        let tail = &weights[area / 4 * 4..];
        let total = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail.iter().sum::<Weight>();
        let total = f64::from(total);
        let smallest = least.iter().copied().fold(Weight::INFINITY, Weight::min);
        let exact = total <= f64::from(smallest) * EXACT_SUM_RATIO && area <= (1 << 20);
        if !exact {
            // The running sums of `roulette` itself, one weight after another.
            let mut acc = 0.0;
            for (cell, block) in cumulative.iter_mut().zip(weights.chunks(BLOCK)) {
                for &w in block {
                    if w > 0.0 {
                        acc += f64::from(w);
                    }
                }
                *cell = acc;
            }
        }
        let row = &mut self.rows[slot];
        row.stamp = self.epoch;
        row.total = total;
        row.last_positive = weights.iter().rposition(|&w| w > 0.0).unwrap_or(0) as u32;
    }

    /// The lane sum of the weights of the fresh row of `source`.
    #[inline(always)]
    pub(super) fn total(&self, source: usize) -> f64 {
        self.rows[Self::slot(source)].total
    }

    /// The roulette position of `target` (at most the row's total) over the fresh row of `source`
    /// at `offset`: the position `roulette_weights` finds over the same weights.
    #[inline(always)]
    pub(super) fn draw(&self, source: usize, area: usize, target: f64) -> usize {
        let slot = Self::slot(source);
        let row = self.rows[slot];
        let weights = &self.weights[slot * self.capacity..][..area];
        // The running sum only grows, so the first block whose sum at its end passes the target
        // holds the draw; the scan inside it starts from the sum `roulette` has there.
        let cumulative = &self.cumulative[slot * self.blocks..][..area.div_ceil(BLOCK)];
        let block = cumulative.partition_point(|&c| c <= target);
        if block == cumulative.len() {
            return row.last_positive as usize;
        }
        let mut acc = if block == 0 {
            0.0
        } else {
            cumulative[block - 1]
        };
        let first = block * BLOCK;
        for (offset, &w) in weights[first..].iter().take(BLOCK).enumerate() {
            if w > 0.0 {
                acc += f64::from(w);
                if acc > target {
                    return first + offset;
                }
            }
        }
        row.last_positive as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colony::kernels::tests::weight_runs;
    use crate::colony::kernels::{roulette, sum};
    use proptest::prelude::*;

    fn sealed(weights: &[Weight], source: usize) -> WeighedRows {
        let mut rows = WeighedRows::with_capacity(500);
        rows.slot_mut(source, weights.len())
            .copy_from_slice(weights);
        rows.seal(source, weights.len());
        rows
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        /// Eq. (3.2) over a kept window: the lane sum of the weights, and the position the
        /// one-by-one roulette wheel draws, wherever the target falls.
        #[test]
        fn eq_3_2_a_kept_window_draws_what_the_roulette_draws(
            (weights, unit) in weight_runs(500),
            source in 0usize..100_000,
        ) {
            let rows = sealed(&weights, source);
            let total = rows.total(source);
            prop_assert_eq!(total.to_bits(), f64::from(sum(&weights)).to_bits());
            prop_assume!(total > 0.0 && total.is_finite());
            let n = weights.len();
            prop_assert_eq!(rows.draw(source, n, unit * total), roulette(&weights, unit * total));
            prop_assert_eq!(rows.draw(source, n, total), roulette(&weights, total));
            let mut acc = 0.0;
            for &w in &weights {
                if w > 0.0 {
                    acc += f64::from(w);
                }
                for probe in [acc, acc.next_down(), acc.next_up()] {
                    prop_assert_eq!(rows.draw(source, n, probe), roulette(&weights, probe));
                }
            }
        }
    }

    #[test]
    fn a_kept_window_goes_stale_on_a_deposit_a_new_floor_or_a_rewrite() {
        let weights = [1.0, 0.0, 2.0];
        let mut rows = sealed(&weights, 7);
        assert!(rows.is_fresh(7));
        rows.invalidate(7);
        assert!(!rows.is_fresh(7), "a deposit on the source");
        let mut rows = sealed(&weights, 7);
        rows.set_floor(0.0);
        assert!(rows.is_fresh(7), "the same floor");
        rows.set_floor(0.5);
        assert!(!rows.is_fresh(7), "a new floor");
        let mut rows = sealed(&weights, 7);
        rows.clear();
        assert!(!rows.is_fresh(7), "a pass over the whole store");
    }

    #[test]
    fn a_source_sharing_a_row_takes_it_and_the_first_one_is_stale() {
        let mut rows = sealed(&[1.0, 2.0], 3);
        let other = (0..1_000_000)
            .find(|&s| s != 3 && WeighedRows::slot(s) == WeighedRows::slot(3))
            .expect("two sources share a row");
        rows.slot_mut(other, 2).copy_from_slice(&[5.0, 0.0]);
        rows.seal(other, 2);
        assert!(rows.is_fresh(other) && !rows.is_fresh(3));
        rows.invalidate(3);
        assert!(
            rows.is_fresh(other),
            "invalidating the evicted source leaves the row alone"
        );
        assert_eq!(rows.draw(other, 2, 4.9), 0);
    }
}
