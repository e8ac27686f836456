//! Currents in a sea-level seabed: the time and energy objectives' segment test and cost (eqs.
//! (C1), (C2), (E1)–(E4) of [`crate::currents`]) and their build checks (metre grid, node depths
//! inside the field, start and goal in the current).

use super::SeaEnv;
use super::SeaSpec;
use crate::currents::{Currents, SegmentChoice, TimeObjective};
use crate::env::{EnvError, Layer, invalid};
use crate::sea::{CellUnits, SeaFrame, SeaGrid};

impl SeaEnv {
    /// A node in the field's coordinates: the grid's map metres, elevation up.
    pub(super) fn field_point(&self, plane: usize, i: usize, k: usize) -> [f64; 3] {
        let [x, y, z] = self.metres(plane, i, k);
        let (east, north) = self.grid.to_map(x, y);
        [east, north, z]
    }

    /// The segment from (plane a, from) to (plane a + 1, to) as the vehicle flies it (speed,
    /// seconds, watt-hours), always in the start → goal direction; `None` without currents or
    /// where no speed can hold the line.
    pub(super) fn choice(
        &self,
        a: usize,
        (fi, fk): (usize, usize),
        (ti, tk): (usize, usize),
    ) -> Option<SegmentChoice> {
        let t = self.currents.as_ref()?;
        let (p, q) = (self.field_point(a, fi, fk), self.field_point(a + 1, ti, tk));
        t.choose(p, q).ok()
    }

    /// The segment's cost under the objective (seconds or watt-hours); `None` as for
    /// [`SeaEnv::choice`].
    pub(super) fn travel_cost(
        &self,
        a: usize,
        from: (usize, usize),
        to: (usize, usize),
    ) -> Option<f64> {
        let t = self.currents.as_ref()?;
        self.choice(a, from, to).map(|c| t.cost_of(&c))
    }

    /// The current at every node along the travel and lateral axes ([`Layer::Currents`]);
    /// nothing without currents. The axes' map directions come from the node lattice itself.
    pub(super) fn currents_layer(&self) -> Option<Layer> {
        let t = self.currents.as_ref()?;
        let (planes, nl, nd) = (self.travel.len(), self.lateral.len(), self.vertical.len());
        let unit = |a: [f64; 3], b: [f64; 3], span: f64| {
            let d = [b[0] - a[0], b[1] - a[1]];
            let n = d[0].hypot(d[1]) * span.signum();
            [d[0] / n, d[1] / n]
        };
        let node = |plane, i| self.frame.node_position(plane, i, 0);
        let e_travel = unit(node(0, 0), node(1, 0), self.travel[1] - self.travel[0]);
        let e_lateral = if nl > 1 {
            unit(node(0, 0), node(0, 1), self.lateral[1] - self.lateral[0])
        } else {
            [-e_travel[1], e_travel[0]]
        };
        let mut along = Vec::with_capacity(planes * nl * nd);
        let mut across = Vec::with_capacity(planes * nl * nd);
        let mut depth_m = Vec::with_capacity(nd);
        for k in 0..nd {
            depth_m.push(-self.frame.node_position(0, 0, k)[2]);
        }
        for plane in 0..planes {
            for i in 0..nl {
                for k in 0..nd {
                    let c = t.field.current(self.field_point(plane, i, k));
                    let [u, v] = c.unwrap_or([f64::NAN; 2]);
                    along.push(u * e_travel[0] + v * e_travel[1]);
                    across.push(u * e_lateral[0] + v * e_lateral[1]);
                }
            }
        }
        Some(Layer::Currents {
            travel: self.travel.clone(),
            lateral: self.lateral.clone(),
            depth_m,
            along,
            across,
        })
    }

