//! Seabed terrain tables: parsing a CSV matrix or an ESRI ASCII grid (plain or georeferenced),
//! and bilinear heights.
//!
//! Over 500 lines because both grid readers share one header parser and its tests live here.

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

/// A rectangular table of heights in metres above the deepest cell (the minimum is 0).
///
/// `height(r, c)` is row `r`, column `c`, both 0-based, in the order the file lists them.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    rows: usize,
    cols: usize,
    heights: Vec<f64>,
    /// The largest height (at least 0), kept because every segment test reads it.
    max_height: f64,
}

impl Terrain {
    /// Builds a terrain from row-major elevations, shifting them so that the deepest cell is 0
    /// (negative elevations are depths, as GEBCO and GIS exports give them; paper §4).
    pub fn from_elevations(
        rows: usize,
        cols: usize,
        elevations: Vec<f64>,
    ) -> Result<Self, TerrainError> {
        if rows == 0 || cols == 0 || elevations.is_empty() {
            return Err(TerrainError::Empty);
        }
        if elevations.len() != rows * cols {
            return Err(TerrainError::AscCount {
                expected: rows * cols,
                found: elevations.len(),
            });
        }
        if let Some(position) = elevations.iter().position(|e| !e.is_finite()) {
            return Err(TerrainError::NotFinite {
                line: position / cols + 1,
                column: position % cols + 1,
                text: elevations[position].to_string(),
            });
        }
        let min = elevations.iter().copied().fold(f64::INFINITY, f64::min);
        let heights: Vec<f64> = elevations.into_iter().map(|e| e - min).collect();
        let max_height = heights.iter().copied().fold(0.0, f64::max);
        Ok(Self {
            rows,
            cols,
            heights,
            max_height,
        })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Height of the table cell at 0-based row `r`, column `c`.
    #[inline]
    pub fn height(&self, r: usize, c: usize) -> f64 {
        self.heights[r * self.cols + c]
    }

    /// Bilinear interpolation at continuous 0-based table coordinates (`r`, `c`), clamped to the
    /// table. At integer coordinates it returns the table value exactly.
    pub fn bilinear(&self, r: f64, c: f64) -> f64 {
        let r = r.clamp(0.0, (self.rows - 1) as f64);
        let c = c.clamp(0.0, (self.cols - 1) as f64);
        let r0 = (r.floor() as usize).min(self.rows.saturating_sub(2));
        let c0 = (c.floor() as usize).min(self.cols.saturating_sub(2));
        let r1 = (r0 + 1).min(self.rows - 1);
        let c1 = (c0 + 1).min(self.cols - 1);
        let fr = r - r0 as f64;
        let fc = c - c0 as f64;
        let h00 = self.height(r0, c0);
        let h01 = self.height(r0, c1);
        let h10 = self.height(r1, c0);
        let h11 = self.height(r1, c1);
        h00 * (1.0 - fr) * (1.0 - fc)
            + h01 * (1.0 - fr) * fc
            + h10 * fr * (1.0 - fc)
            + h11 * fr * fc
    }

    /// The table with rows and columns exchanged.
    pub fn transposed(&self) -> Self {
        let mut heights = Vec::with_capacity(self.heights.len());
        for c in 0..self.cols {
            for r in 0..self.rows {
                heights.push(self.height(r, c));
            }
        }
        Self {
            rows: self.cols,
            cols: self.rows,
            heights,
            max_height: self.max_height,
        }
    }

    /// The largest height of the table (0 for a flat one), computed once when it is built.
    pub fn max_height(&self) -> f64 {
        self.max_height
    }
}

fn parse_value(text: &str, line: usize, column: usize) -> Result<f64, TerrainError> {
    let value: f64 = text.parse().map_err(|_| TerrainError::NonNumeric {
        line,
        column,
        text: text.to_string(),
    })?;
    if !value.is_finite() {
        return Err(TerrainError::NotFinite {
            line,
            column,
            text: text.to_string(),
        });
    }
    Ok(value)
}

/// Parses a CSV matrix of elevations in metres: one row per line, values separated by commas
/// (or semicolons, tabs or spaces), no header. Blank lines are skipped; every row must have the
/// same number of values.
pub fn parse_csv_matrix(text: &str) -> Result<Terrain, TerrainError> {
    let mut values = Vec::new();
    let mut cols = 0;
    let mut rows = 0;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim().trim_start_matches('\u{feff}');
        if trimmed.is_empty() {
            continue;
        }
        let fields: Vec<&str> = trimmed
            .split([',', ';', '\t', ' '])
            .filter(|field| !field.is_empty())
            .collect();
        if rows == 0 {
            cols = fields.len();
        } else if fields.len() != cols {
            return Err(TerrainError::Ragged {
                line,
                expected: cols,
                found: fields.len(),
            });
        }
        for (c, field) in fields.iter().enumerate() {
            values.push(parse_value(field.trim(), line, c + 1)?);
        }
        rows += 1;
    }
    if rows == 0 {
        return Err(TerrainError::Empty);
    }
    Terrain::from_elevations(rows, cols, values)
}

