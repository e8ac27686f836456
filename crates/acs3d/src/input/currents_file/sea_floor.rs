//! The sea floor of a CF-NetCDF file (`sea_floor_depth_below_sea_level`, ROMS's `h`) as a
//! georeferenced grid of elevations for a sea-level seabed, land where a current field has no
//! surface current.

use std::path::Path;

use acs3d_engine::currents::CurrentField;
use acs3d_engine::terrain::{GeoGrid, GridPlacement};
use netcdf_reader::NcFile;

use super::{BYTES_PER_VALUE_READ, CfError, Reader, axes};

/// The CF standard name of the sea floor's depth below sea level, positive down.
pub const SEA_FLOOR_STANDARD_NAME: &str = "sea_floor_depth_below_sea_level";

/// Bytes each cell of the sea floor holds while read: the values read, and the terrain's
/// elevation (an `Option<f64>`).
const BYTES_PER_CELL: u64 = BYTES_PER_VALUE_READ + 16;

/// Reads a sea floor from disk (see [`decode_sea_floor`]), without a memory limit.
pub fn read_sea_floor(path: &Path, land: Option<&CurrentField>) -> Result<GeoGrid, CfError> {
    read_sea_floor_within(path, land, u64::MAX)
}

/// Reads a sea floor from disk, refused from the header when its grid (read whole: it is the
/// terrain) is estimated to hold more than `max_memory_bytes` while decoded.
pub fn read_sea_floor_within(
    path: &Path,
    land: Option<&CurrentField>,
    max_memory_bytes: u64,
) -> Result<GeoGrid, CfError> {
    let shown = path.display().to_string();
    let file = super::open(path)?;
    sea_floor_of(&shown, &file, land, max_memory_bytes)
}

/// The 2-D variable with standard name [`SEA_FLOOR_STANDARD_NAME`] on evenly spaced projection
/// x and y in metres, as elevations (−depth). Ocean models give land a minimum depth (ROMS: 10 m
/// in NorKyst-800m) rather than a fill value, so where `land` is given, a cell whose grid node
/// has no current at the surface is NODATA: the sea-level seabed never enters it.
pub fn decode_sea_floor(
    path: &str,
    bytes: &[u8],
    land: Option<&CurrentField>,
) -> Result<GeoGrid, CfError> {
    let file = NcFile::from_bytes(bytes).map_err(|e| CfError::NotNetcdf {
        path: path.to_string(),
        message: e.to_string(),
    })?;
    sea_floor_of(path, &file, land, u64::MAX)
}

/// The sea floor of an open file (see [`decode_sea_floor`]).
fn sea_floor_of(
    path: &str,
    file: &NcFile,
    land: Option<&CurrentField>,
    max_memory_bytes: u64,
) -> Result<GeoGrid, CfError> {
    let reader = Reader { path, file };
    let var = reader.find(None, &[SEA_FLOOR_STANDARD_NAME], "terrain")?;
    let cells = reader.values_per_step(var)?;
    reader.check_memory(
        &format!("its sea floor {}", var.name()),
        reader
            .axes_bytes(var)
            .saturating_add(cells.saturating_mul(BYTES_PER_CELL)),
        format!("{cells} cells, {}", reader.shape(var)),
        max_memory_bytes,
    )?;
    let dims = reader.dimensions(var)?;
    if dims.time.is_some() || dims.depth.is_some() {
        return Err(reader.variable_error(var, "must have the dimensions y, x only".into()));
    }
    let decode = reader.decoder(
        var,
        |units| axes::metres_per(&units.to_ascii_lowercase()),
        "metres",
    )?;
    let (xs, ys) = (dims.x.sorted(), dims.y.sorted());
    let (nx, ny) = (xs.len(), ys.len());
    let spacing = |axis: &[f64], name: &str| -> Result<f64, CfError> {
        let step = if axis.len() >= 2 {
            axis[1] - axis[0]
        } else {
            0.0
        };
        let even = step > 0.0
            && axis
                .windows(2)
                .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-6 * step);
        if even {
            Ok(step)
        } else {
            Err(reader.variable_error(
                var,
                format!("its {name} axis must have at least 2 evenly spaced values"),
            ))
        }
    };
    // Spacings first: they refuse axes of fewer than 2 values, which have no first value.
    let (dx, dy) = (spacing(&xs, "x")?, spacing(&ys, "y")?);
    let placement = GridPlacement {
        west: xs[0],
        south: ys[0],
        dx,
        dy,
    };
    let raw = reader.slab(var, None, nx * ny)?;
    // File order of a GeoGrid: the northernmost row first.
    let mut values = Vec::with_capacity(nx * ny);
    for row in 0..ny {
        let j = ny - 1 - row;
        for (i, &x) in xs.iter().enumerate() {
            let depth = decode.apply(raw[dims.y.file_index(j) * nx + dims.x.file_index(i)]);
            let wet = land.is_none_or(|field| field.at(x, ys[j], 0.0).is_some());
            values.push((wet && !depth.is_nan()).then_some(-depth));
        }
    }
    GeoGrid::new(ny, nx, values, placement)
        .map_err(|e| reader.variable_error(var, format!("as a terrain grid: {e}")))
}
