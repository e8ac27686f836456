//! The goal heuristic's β-independent exponents of a scenario, shared by every run on it: one
//! lazily filled row per source and direction (reading 17 of docs/algorithm.md).

use std::sync::OnceLock;

use super::kernels::Weight;
use crate::model::Scenario;

/// One source's goal-heuristic exponents e = log2(cost / c) over its window (window order; the
/// entries of moves that are not allowed are masked when a row is raised) and the reference
/// r = log2 c (`exponents_of_costs` in `powers.rs`).
pub(crate) struct ExponentRow {
    pub(super) reference: f64,
    pub(super) exponents: Box<[Weight]>,
}

/// The goal heuristic's rows of exponents of a scenario, by (direction, plane, source) as the
/// per-source rows of `EtaCache` (`eta.rs`). They depend on the scenario alone, not on β or a
/// run, so the scenario's [`super::ColonyCaches`] keep them and every run on it (of a sweep or a
/// tuning, on any thread) shares them: a row is filled on the first visit of its source in any run, then only read. Filling
/// is a pure function of the scenario, so which run fills a row changes no result. Only
/// improved's β schedule uses them; nothing is allocated before.
#[derive(Default)]
pub(crate) struct SharedExponents {
    rows: OnceLock<Box<[OnceLock<ExponentRow>]>>,
}

impl SharedExponents {
    fn cells(&self, sc: &Scenario) -> &[OnceLock<ExponentRow>] {
        self.rows.get_or_init(|| {
            (0..2 * sc.segments() * sc.slots())
                .map(|_| OnceLock::new())
                .collect()
        })
    }

    /// The row of `source`, filled by `fill` unless some run has filled it already.
    pub(super) fn row_or_fill(
        &self,
        source: usize,
        sc: &Scenario,
        fill: impl FnOnce() -> ExponentRow,
    ) -> &ExponentRow {
        self.cells(sc)[source].get_or_init(fill)
    }

    /// How many sources' rows some run has filled.
    pub(crate) fn filled_rows(&self) -> usize {
        self.rows.get().map_or(0, |cells| {
            cells.iter().filter(|c| c.get().is_some()).count()
        })
    }
}

impl std::fmt::Debug for SharedExponents {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SharedExponents")
            .field("filled_rows", &self.filled_rows())
            .finish()
    }
}
