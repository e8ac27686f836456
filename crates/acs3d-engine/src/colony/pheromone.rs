//! The ACS pheromone store behind one interface: τ on nodes (paper §3.1) or on the edges of every
//! forward window (ACS), with the reads of the weighing loop and the three updates.

use super::PheromoneStore;
use super::kernels::{Move, Weight};
use crate::graph::position_in;
use crate::model::Scenario;

/// τ per node `(plane, slot)` or per forward-window entry (in window order, the layout of the
/// forward masks). Both hold τ0 where a move is possible and 0 elsewhere: inactive nodes and
/// forbidden edges then weigh 0 without a mask, and no update ever makes them positive.
pub(super) enum Pheromone {
    Node(Vec<Weight>),
    Edge(Vec<Weight>),
}

impl Pheromone {
    pub(super) fn new(sc: &Scenario, store: PheromoneStore, tau0: f64) -> Pheromone {
        let slots = sc.slots();
        match store {
            PheromoneStore::Node => Pheromone::Node(
                (0..sc.planes() * slots)
                    .map(|cell| {
                        if sc.is_active(cell / slots, cell % slots) {
                            tau0 as Weight
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            ),
            PheromoneStore::Edge => {
                let mut taus = vec![0.0; sc.forward_area()];
                let tau0 = tau0 as Weight;
                for a in 0..sc.segments() {
                    for from in 0..slots {
                        let mask = sc.forward_mask(a, from);
                        let run = &mut taus[sc.forward_offset(a, from)..][..mask.len()];
                        // Every entry written, so that the loop vectorises.
                        for (tau, &allowed) in run.iter_mut().zip(mask) {
                            *tau = if allowed == 1 { tau0 } else { 0.0 };
                        }
                    }
                }
                Pheromone::Edge(taus)
            }
        }
    }

    /// Every value, for the evaporation of the all-ants rule.
    pub(super) fn values_mut(&mut self) -> &mut [Weight] {
        match self {
            Pheromone::Node(taus) | Pheromone::Edge(taus) => taus,
        }
    }

    /// Every value, in the store's layout.
    pub(super) fn values(&self) -> &[Weight] {
        match self {
            Pheromone::Node(taus) | Pheromone::Edge(taus) => taus,
        }
    }

    /// τ of `len` consecutive window entries of a move, starting at window position `position`
    /// whose first target is `row_start`; `None` when they are not stored consecutively (edge τ
    /// seen by a backward ant).
    #[inline(always)]
    pub(super) fn run(
        &self,
        sc: &Scenario,
        mv: &Move,
        position: usize,
        row_start: usize,
        len: usize,
    ) -> Option<&[Weight]> {
        match self {
            Pheromone::Node(taus) => {
                let target_plane = if mv.forward { mv.a + 1 } else { mv.a };
                Some(&taus[target_plane * sc.slots() + row_start..][..len])
            }
            Pheromone::Edge(taus) if mv.forward => {
                Some(&taus[sc.forward_offset(mv.a, mv.from) + position..][..len])
            }
            Pheromone::Edge(_) => None,
        }
    }

    /// Fills `out` with τ of the edges target → `from` (start-to-goal direction) for the targets
    /// `row_start..` of a backward move; an edge outside the target's forward window is not
    /// allowed and weighs 0.
    pub(super) fn gather_backward(
        &self,
        sc: &Scenario,
        a: usize,
        from: usize,
        row_start: usize,
        out: &mut [Weight],
    ) {
        let nk = sc.grid().1;
        let taus = self.values();
        for (c, value) in out.iter_mut().enumerate() {
            let target = row_start + c;
            *value = position_in(sc.forward_window(a, target), nk, from)
                .map_or(0.0, |p| taus[sc.forward_offset(a, target) + p]);
        }
    }

    /// τ of the move `from` → `to` across segment `a` in the ant's direction: the target node, or
    /// the edge in the start-to-goal direction.
    #[inline]
    pub(super) fn of_move(
        &mut self,
        sc: &Scenario,
        forward: bool,
        a: usize,
        from: usize,
        to: usize,
    ) -> &mut Weight {
        match self {
            Pheromone::Node(taus) => &mut taus[(if forward { a + 1 } else { a }) * sc.slots() + to],
            Pheromone::Edge(taus) => {
                let (f, t) = if forward { (from, to) } else { (to, from) };
                &mut taus[edge_index(sc, a, f, t)]
            }
        }
    }

    /// Visits τ of every node (interior planes) or every edge of a start-to-goal trail.
    pub(super) fn for_each_on_trail(
        &mut self,
        sc: &Scenario,
        trail: &[u32],
        mut f: impl FnMut(&mut Weight),
    ) {
        let (slots, segments) = (sc.slots(), sc.segments());
        match self {
            Pheromone::Node(taus) => {
                for (plane, &slot) in trail.iter().enumerate().take(segments).skip(1) {
                    f(&mut taus[plane * slots + slot as usize]);
                }
            }
            Pheromone::Edge(taus) => {
                for a in 0..segments {
                    let (from, to) = (trail[a] as usize, trail[a + 1] as usize);
                    f(&mut taus[edge_index(sc, a, from, to)]);
                }
            }
        }
    }
}

/// Index in the edge store of the allowed edge `from` (plane a) → `to` (plane a + 1).
#[inline]
pub(super) fn edge_index(sc: &Scenario, a: usize, from: usize, to: usize) -> usize {
    let position = position_in(sc.forward_window(a, from), sc.grid().1, to)
        .expect("an allowed edge lies inside its source's window");
    sc.forward_offset(a, from) + position
}