/// Where an ESRI ASCII grid lies in its own map units (metres or degrees, as the file implies).
///
/// `west` and `south` are the centre of the south-west cell (a `xllcorner`/`yllcorner` header is
/// moved half a cell inwards); `dx` and `dy` are the east and north spacings of cell centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPlacement {
    pub west: f64,
    pub south: f64,
    pub dx: f64,
    pub dy: f64,
}

/// A georeferenced ESRI ASCII grid: values as the file gives them (elevations in metres) with
/// NODATA cells kept as "no data", and where the cells lie.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoGrid {
    rows: usize,
    cols: usize,
    /// Row-major, first row northernmost (file order); NaN marks NODATA.
    values: Vec<f64>,
    pub placement: GridPlacement,
}

impl GeoGrid {
    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The value of file row `r` (0 = northernmost), column `c` (0 = westernmost); `None` for NODATA.
    pub fn value(&self, r: usize, c: usize) -> Option<f64> {
        let v = self.values[r * self.cols + c];
        (!v.is_nan()).then_some(v)
    }

    /// Builds a grid from file-order values (`None` = NODATA), checking the sizes and spacings.
    pub fn new(
        rows: usize,
        cols: usize,
        values: Vec<Option<f64>>,
        placement: GridPlacement,
    ) -> Result<Self, TerrainError> {
        if rows == 0 || cols == 0 {
            return Err(TerrainError::Empty);
        }
        if values.len() != rows * cols {
            return Err(TerrainError::AscCount {
                expected: rows * cols,
                found: values.len(),
            });
        }
        for (name, value) in [("dx", placement.dx), ("dy", placement.dy)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TerrainError::AscHeader {
                    line: 1,
                    message: format!("{name} '{value}' must be a positive number"),
                });
            }
        }
        if let Some(position) = values
            .iter()
            .position(|v| v.is_some_and(|v| !v.is_finite()))
        {
            return Err(TerrainError::NotFinite {
                line: position / cols + 1,
                column: position % cols + 1,
                text: format!("{:?}", values[position]),
            });
        }
        let values = values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        Ok(Self {
            rows,
            cols,
            values,
            placement,
        })
    }
}

/// The header and values of an ESRI ASCII grid, as read.
struct AscFile {
    nrows: usize,
    ncols: usize,
    placement: GridPlacement,
    has_cellsize: bool,
    /// File order; NODATA cells are `None`.
    values: Vec<Option<f64>>,
}

