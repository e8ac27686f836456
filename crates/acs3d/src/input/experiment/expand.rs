//! An experiment expanded: the grid cells of a variant, and every run in canonical order.

use acs3d_engine::{Algorithm, ColonyParams};

use super::{Cell, Departure, Experiment, RunSpec, run_seed};
use crate::input::cell_key::CellKey;
use crate::input::registry::{DEPARTURE_AXIS, GridAxes};

impl Experiment {
    /// Whether variant `v` runs on scenario `s` (a variant may name the scenarios it runs on).
    pub fn applies(&self, s: usize, v: usize) -> bool {
        self.variants[v]
            .only
            .as_ref()
            .is_none_or(|only| only.contains(&s))
    }

    /// The grid axes that no listed variant reads (`alpha` with only ACS variants): accepted,
    /// since they change nothing, but worth a warning (they once passed silently).
    pub fn unused_axes(&self) -> Vec<&'static str> {
        self.grid
            .0
            .iter()
            .filter(|a| {
                !self
                    .variants
                    .iter()
                    .any(|v| a.param.applies.to(&v.algorithm))
            })
            .map(|a| a.param.name)
            .collect()
    }

    /// Number of scenarios variant `v` runs on.
    pub fn scenario_count(&self, v: usize) -> usize {
        (0..self.scenarios.len())
            .filter(|&s| self.applies(s, v))
            .count()
    }

    /// Number of runs.
    pub fn run_count(&self) -> usize {
        self.cell_count() * self.seed_indices.len()
    }

    /// Number of cells over scenarios × variants.
    pub fn cell_count(&self) -> usize {
        (0..self.variants.len())
            .map(|v| self.cells[v].len() * self.scenario_count(v))
            .sum()
    }

    /// Every run in canonical order: scenario, variant, cell, seed.
    pub fn runs(&self) -> impl Iterator<Item = RunSpec> + '_ {
        let seeds = &self.seed_indices;
        let master = self.master_seed;
        (0..self.scenarios.len())
            .flat_map(move |s| {
                (0..self.variants.len())
                    .filter(move |&v| self.applies(s, v))
                    .flat_map(move |v| {
                        (0..self.cells[v].len()).flat_map(move |c| {
                            seeds.iter().map(move |&seed_index| (s, v, c, seed_index))
                        })
                    })
            })
            .enumerate()
            .map(move |(id, (scenario, variant, cell, seed_index))| RunSpec {
                id,
                scenario,
                variant,
                cell,
                seed_index,
                seed: run_seed(master, seed_index),
            })
    }
}

/// The cells of a variant: the product of the axes that apply to it (first axis outermost).
pub fn expand_cells(algorithm: &Algorithm, fixed: &ColonyParams, g: &GridAxes) -> Vec<Cell> {
    let axes: Vec<_> =
        g.0.iter()
            .filter(|a| a.param.applies.to(algorithm))
            .collect();
    if axes.is_empty() {
        return vec![Cell {
            key: CellKey::default_cell(),
            params: fixed.clone(),
            departure: None,
        }];
    }
    let mut cells: Vec<(CellKey, ColonyParams)> = vec![(CellKey::default_cell(), fixed.clone())];
    for axis in axes {
        let mut next = Vec::with_capacity(cells.len() * axis.values.len());
        for (keys, params) in &cells {
            for &value in &axis.values {
                let mut p = params.clone();
                (axis.param.set)(&mut p, value);
                next.push((keys.with(axis.param.name, value), p));
            }
        }
        cells = next;
    }
    cells
        .into_iter()
        .map(|(key, params)| Cell {
            key,
            params,
            departure: None,
        })
        .collect()
}

