//! The memory budget of a build and a run: the bytes each node and each allowed-set entry cost,
//! and the refusals of grids too large to index or to fit the limit, checked before anything
//! large is allocated (by the layered graph, and by a sea-level frame before its band check).

use thiserror::Error;

/// What the memory budget refuses: a grid it cannot index, or a scenario above the memory limit.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BudgetError {
    #[error("invalid scenario field grid: {message}")]
    InvalidGrid { message: String },
    #[error(
        "scenario {scenario} needs an estimated {} to build and run, above the limit of {} (max_memory)",
        sizes(*estimate_bytes, *limit_bytes).0,
        sizes(*estimate_bytes, *limit_bytes).1
    )]
    TooLarge {
        scenario: String,
        estimate_bytes: u64,
        limit_bytes: u64,
    },
}

/// A byte count for messages: GiB or MiB with one decimal, or bytes below 1 MiB.
fn size(bytes: u64) -> String {
    const MIB: u64 = 1 << 20;
    if bytes >= 1 << 30 {
        format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
    } else if bytes >= MIB {
        format!("{:.1} MiB", bytes as f64 / MIB as f64)
    } else {
        format!("{bytes} bytes")
    }
}

/// The bytes one allowed-set entry (a source's candidate) costs across a build and one run:
/// forward and backward masks, edge pheromone, two cached η^β rows and the scenario's shared
/// goal-heuristic exponents of two directions (f32 each).
pub(crate) const BYTES_PER_ENTRY: u64 = 1 + 1 + 4 + 8 + 8;
/// Per node: activity, windows, offsets and exception starts of two directions, the bounding
/// boxes the backward sets are transposed through, cached positions and 24 bytes once held by
/// cached grid labels (asked of the environment since; kept so that no estimate moves), the optimum's
/// parents and two costs, node pheromone, meeting records, the goal heuristic's distances to the
/// goal and to the start (f64 each), the cells of the scenario's shared rows of exponents in
/// two directions ([`SHARED_EXPONENT_CELL`] each) and the deposited-edge lists of AS and MMAS
/// (colony/touched.rs: at most 8 bytes per source).
pub(crate) const BYTES_PER_NODE: u64 =
    1 + 2 * (8 + 8 + 8 + 1) + 8 + 48 + 4 + 16 + 4 + 2 * 16 + 2 * 8 + 2 * SHARED_EXPONENT_CELL + 8;

/// One source's cell of the shared goal-heuristic exponents (colony/eta.rs): the reference, the
/// row's pointer and length, and the once-state.
pub(crate) const SHARED_EXPONENT_CELL: u64 = 32;

/// Rows of η^β the goal heuristic keeps for the β in force while β follows the schedule
/// (colony/eta.rs), each at most one plane of slots (f32).
pub(crate) const RECENT_ETA_ROWS: usize = 64;

/// The node count of `planes` planes of `ni` × `nk` nodes, refused before anything is allocated
/// for them: each axis below 65535 (windows hold 16-bit indices), no overflow, and every
/// per-node table of the build and a run ([`BYTES_PER_NODE`], the part of the full estimate known
/// from the sizes alone) within `limit` bytes. It once counted only the 49 bytes allocated
/// first, so a scenario refused at 238 GiB was first let through at 9 GiB.
pub(crate) fn check_nodes(
    name: &str,
    planes: usize,
    (ni, nk): (usize, usize),
    limit: u64,
) -> Result<usize, BudgetError> {
    let grid = |message: String| BudgetError::InvalidGrid { message };
    if ni >= u16::MAX as usize || nk >= u16::MAX as usize {
        return Err(grid(format!(
            "{ni} × {nk} nodes per plane: each axis must stay below 65535"
        )));
    }
    let nodes = planes
        .checked_mul(ni * nk)
        .filter(|&n| (n as u64).checked_mul(BYTES_PER_NODE).is_some())
        .ok_or_else(|| grid(format!("{planes} planes of {ni} × {nk} nodes overflow")))?;
    let recent_rows = (RECENT_ETA_ROWS * ni * nk * 4) as u64;
    check_memory(name, nodes as u64 * BYTES_PER_NODE + recent_rows, limit)?;
    Ok(nodes)
}

/// Two byte counts for one message: in bytes both when their rounded sizes would read the same
/// (a limit just below the estimate), else [`size`] each.
fn sizes(estimate: u64, limit: u64) -> (String, String) {
    let (e, l) = (size(estimate), size(limit));
    if e == l {
        (format!("{estimate} bytes"), format!("{limit} bytes"))
    } else {
        (e, l)
    }
}

/// Refuses a scenario estimated to need more than `limit` bytes.
pub(crate) fn check_memory(name: &str, estimate: u64, limit: u64) -> Result<(), BudgetError> {
    if estimate > limit {
        return Err(BudgetError::TooLarge {
            scenario: name.to_string(),
            estimate_bytes: estimate,
            limit_bytes: limit,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_sizes_in_messages_use_the_largest_fitting_unit() {
        assert_eq!(size(512), "512 bytes");
        assert_eq!(size(3 << 19), "1.5 MiB");
        assert_eq!(size(4 << 30), "4.0 GiB");
        assert_eq!(
            sizes(3 << 20, 1 << 20),
            ("3.0 MiB".into(), "1.0 MiB".into())
        );
        let close = sizes((3 << 20) + 1, 3 << 20);
        assert_eq!(close, ("3145729 bytes".into(), "3145728 bytes".into()));
    }
}