/// Reads an ESRI ASCII grid. With `refuse_nodata` the first NODATA cell is an error (today's
/// seabeds have no use for holes); otherwise such cells come back as `None`.
fn read_asc(text: &str, refuse_nodata: bool) -> Result<AscFile, TerrainError> {
    let mut ncols = None;
    let mut nrows = None;
    let mut xll: Option<(f64, bool)> = None;
    let mut yll: Option<(f64, bool)> = None;
    let mut cellsize = None;
    let mut dx = None;
    let mut dy = None;
    let mut nodata = None;
    let mut lines = text.lines().enumerate().peekable();
    let mut data_start_line = 0;
    let mut seen: Vec<(String, usize)> = Vec::new();
    while let Some(&(index, raw)) = lines.peek() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            lines.next();
            continue;
        }
        let mut parts = trimmed.split_whitespace();
        let key = parts.next().unwrap_or_default();
        // A row of data may begin with a letter (`nan`, `inf`): a number ends the header, and
        // is then refused as a value, with its row and column, not as an unknown key.
        if !key
            .chars()
            .next()
            .is_some_and(|ch| ch.is_ascii_alphabetic())
            || key.parse::<f64>().is_ok()
        {
            data_start_line = line;
            break;
        }
        let value_text = parts.next().ok_or_else(|| TerrainError::AscHeader {
            line,
            message: format!("key '{key}' has no value"),
        })?;
        if parts.next().is_some() {
            return Err(TerrainError::AscHeader {
                line,
                message: format!("key '{key}' has more than one value"),
            });
        }
        let number = |what: &str| -> Result<f64, TerrainError> {
            value_text
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| TerrainError::AscHeader {
                    line,
                    message: format!("{what} '{value_text}' is not a number"),
                })
        };
        let count = |what: &str| -> Result<usize, TerrainError> {
            value_text
                .parse::<usize>()
                .ok()
                .filter(|&v| v > 0)
                .ok_or_else(|| TerrainError::AscHeader {
                    line,
                    message: format!("{what} '{value_text}' is not a positive whole number"),
                })
        };
        let spacing = |what: &str| -> Result<f64, TerrainError> {
            let value = number(what)?;
            if value <= 0.0 {
                return Err(TerrainError::AscHeader {
                    line,
                    message: format!("{what} '{value_text}' must be positive"),
                });
            }
            Ok(value)
        };
        let lower = key.to_ascii_lowercase();
        // One value per key: a repeated key (or a corner and a centre) is refused rather than
        // silently won by its last line.
        let slot = match lower.as_str() {
            "xllcenter" => "xllcorner",
            "yllcenter" => "yllcorner",
            other => other,
        };
        if let Some(&(_, first)) = seen.iter().find(|(k, _)| *k == slot) {
            return Err(TerrainError::AscHeader {
                line,
                message: format!("key '{key}' is given again (first on line {first})"),
            });
        }
        seen.push((slot.to_string(), line));
        match lower.as_str() {
            "ncols" => ncols = Some(count("ncols")?),
            "nrows" => nrows = Some(count("nrows")?),
            "xllcorner" | "xllcenter" => xll = Some((number(key)?, lower == "xllcenter")),
            "yllcorner" | "yllcenter" => yll = Some((number(key)?, lower == "yllcenter")),
            "cellsize" => cellsize = Some(spacing("cellsize")?),
            "dx" => dx = Some(spacing("dx")?),
            "dy" => dy = Some(spacing("dy")?),
            "nodata_value" => nodata = Some(number("NODATA_value")?),
            other => {
                return Err(TerrainError::AscHeader {
                    line,
                    message: format!("unknown header key '{other}'"),
                });
            }
        }
        lines.next();
    }
    let header_line = data_start_line.max(1);
    let missing = |key: &str| TerrainError::AscHeader {
        line: header_line,
        message: format!("missing header key '{key}'"),
    };
    let ncols = ncols.ok_or_else(|| missing("ncols"))?;
    let nrows = nrows.ok_or_else(|| missing("nrows"))?;
    let (x, x_is_centre) = xll.ok_or_else(|| missing("xllcorner"))?;
    let (y, y_is_centre) = yll.ok_or_else(|| missing("yllcorner"))?;
    let (dx, dy) = match (cellsize, dx, dy) {
        (Some(size), None, None) => (size, size),
        (None, Some(dx), Some(dy)) => (dx, dy),
        (None, None, None) => return Err(missing("cellsize")),
        (None, Some(_), None) => return Err(missing("dy")),
        (None, None, Some(_)) => return Err(missing("dx")),
        (Some(_), _, _) => {
            return Err(TerrainError::AscHeader {
                line: header_line,
                message: "give either cellsize or dx and dy, not both".into(),
            });
        }
    };
    let expected = nrows.checked_mul(ncols).ok_or(TerrainError::AscHeader {
        line: header_line,
        message: format!("nrows × ncols = {nrows} × {ncols} is too large"),
    })?;
    // The header's count is only a claim: the text holds at most one value per two bytes, so
    // no header (`ncols 1000000000000`) makes this allocate more than the file already takes.
    let mut values = Vec::with_capacity(expected.min(text.len() / 2 + 1));
    for (index, raw) in lines {
        for (c, field) in raw.split_whitespace().enumerate() {
            let value = parse_value(field, index + 1, c + 1)?;
            let is_nodata = values.len() < expected && nodata == Some(value);
            if is_nodata && refuse_nodata {
                let cell = values.len();
                return Err(TerrainError::NoData {
                    row: cell / ncols + 1,
                    column: cell % ncols + 1,
                    value,
                });
            }
            values.push((!is_nodata).then_some(value));
        }
    }
    if values.len() != expected {
        return Err(TerrainError::AscCount {
            expected,
            found: values.len(),
        });
    }
    let placement = GridPlacement {
        west: if x_is_centre { x } else { x + 0.5 * dx },
        south: if y_is_centre { y } else { y + 0.5 * dy },
        dx,
        dy,
    };
    Ok(AscFile {
        nrows,
        ncols,
        placement,
        has_cellsize: cellsize.is_some(),
        values,
    })
}