/// `cells` once per departure (the departure outermost, first in the cell key:
/// `departure=2015-11-16T06:00:00Z;q0=0.9`); `cells` as they are without departures.
pub fn with_departures(cells: Vec<Cell>, departures: &[Departure]) -> Vec<Cell> {
    if departures.is_empty() {
        return cells;
    }
    let mut out = Vec::with_capacity(cells.len() * departures.len());
    for (d, departure) in departures.iter().enumerate() {
        for cell in &cells {
            let key = cell.key.pairs().iter().fold(
                CellKey::default().with(DEPARTURE_AXIS, &departure.label),
                |k, (n, v)| k.with(n, v),
            );
            out.push(Cell {
                key,
                params: cell.params.clone(),
                departure: Some(d),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cells of a preset over `g`, from the default parameters.
    fn preset_cells(preset: &str, g: &GridAxes) -> Vec<Cell> {
        expand_cells(
            &Algorithm::preset(preset).unwrap(),
            &ColonyParams::default(),
            g,
        )
    }

    #[test]
    fn critical_t_does_not_multiply_constant_beta_variants() {
        use acs3d_engine::params::Value;
        let g = GridAxes::from_pairs(&[
            ("q0", &[Value::Real(0.5), Value::Real(0.9)]),
            (
                "critical_t",
                &[Value::Int(50), Value::Int(100), Value::Int(200)],
            ),
        ])
        .unwrap();
        let basic = preset_cells("basic", &g);
        let improved = preset_cells("improved", &g);
        assert_eq!(basic.len(), 2);
        assert_eq!(improved.len(), 6);
        assert_eq!(basic[1].key.to_string(), "q0=0.9");
        assert_eq!(improved[1].key.to_string(), "q0=0.5;critical_t=100");
        assert_eq!(improved[1].params.critical_t, 100);
        let book = expand_cells(&Algorithm::Book, &ColonyParams::default(), &g);
        assert_eq!(book.len(), 1);
        assert_eq!(book[0].key.to_string(), "default");
    }

    #[test]
    fn tau0_and_backward_share_are_grid_axes_of_the_variants_they_apply_to() {
        use acs3d_engine::params::Value;
        let g = GridAxes::from_pairs(&[
            ("backward_share", &[Value::Real(0.25), Value::Real(0.5)]),
            ("tau0", &[Value::Auto, Value::Real(0.01)]),
        ])
        .unwrap();
        let basic = preset_cells("basic", &g);
        let improved = preset_cells("improved", &g);
        let keys = |cells: &[Cell]| cells.iter().map(|c| c.key.to_string()).collect::<Vec<_>>();
        assert_eq!(keys(&basic), ["tau0=auto", "tau0=0.01"]);
        assert_eq!(improved.len(), 4);
        assert_eq!(improved[3].key.to_string(), "tau0=0.01;backward_share=0.5");
        assert_eq!(improved[3].params.tau0, Some(0.01));
        assert_eq!(improved[3].params.backward_share, 0.5);
    }

    #[test]
    fn departures_are_the_outermost_axis_and_first_in_the_cell_key() {
        use acs3d_engine::params::Value;
        let g = GridAxes::from_pairs(&[("q0", &[Value::Real(0.5), Value::Real(0.9)])]).unwrap();
        let departures = [
            Departure {
                label: "2015-11-16T00:00:00Z".into(),
                epoch_s: 1_447_632_000.0,
            },
            Departure {
                label: "2015-11-16T06:00:00Z".into(),
                epoch_s: 1_447_653_600.0,
            },
        ];
        let cells = with_departures(preset_cells("basic", &g), &departures);
        let keys: Vec<_> = cells.iter().map(|c| c.key.to_string()).collect();
        assert_eq!(
            keys,
            [
                "departure=2015-11-16T00:00:00Z;q0=0.5",
                "departure=2015-11-16T00:00:00Z;q0=0.9",
                "departure=2015-11-16T06:00:00Z;q0=0.5",
                "departure=2015-11-16T06:00:00Z;q0=0.9",
            ]
        );
        assert_eq!(
            cells.iter().map(|c| c.departure).collect::<Vec<_>>(),
            [Some(0), Some(0), Some(1), Some(1)]
        );
        assert_eq!(cells[3].params.q0, 0.9);
        let plain = with_departures(preset_cells("book", &g), &departures[..1]);
        assert_eq!(plain.len(), 1);
        assert_eq!(plain[0].key.to_string(), "departure=2015-11-16T00:00:00Z");
        let parsed: CellKey = keys[1].parse().unwrap();
        assert_eq!(parsed.to_string(), keys[1]);
    }
}
