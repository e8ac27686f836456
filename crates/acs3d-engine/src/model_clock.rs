//! The run's clock on a built scenario (currents that change with time, docs/currents.md): a
//! move costed when it starts, a path timed forward from the departure, and what the exact
//! optimum found out about FIFO.

use super::Scenario;

/// What the earliest-arrival optimum checked on the moves it relaxed (docs/currents.md,
/// "Exact when FIFO"): each move out of a node is also timed at later starts within the time
/// step (the label plus 1/16 and 1/2 of the step), and a later start that arrives earlier, or
/// that passes where the label's start cannot, means the labels are not guaranteed optimal.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FifoReport {
    /// Moves timed at their label (each with two later probes).
    pub moves_checked: u64,
    /// Probes where the later start arrived earlier: A(t + h) < A(t).
    pub earlier_arrivals: u64,
    /// The largest A(t) − A(t + h) of those, seconds (0 when none).
    pub worst_gain_s: f64,
    /// Moves impassable at the label but passable at a later probe (waiting would pass).
    pub passable_later: u64,
}

impl FifoReport {
    /// Whether no probe contradicted FIFO: the earliest-arrival labels are then exact on every
    /// move and time probed.
    pub fn guaranteed(&self) -> bool {
        self.earlier_arrivals == 0 && self.passable_later == 0
    }

    /// Records the three times of one move started at `clocks` (the label first).
    pub(crate) fn record(&mut self, clocks: [f64; 3], costs: [Option<f64>; 3]) {
        self.moves_checked += 1;
        match costs[0] {
            Some(c0) => {
                let arrival = clocks[0] + c0;
                for (t, c) in clocks[1..].iter().zip(&costs[1..]) {
                    if let Some(c) = c
                        && t + c < arrival
                    {
                        self.earlier_arrivals += 1;
                        self.worst_gain_s = self.worst_gain_s.max(arrival - (t + c));
                    }
                }
            }
            None => {
                if costs[1..].iter().any(Option::is_some) {
                    self.passable_later += 1;
                }
            }
        }
    }
}

impl Scenario {
    /// Whether move costs depend on when the move starts (currents that change with time):
    /// then [`Scenario::edge_cost`] is the time-independent estimate and every path's cost is
    /// its time flown forward from the departure ([`Scenario::path_cost`]).
    pub fn is_time_varying(&self) -> bool {
        self.time_varying
    }

    /// The cost of a move started `clock` seconds after the departure; `None` where it is
    /// impassable then. Without time: [`Scenario::edge_cost`].
    #[inline]
    pub fn edge_cost_at(&self, a: usize, from: usize, to: usize, clock: f64) -> Option<f64> {
        if !self.time_varying {
            return Some(self.edge_cost(a, from, to));
        }
        self.env
            .edge_cost_at(a, self.grid_index(from), self.grid_index(to), clock)
    }

    /// [`Scenario::edge_cost_at`] at three starts at once (they share the field's reads).
    pub fn edge_costs_at(
        &self,
        a: usize,
        from: usize,
        to: usize,
        clocks: [f64; 3],
    ) -> [Option<f64>; 3] {
        self.env
            .edge_costs_at(a, self.grid_index(from), self.grid_index(to), clocks)
    }

    /// The interval between time steps around `clock` (0 without time).
    pub fn clock_step(&self, clock: f64) -> f64 {
        self.env.clock_step(clock)
    }

    /// The time of a trail a colony built through allowed moves, flown forward from the
    /// departure (clock 0); `None` where a move is impassable when the trail reaches it (or
    /// runs past the last time step). Without time: the sum of edge costs.
    pub fn path_time(&self, trail: &[u32]) -> Option<f64> {
        let mut clock = 0.0;
        for a in 0..trail.len() - 1 {
            clock += self.edge_cost_at(a, trail[a] as usize, trail[a + 1] as usize, clock)?;
        }
        Some(clock)
    }

    /// [`Scenario::path_time`] of many trails in a row with a [`PathTimer`] that keeps the
    /// clocks of the last one: the same values, fewer moves timed.
    pub fn path_time_with(&self, timer: &mut PathTimer, trail: &[u32]) -> Option<f64> {
        timer.time(self, trail)
    }

    /// What the exact optimum found about FIFO; `None` when costs do not depend on time.
    pub fn fifo(&self) -> Option<&FifoReport> {
        self.fifo.as_ref()
    }

    pub(crate) fn with_fifo(mut self, fifo: Option<FifoReport>) -> Self {
        self.fifo = fifo;
        self
    }
}

/// Times trails forward from the departure as [`Scenario::path_time`] does, starting each from
/// where it parts from the last trail timed: a colony's ants share long prefixes once it
/// converges, and a shared prefix's clocks are the same floating-point sums (the same moves
/// timed at the same clocks, added in the same order) whichever trail first summed them, so the
/// times are bit for bit those of [`Scenario::path_time`].
#[derive(Debug, Clone, Default)]
pub struct PathTimer {
    /// The last trail's slots on the planes whose clocks are known.
    trail: Vec<u32>,
    /// `clocks[a]`: when the last trail reached plane `a` (seconds after the departure).
    clocks: Vec<f64>,
}

impl PathTimer {
    fn time(&mut self, sc: &Scenario, trail: &[u32]) -> Option<f64> {
        let Some(&first) = trail.first() else {
            return Some(0.0);
        };
        let shared = self
            .trail
            .iter()
            .zip(trail)
            .take_while(|(kept, new)| kept == new)
            .count();
        self.trail.truncate(shared);
        self.clocks.truncate(shared);
        if shared == 0 {
            self.trail.push(first);
            self.clocks.push(0.0);
        }
        let known = self.trail.len();
        let mut clock = self.clocks[known - 1];
        for a in known - 1..trail.len() - 1 {
            // On an impassable move the kept planes stay consistent: those up to `a`.
            clock += sc.edge_cost_at(a, trail[a] as usize, trail[a + 1] as usize, clock)?;
            self.trail.push(trail[a + 1]);
            self.clocks.push(clock);
        }
        Some(clock)
    }
}