    /// Without currents every segment is passable; with a frozen field, one whose time exists at
    /// some speed of the vehicle; with currents that change with time, one with a current at
    /// every piece's midpoint (in every step: the mean field): whether the vehicle makes headway
    /// depends on the hour, so that is the cost's business ([`SeaEnv::travel_times_at`]), not the allowed sets'.
    pub(super) fn passable(&self, a: usize, from: (usize, usize), to: (usize, usize)) -> bool {
        match &self.currents {
            None => true,
            Some(t) if t.clock.is_some() => {
                let (p, q) = (
                    self.field_point(a, from.0, from.1),
                    self.field_point(a + 1, to.0, to.1),
                );
                let n = t.cost.samples();
                (0..n).all(|j| {
                    let f = (j as f64 + 0.5) / n as f64;
                    let mid = [0, 1, 2].map(|c| p[c] + f * (q[c] - p[c]));
                    t.field.current(mid).is_some()
                })
            }
            Some(t) => t.passable(
                self.field_point(a, from.0, from.1),
                self.field_point(a + 1, to.0, to.1),
            ),
        }
    }

    /// The time-independent estimate of a move's time under currents that change with time
    /// ([`crate::currents::TimeCost::estimate_time`] in the mean field).
    pub(super) fn estimate_time(
        &self,
        a: usize,
        (fi, fk): (usize, usize),
        (ti, tk): (usize, usize),
        t: &TimeObjective,
    ) -> f64 {
        let (p, q) = (self.field_point(a, fi, fk), self.field_point(a + 1, ti, tk));
        t.cost.estimate_time(&t.field, p, q)
    }

    /// [`SeaEnv::travel_times_at`] at one start.
    pub(super) fn travel_time_at(
        &self,
        a: usize,
        (fi, fk): (usize, usize),
        (ti, tk): (usize, usize),
        clock: f64,
    ) -> Option<f64> {
        let t = self.currents.as_ref()?;
        let series = t.clock.as_ref()?;
        let (p, q) = (self.field_point(a, fi, fk), self.field_point(a + 1, ti, tk));
        let [time] = t.cost.segment_times_varying(series, p, q, [clock]);
        time.ok()
    }

    /// Seconds from (plane a, from) to (plane a + 1, to) entered at each of `clocks` (seconds
    /// after the departure), eqs. (C4)–(C6); `None` where impassable at that time.
    pub(super) fn travel_times_at(
        &self,
        a: usize,
        (fi, fk): (usize, usize),
        (ti, tk): (usize, usize),
        clocks: [f64; 3],
    ) -> [Option<f64>; 3] {
        let Some((t, series)) = self
            .currents
            .as_ref()
            .and_then(|t| t.clock.as_ref().map(|s| (t, s)))
        else {
            return [None; 3];
        };
        let (p, q) = (self.field_point(a, fi, fk), self.field_point(a + 1, ti, tk));
        t.cost
            .segment_times_varying(series, p, q, clocks)
            .map(Result::ok)
    }
}

/// Refuses currents on a geographic grid (the field's x and y are metres), node depths the
/// field does not cover, and a start or goal without a current.
pub(super) fn check_currents(
    spec: &SeaSpec,
    grid: &SeaGrid,
    frame: &SeaFrame,
    currents: &TimeObjective,
) -> Result<(), EnvError> {
    if spec.cell_units != CellUnits::Metres {
        return Err(invalid(
            "currents",
            "a current field needs cell_units = \"metres\": its x and y are the grid's map coordinates in metres".into(),
        ));
    }
    let depths = (0..frame.levels())
        .map(|k| frame.depth_of_level(k))
        .chain([spec.frame.start.depth_m, spec.frame.goal.depth_m]);
    let (min, max) = depths.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
        (lo.min(d), hi.max(d))
    });
    currents.field.check_depths(min, max)?;
    for (name, p) in [("start", frame.start()), ("goal", frame.goal())] {
        let (east, north) = grid.to_map(p[0], p[1]);
        if currents.field.current([east, north, p[2]]).is_none() {
            return Err(invalid(
                "currents",
                format!(
                    "the {name} (east {east}, north {north}, depth {} m) has no current: land, below the field's seabed or outside it",
                    -p[2]
                ),
            ));
        }
    }
    Ok(())
}
