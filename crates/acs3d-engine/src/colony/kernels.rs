//! Kernels shared by the colonies: the weight type, the roulette wheel (and its blocked form for
//! f32 weights), the lane maximum and sum of a weight run, x^β with exact common exponents, and
//! the cost of a trail.

use crate::env::Window;
use crate::model::Scenario;

/// One move to weigh: direction, segment, source, and the source's window and mask.
#[derive(Clone, Copy)]
pub(super) struct Move<'s> {
    pub forward: bool,
    pub a: usize,
    pub from: usize,
    pub window: Window,
    pub mask: &'s [u8],
}

/// Pheromone, η^β and weights are stored in single precision: the transition rule only ranks and
/// samples them, and half-width values halve the memory traffic of the weighing loop.
pub(super) type Weight = f32;

/// What the transition rule gathers from a window's weights in one pass after the weighing
/// (the weights are then in L1), so that exploitation and the roulette need no more: the largest
/// weight (the maximum is exact, so any lane order gives the same one), the smallest positive
/// weight (likewise) and the four-lane sum of [`sum`] (the order matters there: chunks of four
/// in window order, kept as such).
#[derive(Clone, Copy)]
pub(super) struct Tally {
    max: Weight,
    smallest: Weight,
    sum: Weight,
}

impl Tally {
    /// The largest weight (0 for none).
    #[inline(always)]
    pub(super) fn max(&self) -> Weight {
        self.max
    }

    /// The smallest positive weight (infinity for none).
    #[inline(always)]
    pub(super) fn smallest(&self) -> Weight {
        self.smallest
    }

    /// The lane sum, the bits [`sum`] gives over the same weights.
    #[inline(always)]
    pub(super) fn sum(&self) -> Weight {
        self.sum
    }
}

/// The largest weight (0 for none), sixteen lanes wide (two vectors, so that the comparisons of
/// consecutive chunks do not wait on each other).
#[inline(always)]
pub(super) fn max_of(weights: &[Weight]) -> Weight {
    let mut lanes: [Weight; 16] = [0.0; 16];
    let mut chunks = weights.chunks_exact(16);
    for chunk in &mut chunks {
        for lane in 0..16 {
            lanes[lane] = if chunk[lane] > lanes[lane] {
                chunk[lane]
            } else {
                lanes[lane]
            };
        }
    }
    let mut max = lanes.iter().copied().fold(0.0, Weight::max);
    for &w in chunks.remainder() {
        max = if w > max { w } else { max };
    }
    max
}

/// The smallest positive weight (infinity for none), eight lanes wide.
#[inline(always)]
pub(super) fn smallest_positive(weights: &[Weight]) -> Weight {
    let mut lanes = [Weight::INFINITY; 8];
    let mut chunks = weights.chunks_exact(8);
    for chunk in &mut chunks {
        for lane in 0..8 {
            let w = chunk[lane];
            lanes[lane] = if w > 0.0 && w < lanes[lane] {
                w
            } else {
                lanes[lane]
            };
        }
    }
    let mut smallest = lanes.iter().copied().fold(Weight::INFINITY, Weight::min);
    for &w in chunks.remainder() {
        smallest = if w > 0.0 && w < smallest { w } else { smallest };
    }
    smallest
}

/// What exploitation (`MAX`) or the roulette (`SUM`: the lane sum and the smallest positive
/// weight) needs of a window's weights.
#[inline(always)]
pub(super) fn tally_of<const MAX: bool, const SUM: bool>(weights: &[Weight]) -> Tally {
    Tally {
        max: if MAX { max_of(weights) } else { 0.0 },
        smallest: if SUM {
            smallest_positive(weights)
        } else {
            Weight::INFINITY
        },
        sum: if SUM { sum(weights) } else { 0.0 },
    }
}

/// `out = tau · eta`, element by element.
#[inline(always)]
pub(super) fn weigh_plain(out: &mut [Weight], tau: &[Weight], eta: &[Weight]) {
    let n = out.len();
    let (tau, eta) = (&tau[..n], &eta[..n]);
    for c in 0..n {
        out[c] = tau[c] * eta[c];
    }
}

/// `out = tau · eta` where `mask` is not 0, else 0.
#[inline(always)]
pub(super) fn weigh_masked(out: &mut [Weight], tau: &[Weight], eta: &[Weight], mask: &[u8]) {
    let n = out.len();
    let (tau, eta, mask) = (&tau[..n], &eta[..n], &mask[..n]);
    for c in 0..n {
        let w = tau[c] * eta[c];
        out[c] = if mask[c] != 0 { w } else { 0.0 };
    }
}

