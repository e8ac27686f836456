//! The engine's error types: bad terrain, bad scenario, bad parameters, unsupported variants.

use thiserror::Error;

/// What is wrong with a terrain table (CSV matrix or ESRI ASCII grid).
///
/// Lines and columns are 1-based, as an editor shows them.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TerrainError {
    #[error("terrain is empty: no numeric rows")]
    Empty,
    #[error("terrain line {line}: {found} values, expected {expected} (ragged table)")]
    Ragged {
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("terrain line {line}, column {column}: '{text}' is not a number")]
    NonNumeric {
        line: usize,
        column: usize,
        text: String,
    },
    #[error("terrain line {line}, column {column}: value '{text}' is not finite")]
    NotFinite {
        line: usize,
        column: usize,
        text: String,
    },
    #[error("ESRI ASCII header, line {line}: {message}")]
    AscHeader { line: usize, message: String },
    #[error(
        "ESRI ASCII grid: cell at row {row}, column {column} is NODATA ({value}); fill it or crop the grid"
    )]
    NoData {
        row: usize,
        column: usize,
        value: f64,
    },
    #[error(
        "terrain grid: {found} values, expected rows × columns = {expected} (ESRI ASCII: nrows × ncols)"
    )]
    AscCount { expected: usize, found: usize },
}

/// Everything the engine can refuse. Each message names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EngineError {
    // Transparent: with `{0}` and a source, a report of the chain said the text twice.
    #[error(transparent)]
    Terrain(#[from] TerrainError),
    #[error(transparent)]
    Sea(#[from] crate::sea::SeaError),
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("invalid scenario field {field}: {message}")]
    InvalidScenario { field: String, message: String },
    #[error("unknown scenario '{0}' (try `acs3d scenarios`)")]
    UnknownScenario(String),
    #[error("variant {variant} cannot run on scenario {scenario}: {reason}")]
    UnsupportedVariant {
        variant: String,
        scenario: String,
        reason: &'static str,
    },
    #[error(
        "scenario {scenario} needs an estimated {} to build and run, above the limit of {} (max_memory)",
        size(*estimate_bytes),
        size(*limit_bytes)
    )]
    TooLarge {
        scenario: String,
        estimate_bytes: u64,
        limit_bytes: u64,
    },
    #[error("scenario {scenario} has no feasible path from start to goal")]
    NoFeasiblePath { scenario: String },
    /// The build's observer asked it to stop ([`crate::BuildProgress::cancelled`]).
    #[error("the build of scenario {scenario} was cancelled")]
    Cancelled { scenario: String },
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

#[cfg(test)]
mod tests {
    #[test]
    fn memory_sizes_in_messages_use_the_largest_fitting_unit() {
        assert_eq!(super::size(512), "512 bytes");
        assert_eq!(super::size(3 << 19), "1.5 MiB");
        assert_eq!(super::size(4 << 30), "4.0 GiB");
    }
}
