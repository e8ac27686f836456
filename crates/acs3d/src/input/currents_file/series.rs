//! A time series of a CF-NetCDF currents file, for currents that change with time
//! (`departure`): only the x/y window a corridor covers and the steps from the one at or
//! before the departure to the slowest possible arrival; the memory estimated from the header
//! before anything is read, each step read on its own so that a signal can stop the read.

use std::path::Path;

use acs3d_engine::currents::{CurrentField, CurrentSeries};
use netcdf_reader::{NcFile, NcSliceInfo, NcSliceInfoElem};

use super::{CfError, Reader};
use super::{axes::Axis, format_iso8601, metres_per_second};

/// A box in the file's x and y (metres): the corridor's, with the cells around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapWindow {
    pub west: f64,
    pub south: f64,
    pub east: f64,
    pub north: f64,
}

/// What to read for a departure: its instant, the window, what bounds the arrival, the names.
pub struct SeriesRequest<'a> {
    /// Seconds since 1970-01-01Z.
    pub departure_s: f64,
    /// `None`: the whole grid.
    pub window: Option<MapWindow>,
    /// The vehicle's speed through the water and the longest path the lattice can hold: no
    /// path is slower than `longest_path_m / (V − max |c|)` when V > max |c|.
    pub speed_mps: f64,
    pub longest_path_m: f64,
    pub u_name: Option<String>,
    pub v_name: Option<String>,
    pub max_memory_bytes: u64,
    /// Polled between steps: `true` stops the read (Ctrl-C, SIGTERM).
    pub interrupted: &'a dyn Fn() -> bool,
}

/// The steps read, on the run's clock (0 = the departure), and where they came from.
#[derive(Debug, Clone)]
pub struct Series {
    pub series: CurrentSeries,
    /// The file's time index of the first step read, and every step's time (epoch seconds).
    pub first_index: usize,
    pub times_s: Vec<f64>,
    /// The file's times: how many, the first and the last (epoch seconds).
    pub file_steps: usize,
    pub file_first_s: f64,
    pub file_last_s: f64,
    pub u_name: String,
    pub v_name: String,
}

/// Index range `[lo, hi)` of the sorted axis values covering `lo_m ..= hi_m`, one value wider
/// on each side so that interpolation next to the window's edge finds its corners.
fn covering(sorted: &[f64], lo_m: f64, hi_m: f64) -> (usize, usize) {
    let lo = sorted.partition_point(|&v| v < lo_m).saturating_sub(1);
    let hi = (sorted.partition_point(|&v| v <= hi_m) + 1).min(sorted.len());
    (lo, hi.max(lo))
}

/// The file's index range of the sorted range `[lo, hi)` (a decreasing axis runs backwards).
fn file_range(axis: &Axis, lo: usize, hi: usize) -> (u64, u64) {
    let (a, b) = (axis.file_index(lo), axis.file_index(hi - 1));
    (a.min(b) as u64, a.max(b) as u64 + 1)
}

