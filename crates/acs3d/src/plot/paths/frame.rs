//! The figure's frame: its length unit and the factors from a scenario's coordinates to it.

use acs3d_engine::Scenario;

/// The figure's length unit and the factors from the scenario's coordinates to it, per model
/// axis (travel, lateral, vertical).
pub(super) struct Frame {
    pub unit: &'static str,
    pub scale: [f64; 3],
}

impl Frame {
    /// Km for a seabed costed in km, the scenario's own unit otherwise. A seabed costed in grid
    /// units (the book's fitness) is drawn in its grid numbers, so that its axes and costs
    /// share one unit.
    pub fn of(scenario: &Scenario, on_seabed: bool) -> Frame {
        let unit = scenario.unit();
        let km = Frame {
            unit: if on_seabed { "km" } else { unit },
            scale: [1.0; 3],
        };
        if !on_seabed || unit == "km" {
            return km;
        }
        let map = scenario.axes();
        let axes = [map.travel, map.lateral, map.vertical];
        let slot =
            |i: usize, k: usize| (0..scenario.slots()).find(|&s| scenario.grid_index(s) == (i, k));
        let (Some(origin), Some(side), Some(up)) = (slot(0, 0), slot(1, 0), slot(0, 1)) else {
            return km;
        };
        if scenario.planes() < 4 {
            return km;
        }
        let nodes = [(2, origin), (1, side), (1, up)];
        let mut scale = [1.0; 3];
        for (m, &(plane, other)) in nodes.iter().enumerate() {
            let (p0, p1) = (
                scenario.position(1, origin),
                scenario.position(plane, other),
            );
            let (l0, l1) = (scenario.labels(1, origin), scenario.labels(plane, other));
            scale[m] = (l1[m] - l0[m]) / (p1[axes[m]] - p0[axes[m]]);
            // Grid numbers must be proportional to the coordinates, with one horizontal scale.
            let offset = l0[m] - scale[m] * p0[axes[m]];
            if !scale[m].is_finite() || scale[m] <= 0.0 || offset.abs() > 1e-6 {
                return km;
            }
        }
        if (scale[0] - scale[1]).abs() > 1e-9 * scale[0] {
            return km;
        }
        Frame { unit, scale }
    }

    /// A point of the scenario's (physical) coordinates in the figure's units.
    pub fn apply(&self, axes: [usize; 3], p: [f64; 3]) -> [f64; 3] {
        let mut out = p;
        for (m, &a) in axes.iter().enumerate() {
            out[a] = p[a] * self.scale[m];
        }
        out
    }
}
