//! A path of a built scenario as a [`Route`]: its nodes (all, or those waypoint thinning keeps),
//! each with WGS 84 coordinates through the scenario's [`RouteFrame`], metres from the start,
//! depth, and under a time objective the arrival time from the departure.

use acs3d_engine::{Objective, Scenario, thin};
use anyhow::Result;

use super::route::{Route, RouteFormat, Waypoint};
use crate::input::georef::RouteFrame;
use crate::support::error::input;

/// What a route is made from besides the path: its title line and the thinning tolerance.
pub struct RouteRequest<'a> {
    pub title: String,
    pub format: &'a dyn RouteFormat,
    /// `--simplify-m`: drop nodes less than this many metres from the leg replacing them.
    pub simplify_m: Option<f64>,
}

/// The route of `slots` (a feasible path of `scenario`) in `frame`. Refused in one line when
/// the format needs longitude and latitude and the frame has none, or a point lies outside
/// the CRS's valid area.
pub fn route_of(
    frame: &RouteFrame,
    scenario: &Scenario,
    slots: &[u32],
    request: &RouteRequest<'_>,
) -> Result<Route> {
    let format = request.format;
    let geographic = format.geographic();
    if geographic {
        frame.require_wgs84(&format!("--format {}", format.name()))?;
    }
    let (planes, leg_costs) = match request.simplify_m {
        Some(tolerance) => {
            let thinned = thin(scenario, slots, tolerance)
                .map_err(|e| input(format!("--simplify-m {tolerance}: {e}")))?;
            (thinned.planes, thinned.leg_costs)
        }
        None => {
            // Each leg timed when the path reaches it (currents that change with time; the
            // edge cost otherwise), so that the times add up to the path's cost.
            let mut clock = 0.0;
            let costs = (0..slots.len() - 1)
                .map(|a| {
                    let (from, to) = (slots[a] as usize, slots[a + 1] as usize);
                    let cost = scenario
                        .edge_cost_at(a, from, to, clock)
                        .unwrap_or_else(|| scenario.edge_cost(a, from, to));
                    clock += cost;
                    cost
                })
                .collect();
            ((0..slots.len()).collect(), costs)
        }
    };
    let map = |plane: usize| scenario.map_position(plane, slots[plane] as usize);
    let origin = map(0);
    let timed = scenario.objective() == Objective::Time;
    let mut waypoints = Vec::with_capacity(planes.len());
    let mut elapsed = 0.0;
    for (n, &plane) in planes.iter().enumerate() {
        let [east, north, elevation_m] = map(plane);
        let lon_lat = match frame.lon_lat(east, north) {
            Ok(ll) => ll,
            Err(why) if geographic => {
                return Err(input(format!(
                    "scenario {}: path node {plane}: {why}",
                    frame.scenario
                )));
            }
            // A local-metre format only mentions where the start is.
            Err(_) => None,
        };
        if n > 0 {
            elapsed += leg_costs[n - 1];
        }
        waypoints.push(Waypoint {
            lon_lat,
            local_m: frame.local_m((east, north), (origin[0], origin[1])),
            elevation_m,
            elapsed_s: timed.then_some(elapsed),
        });
    }
    let cost: f64 = leg_costs.iter().sum();
    let unit = scenario.unit();
    let kept = if planes.len() < slots.len() {
        format!(
            "{} waypoints of the path's {} (--simplify-m {} m)",
            planes.len(),
            slots.len(),
            request.simplify_m.unwrap_or(0.0)
        )
    } else {
        format!("{} waypoints, every node of the path", planes.len())
    };
    Ok(Route {
        title: request.title.clone(),
        description: format!("acs3d route, cost {cost:.6} {unit}; {kept}"),
        waypoints,
        cost,
        departure_s: frame.departure_s.filter(|_| timed),
        speed_mps: frame.speed_mps,
        frame: frame.describe_metres(),
    })
}