/// Reads the series a departure needs (see the module comment).
pub fn read_series(path: &Path, request: &SeriesRequest<'_>) -> Result<Series, CfError> {
    let shown = path.display().to_string();
    let file = NcFile::open(path).map_err(|e| CfError::NotNetcdf {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    let reader = Reader {
        path: &shown,
        file: &file,
    };
    let (u, v) = reader.velocities(request.u_name.as_deref(), request.v_name.as_deref())?;
    // The axes are read whole to find the window: estimated from the header first.
    reader.check_memory(
        "the axes of its currents",
        reader.axes_bytes(u),
        reader.shape(u),
        request.max_memory_bytes,
    )?;
    let dims = reader.shared_dimensions(u, v)?;
    let departure = format_iso8601(request.departure_s);
    let times = dims
        .time
        .as_ref()
        .map(|t| t.values.clone())
        .unwrap_or_default();
    let series_error = |message: String| CfError::Series {
        path: shown.clone(),
        message,
    };
    let (first, last) = match (times.first(), times.last()) {
        (Some(&f), Some(&l)) if times.len() >= 2 => (f, l),
        (Some(&f), _) => {
            return Err(series_error(format!(
                "one time step ({}): departure = {departure} needs currents that change with time (use time = 0 for a frozen field)",
                format_iso8601(f)
            )));
        }
        _ => {
            return Err(series_error(format!(
                "no time axis: departure = {departure} needs currents that change with time"
            )));
        }
    };
    if let Some(w) = times.windows(2).find(|w| w[1] <= w[0]) {
        return Err(series_error(format!(
            "times are not increasing ({} then {})",
            format_iso8601(w[0]),
            format_iso8601(w[1])
        )));
    }
    if !(first..=last).contains(&request.departure_s) {
        return Err(series_error(format!(
            "departure {departure} is outside the file's {} times {} … {}",
            times.len(),
            format_iso8601(first),
            format_iso8601(last)
        )));
    }
    let (xs, ys) = (dims.x.sorted(), dims.y.sorted());
    let ((i0, i1), (j0, j1)) = match request.window {
        Some(w) => (
            covering(&xs, w.west, w.east),
            covering(&ys, w.south, w.north),
        ),
        None => ((0, xs.len()), (0, ys.len())),
    };
    if i1 - i0 < 2 || j1 - j0 < 2 {
        return Err(series_error(format!(
            "the corridor (x {:?}, y {:?}) lies outside the file's grid (x {} … {}, y {} … {})",
            request.window.map(|w| (w.west, w.east)),
            request.window.map(|w| (w.south, w.north)),
            xs[0],
            xs[xs.len() - 1],
            ys[0],
            ys[ys.len() - 1]
        )));
    }
    let depth = dims.depth.as_ref();
    let nz = depth.map_or(1, |d| d.values.len());
    let (nx, ny) = (i1 - i0, j1 - j0);
    let cells = nx * ny * nz;
    // The step at or before the departure, to the last step (at most: the read may stop sooner).
    let start = times.partition_point(|&t| t <= request.departure_s) - 1;
    let steps_max = times.len() - start;
    let estimate = (steps_max * (2 * cells + 1) + 2 * cells) as u64 * 8;
    if estimate > request.max_memory_bytes {
        return Err(series_error(format!(
            "currents from {departure}: up to {steps_max} steps × {nx} × {ny} × {nz} cells need about {} MiB, above --max-memory {} MiB (a later departure, a shorter corridor or a larger --max-memory)",
            estimate.div_ceil(1 << 20),
            request.max_memory_bytes >> 20
        )));
    }
    let decoders = [
        reader.decoder(u, metres_per_second, "a speed in m/s or cm/s")?,
        reader.decoder(v, metres_per_second, "a speed in m/s or cm/s")?,
    ];
    let (xr, yr) = (file_range(&dims.x, i0, i1), file_range(&dims.y, j0, j1));
    let mut steps = Vec::new();
    let mut read_times = Vec::new();
    let mut fastest: f64 = 0.0;
    for (index, &time) in times.iter().enumerate().skip(start) {
        if (request.interrupted)() {
            return Err(CfError::Interrupted {
                path: shown.clone(),
                message: format!(
                    "reading stopped by a signal at step {index} ({}); nothing was written",
                    format_iso8601(time)
                ),
            });
        }
        let mut components = Vec::with_capacity(2);
        for (var, decode) in [u, v].into_iter().zip(&decoders) {
            let selections = (0..var.ndim())
                .map(|d| match d {
                    0 => NcSliceInfoElem::Index(index as u64),
                    _ if d == var.ndim() - 1 => NcSliceInfoElem::Slice {
                        start: xr.0,
                        end: xr.1,
                        step: 1,
                    },
                    _ if d == var.ndim() - 2 => NcSliceInfoElem::Slice {
                        start: yr.0,
                        end: yr.1,
                        step: 1,
                    },
                    _ => NcSliceInfoElem::Slice {
                        start: 0,
                        end: u64::MAX,
                        step: 1,
                    },
                })
                .collect();
            let raw = file
                .read_variable_slice_as_f64(var.name(), &NcSliceInfo { selections })
                .map_err(|e| reader.variable_error(var, e.to_string()))?;
            let raw: Vec<f64> = raw.iter().copied().collect();
            if raw.len() != cells {
                return Err(reader.variable_error(
                    var,
                    format!(
                        "holds {} values in the window where its axes give {cells}",
                        raw.len()
                    ),
                ));
            }
            let mut out = vec![f64::NAN; cells];
            for k in 0..nz {
                let fk = depth.map_or(k, |d| d.file_index(k));
                for j in 0..ny {
                    let fj = dims.y.file_index(j0 + j) - yr.0 as usize;
                    for i in 0..nx {
                        let fi = dims.x.file_index(i0 + i) - xr.0 as usize;
                        out[(k * ny + j) * nx + i] = decode.apply(raw[(fk * ny + fj) * nx + fi]);
                    }
                }
            }
            components.push(out);
        }
        let v_values = components.pop().unwrap_or_default();
        let u_values = components.pop().unwrap_or_default();
        let depths = depth.map_or_else(|| vec![0.0], |d| d.sorted());
        let field = CurrentField::new(
            xs[i0..i1].to_vec(),
            ys[j0..j1].to_vec(),
            depths,
            u_values,
            v_values,
        )
        .map_err(|source| CfError::Field {
            path: shown.clone(),
            source,
        })?;
        fastest = fastest.max(field.max_speed());
        steps.push(field);
        read_times.push(time);
        // No path arrives later than the longest one at the slowest ground speed, V − max |c|
        // of the steps read so far (the currents up to this step are interpolations of them).
        let elapsed = time - request.departure_s;
        if request.speed_mps > fastest
            && elapsed >= request.longest_path_m / (request.speed_mps - fastest)
        {
            break;
        }
    }
    let clock = read_times.iter().map(|t| t - request.departure_s).collect();
    let series = CurrentSeries::new(clock, steps).map_err(|source| CfError::Field {
        path: shown.clone(),
        source,
    })?;
    Ok(Series {
        series,
        first_index: start,
        times_s: read_times,
        file_steps: times.len(),
        file_first_s: first,
        file_last_s: last,
        u_name: u.name().to_string(),
        v_name: v.name().to_string(),
    })
}
