//! Seabed terrain tables: parsing a CSV matrix or an ESRI ASCII grid, and bilinear heights.

use crate::error::TerrainError;

/// A rectangular table of heights in metres above the deepest cell (the minimum is 0).
///
/// `height(r, c)` is row `r`, column `c`, both 0-based, in the order the file lists them.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    rows: usize,
    cols: usize,
    heights: Vec<f64>,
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
        let heights = elevations.into_iter().map(|e| e - min).collect();
        Ok(Self {
            rows,
            cols,
            heights,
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
        }
    }

    pub fn max_height(&self) -> f64 {
        self.heights.iter().copied().fold(0.0, f64::max)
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

/// Parses an ESRI ASCII grid (`.asc`): header keys `ncols`, `nrows`, `xllcorner`|`xllcenter`,
/// `yllcorner`|`yllcenter`, `cellsize`, optional `NODATA_value` (any case, any order), then
/// `nrows × ncols` values, first row northernmost. NODATA cells are refused, naming the cell.
pub fn parse_esri_ascii(text: &str) -> Result<Terrain, TerrainError> {
    let mut ncols = None;
    let mut nrows = None;
    let mut xll = false;
    let mut yll = false;
    let mut cellsize = false;
    let mut nodata = None;
    let mut lines = text.lines().enumerate().peekable();
    let mut data_start_line = 0;
    while let Some(&(index, raw)) = lines.peek() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            lines.next();
            continue;
        }
        let mut parts = trimmed.split_whitespace();
        let key = parts.next().unwrap_or_default();
        if !key
            .chars()
            .next()
            .is_some_and(|ch| ch.is_ascii_alphabetic())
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
        match key.to_ascii_lowercase().as_str() {
            "ncols" => ncols = Some(count("ncols")?),
            "nrows" => nrows = Some(count("nrows")?),
            "xllcorner" | "xllcenter" => {
                number(key)?;
                xll = true;
            }
            "yllcorner" | "yllcenter" => {
                number(key)?;
                yll = true;
            }
            "cellsize" => {
                if number("cellsize")? <= 0.0 {
                    return Err(TerrainError::AscHeader {
                        line,
                        message: format!("cellsize '{value_text}' must be positive"),
                    });
                }
                cellsize = true;
            }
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
    let missing = |key: &str| TerrainError::AscHeader {
        line: data_start_line.max(1),
        message: format!("missing header key '{key}'"),
    };
    let ncols = ncols.ok_or_else(|| missing("ncols"))?;
    let nrows = nrows.ok_or_else(|| missing("nrows"))?;
    if !xll {
        return Err(missing("xllcorner"));
    }
    if !yll {
        return Err(missing("yllcorner"));
    }
    if !cellsize {
        return Err(missing("cellsize"));
    }
    let mut values = Vec::with_capacity(nrows * ncols);
    for (index, raw) in lines {
        for (c, field) in raw.split_whitespace().enumerate() {
            let value = parse_value(field, index + 1, c + 1)?;
            if values.len() < nrows * ncols && nodata == Some(value) {
                let cell = values.len();
                return Err(TerrainError::NoData {
                    row: cell / ncols + 1,
                    column: cell % ncols + 1,
                    value,
                });
            }
            values.push(value);
        }
    }
    if values.len() != nrows * ncols {
        return Err(TerrainError::AscCount {
            expected: nrows * ncols,
            found: values.len(),
        });
    }
    Terrain::from_elevations(nrows, ncols, values)
}

/// The book's seabed table shipped with the engine (`data/book-heightdata.csv`, see its README).
pub const BOOK_HEIGHTDATA_CSV: &str = include_str!("../data/book-heightdata.csv");

/// The book's seabed table, parsed.
pub fn book_terrain() -> Terrain {
    parse_csv_matrix(BOOK_HEIGHTDATA_CSV).expect("the shipped table parses")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn book_table_is_21_by_21_with_min_0_and_the_papers_endpoints() {
        let t = book_terrain();
        assert_eq!((t.rows(), t.cols()), (21, 21));
        assert_eq!(t.max_height(), 2100.0);
        let mean: f64 = (0..21)
            .flat_map(|r| (0..21).map(move |c| (r, c)))
            .map(|(r, c)| t.height(r, c))
            .sum::<f64>()
            / 441.0;
        assert!((mean - 965.9).abs() < 0.05, "mean {mean}");
        // Paper §4 read as H(x, y) = row x: start (1, 10) at 800 m, goal (21, 4) at 1000 m.
        assert_eq!(t.height(0, 9), 800.0);
        assert_eq!(t.height(20, 3), 1000.0);
    }

    #[test]
    fn bilinear_interpolation_is_exact_at_nodes_and_linear_on_edges() {
        let t = parse_csv_matrix("0,10\n20,40\n").unwrap();
        assert_eq!(t.bilinear(0.0, 0.0), 0.0);
        assert_eq!(t.bilinear(1.0, 1.0), 40.0);
        assert_eq!(t.bilinear(0.0, 0.5), 5.0);
        assert_eq!(t.bilinear(0.5, 0.5), 17.5);
    }

    #[test]
    fn negative_elevations_become_heights_above_the_deepest_cell() {
        let t = parse_csv_matrix("-100,-50\n-20,-100\n").unwrap();
        assert_eq!(t.height(0, 0), 0.0);
        assert_eq!(t.height(0, 1), 50.0);
        assert_eq!(t.height(1, 0), 80.0);
    }

    #[test]
    fn csv_errors_name_line_and_column() {
        assert_eq!(parse_csv_matrix("\n \n"), Err(TerrainError::Empty));
        assert_eq!(
            parse_csv_matrix("1,2,3\n4,5\n"),
            Err(TerrainError::Ragged {
                line: 2,
                expected: 3,
                found: 2
            })
        );
        assert!(matches!(
            parse_csv_matrix("1,2\n3,x\n"),
            Err(TerrainError::NonNumeric {
                line: 2,
                column: 2,
                ..
            })
        ));
        assert!(matches!(
            parse_csv_matrix("1,NaN\n"),
            Err(TerrainError::NotFinite {
                line: 1,
                column: 2,
                ..
            })
        ));
        assert!(matches!(
            parse_csv_matrix("1,inf\n"),
            Err(TerrainError::NotFinite { .. })
        ));
    }

    const ASC: &str = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1000\nNODATA_value -9999\n-10 -20 -30\n-40 -50 -60\n";

    #[test]
    fn esri_ascii_grid_parses_and_shifts_depths() {
        let t = parse_esri_ascii(ASC).unwrap();
        assert_eq!((t.rows(), t.cols()), (2, 3));
        assert_eq!(t.height(0, 0), 50.0);
        assert_eq!(t.height(1, 2), 0.0);
    }

    #[test]
    fn esri_ascii_errors() {
        let nodata = ASC.replace("-50", "-9999");
        assert_eq!(
            parse_esri_ascii(&nodata),
            Err(TerrainError::NoData {
                row: 2,
                column: 2,
                value: -9999.0
            })
        );
        let no_ncols = ASC.replace("ncols 3\n", "");
        assert!(
            matches!(parse_esri_ascii(&no_ncols), Err(TerrainError::AscHeader { message, .. }) if message.contains("ncols"))
        );
        let bad = ASC.replace("cellsize 1000", "cellsize abc");
        assert!(matches!(
            parse_esri_ascii(&bad),
            Err(TerrainError::AscHeader { line: 5, .. })
        ));
        let short = ASC.replace(" -60", "");
        assert_eq!(
            parse_esri_ascii(&short),
            Err(TerrainError::AscCount {
                expected: 6,
                found: 5
            })
        );
        let unknown = ASC.replace("xllcorner", "xlcorner");
        assert!(matches!(
            parse_esri_ascii(&unknown),
            Err(TerrainError::AscHeader { line: 3, .. })
        ));
    }
}
