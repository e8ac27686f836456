//! The run's random stream: Xoshiro256++ seeded through SplitMix64, with unit-interval draws.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// One random stream per run; nothing global or thread-local.
pub struct UnitRng(Xoshiro256PlusPlus);

impl UnitRng {
    /// `Xoshiro256PlusPlus::seed_from_u64` expands the seed with SplitMix64.
    pub fn new(seed: u64) -> Self {
        UnitRng(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// A uniform draw from [0, 1) with 53 random bits.
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_draws_are_in_the_half_open_interval_and_reproducible() {
        let mut a = UnitRng::new(7);
        let mut b = UnitRng::new(7);
        let mut c = UnitRng::new(8);
        let xs: Vec<f64> = (0..1000).map(|_| a.unit()).collect();
        assert!(xs.iter().all(|&x| (0.0..1.0).contains(&x)));
        assert!(
            xs.iter()
                .zip((0..1000).map(|_| b.unit()))
                .all(|(x, y)| *x == y)
        );
        assert_ne!(xs[0], c.unit());
        let mean = xs.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05);
    }
}
