//! The CF `grid_mapping` of a NetCDF sea floor: the name of the variable that the sea floor's
//! `grid_mapping` attribute names, and that variable's attributes as text or numbers, for the
//! CRS of its projection x and y (`input::crs`).

use std::path::Path;

use super::{CfError, Reader, SEA_FLOOR_STANDARD_NAME, attribute_text};

/// One attribute of a grid-mapping variable: its name, and its value as text or as numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct MappingAttribute {
    pub name: String,
    pub text: Option<String>,
    pub numbers: Option<Vec<f64>>,
}

/// The sea floor's grid mapping: the variable's name and attributes; `None` when the sea floor
/// has no `grid_mapping` attribute.
pub fn sea_floor_grid_mapping(
    path: &Path,
) -> Result<Option<(String, Vec<MappingAttribute>)>, CfError> {
    let shown = path.display().to_string();
    // Only the header is needed: the file is opened, never read whole.
    let file = super::open(path)?;
    let reader = Reader {
        path: &shown,
        file: &file,
    };
    let floor = reader.find(None, &[SEA_FLOOR_STANDARD_NAME], "terrain")?;
    let Some(name) = attribute_text(floor, "grid_mapping") else {
        return Ok(None);
    };
    let mapping = reader.find(Some(&name), &[], "grid_mapping")?;
    let attributes = mapping
        .attributes()
        .iter()
        .map(|a| MappingAttribute {
            name: a.name.clone(),
            text: a.value.as_string().map(|s| s.trim().to_string()),
            numbers: a.value.as_f64_vec(),
        })
        .collect();
    Ok(Some((name, attributes)))
}