/// The first position holding `max` (a positive weight present in `weights`): the argmax of
/// exploitation, with ties to the first position. Sixteen weights per step, compared by four
/// SSE lanes at a time into one bit mask (SSE2 is part of x86-64, so no run-time check).
#[inline(always)]
pub(super) fn first_position_of(weights: &[Weight], max: Weight) -> Option<usize> {
    let mut chunks = weights.chunks_exact(16);
    let mut base = 0;
    for chunk in &mut chunks {
        let hits = equal_bits(chunk, max);
        if hits != 0 {
            return Some(base + hits.trailing_zeros() as usize);
        }
        base += 16;
    }
    chunks
        .remainder()
        .iter()
        .position(|&w| w == max)
        .map(|p| base + p)
}

/// Bit l set where `chunk[l] == value`, for a chunk of 16.
#[inline(always)]
fn equal_bits(chunk: &[Weight], value: Weight) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cmpeq_ps, _mm_loadu_ps, _mm_movemask_ps, _mm_set1_ps};
        let chunk: &[Weight; 16] = chunk.try_into().expect("a chunk of 16");
        let mut bits = 0u32;
        // SAFETY: SSE is part of every x86-64 target (the build's baseline), and each load reads
        // four f32 inside `chunk` (unaligned loads allowed).
        unsafe {
            let needle = _mm_set1_ps(value);
            for quarter in 0..4 {
                let lanes = _mm_loadu_ps(chunk.as_ptr().add(4 * quarter));
                bits |= (_mm_movemask_ps(_mm_cmpeq_ps(lanes, needle)) as u32) << (4 * quarter);
            }
        }
        bits
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut bits = 0u32;
        for (lane, &w) in chunk.iter().enumerate() {
            bits |= u32::from(w == value) << lane;
        }
        bits
    }
}