/// Parses an ESRI ASCII grid (`.asc`) as today's seabeds read it: header keys `ncols`, `nrows`,
/// `xllcorner`|`xllcenter`, `yllcorner`|`yllcenter`, `cellsize`, optional `NODATA_value` (any
/// case, any order), then `nrows × ncols` values, first row northernmost. The placement is not
/// used here (the scenario gives the cell size); NODATA cells are refused, naming the cell.
pub fn parse_esri_ascii(text: &str) -> Result<Terrain, TerrainError> {
    let file = read_asc(text, true)?;
    if !file.has_cellsize {
        return Err(TerrainError::AscHeader {
            line: 1,
            message: "missing header key 'cellsize' (dx and dy need a sea-level scenario)".into(),
        });
    }
    let values = file.values.into_iter().flatten().collect();
    Terrain::from_elevations(file.nrows, file.ncols, values)
}

/// Parses an ESRI ASCII grid with its placement, for sea-level seabeds: as [`parse_esri_ascii`],
/// but `cellsize` may be replaced by separate `dx` and `dy`, corner or centre references are
/// honoured, and NODATA cells are kept as "no data" instead of refused.
pub fn parse_esri_ascii_georeferenced(text: &str) -> Result<GeoGrid, TerrainError> {
    let file = read_asc(text, false)?;
    GeoGrid::new(file.nrows, file.ncols, file.values, file.placement)
}

/// The book's seabed table shipped with the engine (`data/book-heightdata.csv`, see its README).
pub const BOOK_HEIGHTDATA_CSV: &str = include_str!("../data/book-heightdata.csv");

/// The Salish Sea crop of matplotlib's `topobathy.npz` (`data/salish-sea.asc`, see its README):
/// elevations in metres on a geographic grid, for sea-level seabeds.
pub const SALISH_SEA_ASC: &str = include_str!("../data/salish-sea.asc");

/// The book's seabed table, parsed.
pub fn book_terrain() -> Terrain {
    parse_csv_matrix(BOOK_HEIGHTDATA_CSV).expect("the shipped table parses")
}

#[cfg(test)]
#[path = "terrain_tests.rs"]
mod tests;
