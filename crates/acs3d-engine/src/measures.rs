//! What a path measures besides its cost: its length, and with a vehicle speed model its
//! travel time, its energy and the speed of each segment (docs/currents.md), whatever the
//! objective it was found under.

use crate::model::Scenario;

/// The measures of one path: length in the scenario's model unit (km for sea-level and table
/// seabeds), and where the environment has a vehicle speed model, each segment's chosen speed
/// (m/s), the sum of their times (s) and, with a power model, of their energies (Wh).
#[derive(Debug, Clone, PartialEq)]
pub struct PathMeasures {
    pub length: f64,
    pub travel_s: Option<f64>,
    pub energy_wh: Option<f64>,
    /// One speed per segment, start to goal; empty without a speed model.
    pub speeds_mps: Vec<f64>,
}

/// The measures of the path `slots` (one slot per plane, start to goal), summed start to goal.
/// Time and energy are `None` when the environment has no speed model for some segment (no
/// currents, or a segment no speed can fly). With currents that change with time the time is
/// the path's flown forward from the departure ([`Scenario::path_time`], the cost every table
/// reports), not the sum of the time-independent estimates.
pub fn path_measures(sc: &Scenario, slots: &[u32]) -> PathMeasures {
    let env = sc.environment();
    let mut length = 0.0;
    let mut travel_s = Some(0.0);
    let mut energy_wh = Some(0.0);
    let mut speeds_mps = Vec::with_capacity(slots.len().saturating_sub(1));
    for a in 0..slots.len().saturating_sub(1) {
        let (from, to) = (slots[a] as usize, slots[a + 1] as usize);
        length += sc.distance(a, from, a + 1, to);
        match env.segment_choice(a, sc.grid_index(from), sc.grid_index(to)) {
            Some(choice) => {
                travel_s = travel_s.map(|t| t + choice.time_s);
                energy_wh = energy_wh.zip(choice.energy_wh).map(|(e, s)| e + s);
                speeds_mps.push(choice.speed_mps);
            }
            None => {
                travel_s = None;
                energy_wh = None;
            }
        }
    }
    if sc.is_time_varying() && slots.len() > 1 {
        travel_s = sc.path_time(slots);
    }
    if travel_s.is_none() || speeds_mps.len() + 1 != slots.len() {
        speeds_mps.clear();
    }
    PathMeasures {
        length,
        travel_s,
        energy_wh,
        speeds_mps,
    }
}
