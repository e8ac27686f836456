//! τ'^α of the stored AS/MMAS trails, kept per edge while the trails stay as they are, so that
//! weighing a window with α ≠ 1 costs no `powf` per candidate.
//!
//! The weight of a candidate is max(τ', f)^α·η^β (f the lower limit in stored units). A stored τ'
//! changes only by a deposit on its edge or by a pass over the whole store (a fold of the scale,
//! a clamp, a reset); the lower limit changes every MMAS iteration but is one number. So
//! max(τ', f)^α is τ'^α, kept here, where τ' > f, and f^α, one `powf` per iteration, elsewhere:
//! the same `powf` of the same f32, hence the same bits, with no assumption on `powf` itself.

use super::kernels::Weight;
use crate::model::Scenario;

/// τ'^α per forward edge, in the layout of the edge store, materialised per source when a move
/// or a deposit first needs it after a change of the whole store.
pub(super) struct TrailPowers {
    alpha: Weight,
    values: Vec<Weight>,
    /// Per source (a·slots + from), the epoch its row was materialised in (0: never).
    stamps: Vec<u32>,
    epoch: u32,
    /// `Some(τ'^α)` while every allowed τ' not deposited on since the last change of the whole
    /// store holds one value (at the start and after a reset); `None` after a fold or a clamp.
    uniform: Option<Weight>,
}

impl TrailPowers {
    /// The powers of a store whose allowed trails all hold `tau_init`; `None` for α = 1, where
    /// the weighing reads τ' itself.
    pub(super) fn new(sc: &Scenario, alpha: Weight, tau_init: Weight) -> Option<TrailPowers> {
        (alpha != 1.0).then(|| TrailPowers {
            alpha,
            // Zeroed pages are mapped on first touch: only the rows ants visit cost memory.
            values: vec![0.0; sc.forward_area()],
            stamps: vec![0; sc.segments() * sc.slots()],
            epoch: 1,
            uniform: Some(tau_init.powf(alpha)),
        })
    }

    /// f^α for the lower limit f of a construction (what a trail below it weighs).
    #[inline]
    pub(super) fn floor_power(&self, floor: Weight) -> Weight {
        floor.powf(self.alpha)
    }

    /// Every stored trail was rewritten by a pass over the store (a fold or a clamp).
    pub(super) fn rewritten(&mut self) {
        self.epoch += 1;
        self.uniform = None;
    }

    /// Every stored trail now holds `value` (a reset).
    pub(super) fn reset(&mut self, value: Weight) {
        self.epoch += 1;
        self.uniform = Some(value.powf(self.alpha));
    }

    /// τ'^α of the source's window (`taus`, `mask` at `offset` of the store); entries the mask
    /// forbids hold 0, since the weighing zeroes them anyway.
    #[inline(always)]
    pub(super) fn row(
        &mut self,
        source: usize,
        offset: usize,
        taus: &[Weight],
        mask: &[u8],
    ) -> &[Weight] {
        let values = &mut self.values[offset..offset + taus.len()];
        if self.stamps[source] != self.epoch {
            match self.uniform {
                Some(power) => {
                    for (value, &allowed) in values.iter_mut().zip(mask) {
                        *value = if allowed != 0 { power } else { 0.0 };
                    }
                }
                None => {
                    for ((value, &tau), &allowed) in values.iter_mut().zip(taus).zip(mask) {
                        *value = if allowed != 0 {
                            tau.powf(self.alpha)
                        } else {
                            0.0
                        };
                    }
                }
            }
            self.stamps[source] = self.epoch;
        }
        values
    }

    /// The trail of `edge`, in a row already materialised ([`TrailPowers::row`]), now holds `tau`.
    #[inline]
    pub(super) fn set(&mut self, edge: usize, tau: Weight) {
        self.values[edge] = tau.powf(self.alpha);
    }
}
