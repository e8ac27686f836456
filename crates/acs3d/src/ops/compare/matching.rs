//! Run groups (scenario × variant × cell) and which baseline groups a variant group is compared
//! with; the parameters compared are the registry's (`match_columns`).

use std::collections::HashMap;

use super::load::Run;
use super::match_columns;
use crate::tables::rows::CellKey;

/// The runs of one scenario × variant × cell, as indices into the runs.
pub(super) struct Group {
    pub(super) scenario: String,
    pub(super) variant: String,
    pub(super) cell: String,
    pub(super) runs: Vec<usize>,
}

/// Groups by (scenario, variant, cell) in order of first appearance; runs in run-id order.
pub(super) fn group_runs(runs: &[Run]) -> Vec<Group> {
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by_key(|&i| runs[i].run_id);
    let mut groups: Vec<Group> = Vec::new();
    let mut index: HashMap<(&str, &str, &str), usize> = HashMap::new();
    for i in order {
        let r = &runs[i];
        let key = (r.scenario.as_str(), r.variant.as_str(), r.cell.as_str());
        let g = *index.entry(key).or_insert_with(|| {
            groups.push(Group {
                scenario: r.scenario.clone(),
                variant: r.variant.clone(),
                cell: r.cell.clone(),
                runs: Vec::new(),
            });
            groups.len() - 1
        });
        groups[g].runs.push(i);
    }
    groups
}

/// The parameters of a group: those of its first run (runs of one cell share them).
pub(super) fn group_params<'a>(runs: &'a [Run], g: &Group) -> &'a [String] {
    &runs[g.runs[0]].params
}

fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

fn cell_has_key(cell: &str, key: &str) -> bool {
    cell.parse::<CellKey>().is_ok_and(|c| c.has(key))
}

/// The value of `key` in a cell key, if it has one.
fn cell_value(cell: &str, key: &str) -> Option<String> {
    let cell = cell.parse::<CellKey>().ok()?;
    cell.pairs()
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.clone())
}

/// Whether a variant group (parameters `vp`, cell `variant_cell`) matches a baseline group
/// (parameters `bp`, cell `baseline_cell`), see the module docs. A parameter without a runs.csv
/// column (`dead_ends`) is known only from the cell keys: where both cells have it, it must agree,
/// so that a `dead_ends=prune` cell is not compared with a `dead_ends=die` one. So with the
/// scenario axis `departure`: a run leaving at 06:00 is compared with the baseline leaving then.
pub(super) fn parameters_match_with(
    vp: &[String],
    variant_cell: &str,
    bp: &[String],
    baseline_cell: &str,
) -> bool {
    let keyed_only = crate::input::registry::axes()
        .filter(|p| p.column == acs3d_engine::params::Column::Never)
        .map(|p| p.name)
        .chain([crate::input::registry::DEPARTURE_AXIS])
        .all(|name| {
            match (
                cell_value(variant_cell, name),
                cell_value(baseline_cell, name),
            ) {
                (Some(a), Some(b)) => a == b,
                _ => true,
            }
        });
    if !keyed_only {
        return false;
    }
    let columns = match_columns();
    let critical_t = columns.iter().position(|c| *c == "critical_t");
    let scheduled = critical_t.is_some_and(|i| !vp[i].is_empty());
    columns.iter().enumerate().all(|(i, name)| {
        // A parameter that does not apply to one side (t for a constant β, the ACS parameters
        // for the book program) is not compared.
        if bp[i].is_empty() || vp[i].is_empty() {
            return true;
        }
        if *name == "beta" && scheduled && !cell_has_key(variant_cell, "beta") {
            return true;
        }
        same_value(&vp[i], &bp[i])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parameter columns (in [`match_columns`] order) with the given values, the rest empty.
    fn columns_with(values: &[(&str, &str)]) -> Vec<String> {
        match_columns()
            .iter()
            .map(|c| {
                values
                    .iter()
                    .find(|(k, _)| k == c)
                    .map_or(String::new(), |(_, v)| (*v).to_string())
            })
            .collect()
    }

    #[test]
    fn cells_that_differ_only_in_tau0_or_backward_share_do_not_match() {
        let base = [("ants", "20"), ("q0", "0.9"), ("tau0", "auto")];
        let baseline = columns_with(&base);
        assert!(parameters_match_with(
            &columns_with(&base),
            "default",
            &baseline,
            "default"
        ));
        let other_tau0 = columns_with(&[("ants", "20"), ("q0", "0.9"), ("tau0", "0.01")]);
        assert!(!parameters_match_with(
            &other_tau0,
            "tau0=0.01",
            &baseline,
            "default"
        ));
        let a = columns_with(&[("ants", "20"), ("backward_share", "0.25")]);
        let b = columns_with(&[("ants", "20"), ("backward_share", "0.5")]);
        assert!(!parameters_match_with(
            &a,
            "backward_share=0.25",
            &b,
            "default"
        ));
        // A start-only baseline has no backward share: it matches any two-ended cell.
        assert!(parameters_match_with(
            &a,
            "backward_share=0.25",
            &columns_with(&[("ants", "20")]),
            "default"
        ));
    }

    #[test]
    fn dead_ends_known_only_from_the_cell_keys_must_agree_where_both_have_it() {
        let p = columns_with(&[("ants", "20"), ("q0", "0.9")]);
        assert!(parameters_match_with(
            &p,
            "dead_ends=prune",
            &p,
            "dead_ends=prune"
        ));
        assert!(!parameters_match_with(
            &p,
            "dead_ends=prune",
            &p,
            "dead_ends=die"
        ));
        // A baseline cell without the key (dead_ends not a grid axis there) matches either.
        assert!(parameters_match_with(&p, "dead_ends=die", &p, "default"));
    }

    #[test]
    fn departures_known_only_from_the_cell_keys_must_agree() {
        let p = columns_with(&[("ants", "20"), ("q0", "0.9")]);
        let early = "departure=2015-11-16T00:00:00Z";
        let late = "departure=2015-11-16T06:00:00Z";
        assert!(parameters_match_with(&p, early, &p, early));
        assert!(!parameters_match_with(&p, early, &p, late));
        assert!(parameters_match_with(
            &p,
            "departure=2015-11-16T06:00:00Z;critical_t=100",
            &p,
            late
        ));
    }
}
