//! Tests of `terrain.rs`.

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

#[test]
fn georeferenced_grid_keeps_nodata_and_moves_corners_to_cell_centres() {
    let text = ASC.replace("-50", "-9999");
    let grid = parse_esri_ascii_georeferenced(&text).unwrap();
    assert_eq!((grid.rows(), grid.cols()), (2, 3));
    assert_eq!(grid.value(1, 1), None);
    assert_eq!(grid.value(0, 0), Some(-10.0));
    assert_eq!(grid.value(1, 2), Some(-60.0));
    // xllcorner 0 with cellsize 1000: the south-west cell centre is at (500, 500).
    assert_eq!(
        grid.placement,
        GridPlacement {
            west: 500.0,
            south: 500.0,
            dx: 1000.0,
            dy: 1000.0
        }
    );
}

#[test]
fn georeferenced_grid_takes_centres_as_given_and_separate_dx_dy() {
    let text =
        "ncols 2\nnrows 2\nxllcenter -124.5\nyllcenter 48.25\ndx 0.05\ndy 0.02\n-1 -2\n-3 4\n";
    let grid = parse_esri_ascii_georeferenced(text).unwrap();
    assert_eq!(
        grid.placement,
        GridPlacement {
            west: -124.5,
            south: 48.25,
            dx: 0.05,
            dy: 0.02
        }
    );
    // Without NODATA_value nothing is "no data"; the plain reader refuses dx/dy grids.
    assert_eq!(grid.value(1, 1), Some(4.0));
    assert!(matches!(
        parse_esri_ascii(text),
        Err(TerrainError::AscHeader { message, .. }) if message.contains("cellsize")
    ));
}

#[test]
fn georeferenced_grid_header_errors_name_the_key() {
    let message = |text: &str| match parse_esri_ascii_georeferenced(text) {
        Err(TerrainError::AscHeader { message, .. }) => message,
        other => panic!("expected a header error, got {other:?}"),
    };
    let both = ASC.replace("cellsize 1000", "cellsize 1000\ndx 5\ndy 5");
    assert!(message(&both).contains("either cellsize or dx and dy"));
    let only_dx = ASC.replace("cellsize 1000", "dx 5");
    assert!(message(&only_dx).contains("'dy'"));
    let negative = ASC.replace("cellsize 1000", "dx -5\ndy 5");
    assert!(message(&negative).contains("dx '-5' must be positive"));
}

#[test]
fn the_shipped_salish_sea_grid_parses_with_its_documented_size() {
    let grid = parse_esri_ascii_georeferenced(SALISH_SEA_ASC).unwrap();
    assert_eq!((grid.rows(), grid.cols()), (48, 70));
    let values: Vec<f64> = (0..48)
        .flat_map(|r| (0..70).map(move |c| (r, c)))
        .filter_map(|(r, c)| grid.value(r, c))
        .collect();
    assert_eq!(values.len(), 48 * 70);
    assert_eq!(values.iter().filter(|&&v| v < 0.0).count(), 1817);
    assert!((grid.placement.dx - 0.033333378).abs() < 1e-12);
    assert!((grid.placement.dy - 0.022071108).abs() < 1e-12);
}
