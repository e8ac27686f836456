//! Checks of file values made before anything is built from them: names (they become folder
//! and file names), arrays of exactly the length a key takes, and the size of a synthetic
//! seabed against the memory limit.

use std::path::Path;

use anyhow::Result;
use serde::Deserialize;

use crate::error::input;

/// Refuses a `synthetic = [planes, lateral, levels]` seabed before its terrain is made: its
/// planes × lateral heights (8 bytes each) and the build's first per-node tables
/// (planes × lateral × levels nodes) must fit within `limit` bytes; a size such as
/// `[1000000, 1000000, 1000]` once aborted the process in that allocation, whatever the limit.
pub fn check_synthetic(
    path: &Path,
    text: &str,
    [planes, lateral, levels]: [usize; 3],
    limit: u64,
) -> Result<()> {
    let where_ = match text.find("synthetic") {
        Some(offset) => {
            let (line, column) = crate::error::line_column(text, offset);
            format!("{}:{line}:{column}", path.display())
        }
        None => path.display().to_string(),
    };
    let nodes = (planes as u128) * (lateral as u128) * (levels as u128);
    let bytes = (planes as u128 * lateral as u128 * 8).max(nodes * 49);
    if planes < 2 || lateral == 0 || levels == 0 {
        return Err(input(format!(
            "{where_}: synthetic = [{planes}, {lateral}, {levels}]: needs at least 2 planes, 1 lateral cell and 1 level"
        )));
    }
    if bytes > u128::from(limit) {
        return Err(input(format!(
            "{where_}: synthetic = [{planes}, {lateral}, {levels}]: {nodes} nodes need at least {bytes} bytes, above the limit of {limit} bytes (--max-memory)"
        )));
    }
    Ok(())
}

/// A TOML array of exactly `N` values. serde reads a tuple or a fixed array from a longer array
/// and ignores the rest, so `start = [1, 5, 3, 9]` was once taken as `(1, 5, 3)`.
#[derive(Debug, Clone, Copy)]
pub struct Exact<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de> + Copy, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let values = Vec::<T>::deserialize(d)?;
        let array: [T; N] = values.as_slice().try_into().map_err(|_| {
            let expected = format!("exactly {N} numbers");
            serde::de::Error::invalid_length(values.len(), &expected.as_str())
        })?;
        Ok(Exact(array))
    }
}

impl<T: Copy> From<Exact<T, 2>> for (T, T) {
    fn from(Exact([a, b]): Exact<T, 2>) -> Self {
        (a, b)
    }
}

impl<T: Copy> From<Exact<T, 3>> for (T, T, T) {
    fn from(Exact([a, b, c]): Exact<T, 3>) -> Self {
        (a, b, c)
    }
}

/// Characters allowed in scenario, variant and experiment names (they go into CSV and folders).
pub fn check_name(what: &str, name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+'));
    if !ok {
        return Err(input(format!(
            "{what} '{}' must be non-empty and use only letters, digits, '-', '_', '.', '+'",
            name.escape_debug()
        )));
    }
    let length = name.chars().count();
    if length > MAX_NAME_LEN {
        let head: String = name.chars().take(24).collect();
        return Err(input(format!(
            "{what} '{head}…' is {length} characters long: at most {MAX_NAME_LEN}"
        )));
    }
    Ok(())
}

/// Longest name of a scenario, variant, experiment or tuning: names become folder and file
/// names (`figures/sweep_<scenario>_a12_<variant>.png`, at most 255 bytes on common file
/// systems; a 300-character name once failed in `plot` with "File name too long").
pub const MAX_NAME_LEN: usize = 100;