/// Sum of a weight run in four lanes (the order the transition rule has always used: lane l
/// adds the weights l, l + 4, l + 8, … one after another), sixteen weights per step.
#[inline(always)]
pub(super) fn sum(weights: &[Weight]) -> Weight {
    let mut lanes: [Weight; 4] = [0.0; 4];
    let mut chunks = weights.chunks_exact(16);
    for chunk in &mut chunks {
        for quarter in 0..4 {
            for lane in 0..4 {
                lanes[lane] += chunk[4 * quarter + lane];
            }
        }
    }
    let mut quads = chunks.remainder().chunks_exact(4);
    for chunk in &mut quads {
        for lane in 0..4 {
            lanes[lane] += chunk[lane];
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + quads.remainder().iter().sum::<Weight>()
}

/// Roulette wheel (eq. (3.2)): the first position whose cumulative weight exceeds `target`;
/// rounding at the very end falls back to the last positive weight.
/// Shared by every colony (the book program's weights are f64, the ACS's f32).
#[inline(always)]
pub(super) fn roulette<W: Copy + Into<f64>>(weights: &[W], target: f64) -> usize {
    let mut acc = 0.0;
    let mut last_positive = 0;
    for (position, &w) in weights.iter().enumerate() {
        let w: f64 = w.into();
        if w > 0.0 {
            acc += w;
            last_positive = position;
            if acc > target {
                return position;
            }
        }
    }
    last_positive
}

/// Weights per block of the blocked roulette ([`roulette_weights`]).
const ROULETTE_BLOCK: usize = 32;

/// 2^28: a window whose total is at most this many times its smallest positive weight has
/// exact cumulative sums in f64 (see [`roulette_weights`]).
const EXACT_SUM_RATIO: f64 = (1u64 << 28) as f64;

/// The roulette wheel of [`roulette`] over f32 weights of total `total` (their lane [`sum`]),
/// the same position, found by blocks instead of one long chain of dependent additions.
///
/// The weights are ≥ 0. Every positive f32 weight w ≥ m (the smallest positive one) is a
/// multiple of u = 2^(⌊log2 m⌋ − 23) (2^−149 for a subnormal m), and so is every partial sum; f64 holds such multiples exactly below
/// 2^53·u > m·2^29. When the exact total is below that (checked as total ≤ m·2^28, which leaves
/// a factor 2 for the rounding of the f32 lane sum), every cumulative sum `roulette` forms is
/// exact, hence independent of the order of the additions: blocks can be summed in vector lanes
/// and only the block where the sum passes `target` scanned one weight at a time. Windows with a
/// wider spread of weights take `roulette` itself.
#[inline(always)]
pub(super) fn roulette_weights(weights: &[Weight], target: f64, total: f64) -> usize {
    let smallest = smallest_positive(weights);
    roulette_weights_from(weights, target, total, smallest)
}

/// [`roulette_weights`] with the smallest positive weight already known (from the weighing's
/// [`Tally`]).
#[inline(always)]
pub(super) fn roulette_weights_from(
    weights: &[Weight],
    target: f64,
    total: f64,
    smallest: Weight,
) -> usize {
    let exact = total <= f64::from(smallest) * EXACT_SUM_RATIO && weights.len() <= (1 << 20);
    if !exact {
        return roulette(weights, target);
    }
    let mut acc = 0.0;
    for (block, chunk) in weights.chunks(ROULETTE_BLOCK).enumerate() {
        let block_sum = exact_sum(chunk);
        if acc + block_sum > target {
            for (offset, &w) in chunk.iter().enumerate() {
                if w > 0.0 {
                    acc += f64::from(w);
                    if acc > target {
                        return block * ROULETTE_BLOCK + offset;
                    }
                }
            }
        }
        acc += block_sum;
    }
    weights.iter().rposition(|&w| w > 0.0).unwrap_or(0)
}

/// Sum of f32 weights in four f64 lanes (exact when [`roulette_weights`] calls it).
#[inline(always)]
fn exact_sum(weights: &[Weight]) -> f64 {
    let mut lanes = [0.0f64; 4];
    let mut chunks = weights.chunks_exact(4);
    for chunk in &mut chunks {
        for lane in 0..4 {
            lanes[lane] += f64::from(chunk[lane]);
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|&w| f64::from(w)).sum();
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + rest
}

/// x^β with the common exponents taken exactly (β = 1, 2 give the same bits as a product).
#[inline]
pub(super) fn pow(x: f64, beta: f64) -> f64 {
    if beta == 2.0 {
        x * x
    } else if beta == 1.0 {
        x
    } else if beta == 0.0 {
        1.0
    } else {
        x.powf(beta)
    }
}

/// Cost of a trail a colony built through allowed moves, summed start to goal; when costs
/// depend on time, its time flown forward from the departure (infinite where it does not pass).
pub(super) fn path_cost_unchecked(sc: &Scenario, trail: &[u32]) -> f64 {
    if sc.is_time_varying() {
        return sc.path_time(trail).unwrap_or(f64::INFINITY);
    }
    let mut cost = 0.0;
    for a in 0..trail.len() - 1 {
        cost += sc.edge_cost(a, trail[a] as usize, trail[a + 1] as usize);
    }
    cost
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::colony::UnitRng;
    use proptest::prelude::*;

    #[test]
    fn eq_3_1_exploitation_maximum_and_its_first_position() {
        let run = [0.0, 0.3, 0.7, 0.7, 0.1, 0.0, 0.2];
        let tally = tally_of::<true, false>(&run);
        assert_eq!(tally.max(), 0.7);
        assert_eq!(first_position_of(&run, 0.7), Some(2));
        assert_eq!(tally_of::<true, false>(&[0.0; 5]).max(), 0.0);
        assert_eq!(tally_of::<true, false>(&[]).max(), 0.0);
        let mut long = vec![0.0; 100];
        long[37] = 2.0;
        long[90] = 2.0;
        assert_eq!(tally_of::<true, false>(&long).max(), 2.0);
        assert_eq!(
            first_position_of(&long, 2.0),
            Some(37),
            "ties go to the first"
        );
        assert_eq!(first_position_of(&long, 3.0), None);
    }

    #[test]
    fn eq_3_2_roulette_draws_in_proportion_to_weight() {
        let weights = [0.0, 1.0, 0.0, 3.0];
        assert_eq!(roulette(&weights, 0.0), 1);
        assert_eq!(roulette(&weights, 0.999), 1);
        assert_eq!(roulette(&weights, 1.0), 3);
        assert_eq!(roulette(&weights, 3.999), 3);
        assert_eq!(
            roulette(&weights, 4.0),
            3,
            "rounding at the end keeps the last positive weight"
        );
        let mut rng = UnitRng::new(3);
        let mut hits = [0usize; 4];
        for _ in 0..40_000 {
            hits[roulette(&weights, rng.unit() * 4.0)] += 1;
        }
        assert_eq!(hits[0] + hits[2], 0);
        let share = hits[3] as f64 / 40_000.0;
        assert!((share - 0.75).abs() < 0.01, "share {share}");
    }

    /// Weights as the colony makes them, up to `longest - 1` of them (τ·η^β ≥ 0 with zeros for forbidden moves), with a
    /// spread of magnitudes that sometimes exceeds the exact-sum ratio.
    pub(crate) fn weight_runs(longest: usize) -> impl Strategy<Value = (Vec<Weight>, f64)> {
        (
            proptest::collection::vec((0u8..4, 0.0f64..1.0, 1.0f32..2.0), 1..longest),
            0u32..60,
            -60i32..20,
            0.0f64..1.0,
        )
            .prop_map(|(parts, spread, lowest, unit)| {
                let weights = parts
                    .into_iter()
                    .map(|(zero, position, mantissa)| {
                        let exponent = lowest + (position * f64::from(spread)) as i32;
                        if zero == 0 {
                            0.0
                        } else {
                            mantissa * (exponent as Weight).exp2()
                        }
                    })
                    .collect();
                (weights, unit)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        /// Eq. (3.2): the blocked roulette draws the position the one-by-one wheel draws.
        #[test]
        fn eq_3_2_blocked_roulette_is_the_roulette((weights, unit) in weight_runs(700)) {
            let total = f64::from(sum(&weights));
            prop_assume!(total > 0.0 && total.is_finite());
            let target = unit * total;
            prop_assert_eq!(roulette_weights(&weights, target, total), roulette(&weights, target));
            // At the total itself and just below a cumulative sum, where rounding would show.
            prop_assert_eq!(roulette_weights(&weights, total, total), roulette(&weights, total));
            let mut acc = 0.0;
            for &w in weights.iter().take(200) {
                acc += f64::from(w);
                for probe in [acc, acc.next_down(), acc.next_up()] {
                    prop_assert_eq!(
                        roulette_weights(&weights, probe, total),
                        roulette(&weights, probe)
                    );
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// The one-pass tally gives the bits of the plain scans: the four-lane sum in the
        /// order of the one-chunk-of-four-at-a-time loop, the maximum and its first position,
        /// the smallest positive weight; the weighing loops give the products.
        #[test]
        fn the_tally_gathers_what_plain_scans_give(
            (weights, _) in weight_runs(700),
            (etas, _) in weight_runs(700),
            mask in proptest::collection::vec(0u8..3, 700),
        ) {
            let n = weights.len().min(etas.len());
            let (tau, eta, mask) = (&weights[..n], &etas[..n], &mask[..n]);
            let masked: Vec<Weight> = (0..n)
                .map(|c| if mask[c] != 0 { tau[c] * eta[c] } else { 0.0 })
                .collect();
            let mut out = vec![-1.0; n];
            weigh_masked(&mut out, tau, eta, mask);
            prop_assert_eq!(&out, &masked);
            let plain: Vec<Weight> = (0..n).map(|c| tau[c] * eta[c]).collect();
            weigh_plain(&mut out, tau, eta);
            prop_assert_eq!(&out, &plain);
            for run in [&masked, &plain] {
                let tally = tally_of::<true, true>(run);
                let mut lanes = [0.0 as Weight; 4];
                let mut quads = run.chunks_exact(4);
                for chunk in &mut quads {
                    for lane in 0..4 {
                        lanes[lane] += chunk[lane];
                    }
                }
                let reference = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3])
                    + quads.remainder().iter().sum::<Weight>();
                prop_assert_eq!(tally.sum().to_bits(), reference.to_bits());
                let max = run.iter().copied().fold(0.0, Weight::max);
                prop_assert_eq!(tally.max(), max);
                let smallest = run.iter().copied().filter(|&w| w > 0.0).fold(Weight::INFINITY, Weight::min);
                prop_assert_eq!(tally.smallest(), smallest);
                if max > 0.0 {
                    prop_assert_eq!(first_position_of(run, max), run.iter().position(|&w| w == max));
                }
            }
        }
    }

    #[test]
    fn eq_3_2_blocked_roulette_takes_the_one_by_one_wheel_for_a_wide_spread() {
        // 1 and 2^-40: cumulative sums in f64 round, so only the one-by-one order gives the
        // wheel's answer; both agree here because the fallback is the wheel itself.
        let mut weights = vec![1.0e-12 as Weight; 100];
        weights[50] = 1.0;
        let total = f64::from(sum(&weights));
        for unit in [0.0, 0.3, 0.999_999_999_99, 0.999_999_999_999_9] {
            assert_eq!(
                roulette_weights(&weights, unit * total, total),
                roulette(&weights, unit * total)
            );
        }
    }

    #[test]
    fn lane_sum_matches_a_plain_sum() {
        let w: Vec<Weight> = (0..23).map(|i| i as Weight * 0.5).collect();
        assert_eq!(sum(&w), w.iter().sum::<Weight>());
    }

    #[test]
    fn eta_power_takes_beta_1_and_2_exactly() {
        assert_eq!(pow(0.3, 2.0), 0.3 * 0.3);
        assert_eq!(pow(0.3, 1.0), 0.3);
        assert_eq!(pow(0.3, 0.0), 1.0);
        assert!((pow(0.3, 1.5) - 0.3f64.powf(1.5)).abs() < 1e-15);
    }
}
