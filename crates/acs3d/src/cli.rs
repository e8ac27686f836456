//! The command line: subcommands and their flags (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::input::registry::ParamArgs;
use crate::ops::sweep::Shard;
use crate::support::memory_size::MemorySize;

#[derive(Debug, Parser)]
#[command(
    name = "acs3d",
    version,
    about = "Ant colony systems for 3-D AUV path planning: runs, sweeps, statistics, figures"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in scenarios.
    Scenarios,
    /// Print the exact optimum of a scenario and its path.
    Optimum(OptimumArgs),
    /// One colony run: summary on stdout, optional tables in --out.
    Run(RunArgs),
    /// Run an experiment file: scenarios × variants × grid cells × seeds.
    Sweep(SweepArgs),
    /// Merge the shard folders of one sweep into the tables of an unsharded sweep.
    Merge(MergeArgs),
    /// Compare every variant with the baseline (writes comparison.csv and comparison.md).
    Compare(CompareArgs),
    /// Draw the figures of a sweep folder into DIR/figures/.
    Plot(PlotArgs),
    /// Tune each variant's parameters by iterated racing (irace's scheme) on training seeds.
    Tune(TuneArgs),
    /// Anytime analysis: ERT per gap target and runtime ECDFs (DIR/anytime.csv,
    /// DIR/anytime_ecdf.csv, DIR/figures/anytime_*), from convergence.csv.
    Anytime(AnytimeArgs),
    /// Export a sweep folder for other tools: IOHprofiler's format (IOHanalyzer, iohinspector).
    Export(ExportArgs),
    /// The suite table of a sweep folder (Markdown, from runs.csv): per scenario × variant × cell,
    /// runs with a path, median gap, median turning, median dead ants.
    Summary(SummaryArgs),
}

#[derive(Debug, Args)]
pub struct SummaryArgs {
    /// A sweep folder (runs.csv).
    pub dir: PathBuf,
    /// Write the table to FILE instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct AnytimeArgs {
    /// A sweep folder (runs.csv and convergence.csv, which `acs3d sweep` writes).
    pub dir: PathBuf,
    /// Gap targets ε, comma separated (target cost = optimum · (1 + ε), 0 ≤ ε ≤ 100); default
    /// 10^0, 10^-0.2, …, 10^-4 and 0.
    #[arg(long, value_name = "LIST")]
    pub targets: Option<String>,
    /// Simulated restarts per bootstrap range of the ERT.
    #[arg(long, default_value_t = 1000)]
    pub draws: usize,
    /// Seed of the bootstrap (target k uses seed + k).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Formats of `acs3d export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// IOHexperimenter's Analyzer layout (JSON + .dat per scenario and algorithm).
    Iohprofiler,
    /// GPX 1.1 routes: the best path of every scenario × variant × cell (docs/routes.md).
    Gpx,
    /// KML 2.2 3-D lines (Google Earth).
    Kml,
    /// QGroundControl mission files (.plan) for ArduSub.
    QgcPlan,
    /// QGroundControl's plain waypoint lists (QGC WPL 110, .waypoints).
    QgcWpl,
    /// MOOS-IvP helm behaviour files (.bhv): BHV_Waypoint in local metres, depth per leg.
    Moos,
}

/// The route file formats (docs/routes.md), as `--waypoints-format` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RouteFormatName {
    Gpx,
    Kml,
    QgcPlan,
    QgcWpl,
    Moos,
}

/// `--waypoints`: the path as a route file a vehicle, a simulator or a chart loads.
#[derive(Debug, Clone, Args)]
pub struct WaypointArgs {
    /// Also write the path as a route file (docs/routes.md); the format from the extension:
    /// .gpx, .kml, .plan (QGroundControl), .waypoints (QGC WPL 110), .bhv (MOOS-IvP).
    #[arg(long, value_name = "FILE")]
    pub waypoints: Option<PathBuf>,
    /// The route format, whatever the extension of --waypoints.
    #[arg(long, value_enum, value_name = "FORMAT", requires = "waypoints")]
    pub waypoints_format: Option<RouteFormatName>,
    /// Waypoint thinning: drop nodes less than TOL metres from the leg that replaces them,
    /// keeping every vehicle limit, the turn limit and the clearance.
    #[arg(long, value_name = "TOL", requires = "waypoints")]
    pub simplify_m: Option<f64>,
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// A sweep folder (runs.csv and convergence.csv).
    pub dir: PathBuf,
    /// The format.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// The folder to write (new or empty, unless --force).
    #[arg(long, value_name = "OUT")]
    pub out: PathBuf,
    /// Write into a non-empty folder: each exported algorithm folder (IOHprofiler) or route
    /// file replaces the one of its name.
    #[arg(long)]
    pub force: bool,
    /// Route formats: waypoint thinning, as `optimum --simplify-m`.
    #[arg(long, value_name = "TOL")]
    pub simplify_m: Option<f64>,
}

#[derive(Debug, Args)]
pub struct TuneArgs {
    /// The tuning file (TOML).
    pub file: PathBuf,
    /// Output folder (default results/<name>/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores); the results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Continue a killed tuning from its journal.
    #[arg(long)]
    pub resume: bool,
    /// No summary lines.
    #[arg(long)]
    pub quiet: bool,
    /// Replace a folder that holds another tuning (or start this one over).
    #[arg(long)]
    pub force: bool,
    /// Then run the elites on the test seeds and compare them (test.csv, test.md); continues a
    /// tuning already in the folder.
    #[arg(long)]
    pub test: bool,
    /// With --test: exit with status 3 unless every tuned variant beats the first one listed on
    /// every scenario (Holm-adjusted one-sided p < 1 - confidence, A12 ≥ 0.71).
    #[arg(long, requires = "test")]
    pub require_improvement: bool,
    /// With --test: as --require-improvement, but only on SCENARIO (repeatable; a scenario of the
    /// tuning file): the other scenarios' results are reported, not required.
    #[arg(
        long,
        value_name = "SCENARIO",
        requires = "test",
        conflicts_with = "require_improvement"
    )]
    pub require_improvement_on: Vec<String>,
    /// Print irace's parameters.txt for VARIANT (the file's space, the part VARIANT uses) and exit.
    #[arg(long, value_name = "VARIANT")]
    pub irace_parameters: Option<String>,
    /// Refuse a scenario whose build and runs are estimated to need more memory (4GiB, 512MiB, bytes).
    #[arg(long, value_name = "SIZE", default_value_t = MemorySize::DEFAULT)]
    pub max_memory: MemorySize,
}

#[derive(Debug, Clone, Args)]
pub struct ScenarioArgs {
    /// A built-in scenario (`acs3d scenarios`) or a scenario TOML file.
    #[arg(long, value_name = "NAME|FILE")]
    pub scenario: String,
    /// Replace the terrain of a seabed scenario (CSV matrix, or ESRI ASCII grid `.asc`).
    #[arg(long, value_name = "FILE")]
    pub terrain: Option<PathBuf>,
    /// Refuse a scenario whose build and run are estimated to need more memory (4GiB, 512MiB, bytes).
    #[arg(long, value_name = "SIZE", default_value_t = MemorySize::DEFAULT)]
    pub max_memory: MemorySize,
}

#[derive(Debug, Args)]
pub struct OptimumArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write the optimal path as a GeoJSON LineString Feature (map coordinates).
    #[arg(long, value_name = "FILE")]
    pub geojson: Option<PathBuf>,
    /// A time scenario: also write a markdown table of its optimum and its length twin's
    /// (the same scenario with objective = "length"), each route's length and time.
    #[arg(long, value_name = "FILE")]
    pub routes: Option<PathBuf>,
    #[command(flatten)]
    pub waypoints: WaypointArgs,
    /// Currents that change with time: the exact optimum for each departure of
    /// START..END/STEP (ISO 8601 instants, STEP in s, min or h, e.g.
    /// 2015-11-16T00:00Z..2015-11-17T00:00Z/1h), as CSV on stdout (departure, arrival,
    /// travel_s, fifo); the best departure is named on stderr.
    #[arg(long, value_name = "START..END/STEP")]
    pub departures: Option<String>,
    /// With --departures: also the plan made on the field frozen at each departure, its own
    /// time and its route's time in the changing field (columns frozen_plan_s,
    /// frozen_route_s, frozen_plan_error).
    #[arg(long, requires = "departures")]
    pub frozen: bool,
    /// With --departures: write DIR/departures.svg and .png (travel time by departure, and the
    /// routes at the best and the worst departure on the map).
    #[arg(long, value_name = "DIR", requires = "departures")]
    pub figure: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// basic, improved, improved-literal, book, as or mmas.
    #[arg(long, default_value = "improved")]
    pub variant: String,
    /// Seed of the run (a run is a function of scenario, parameters and seed).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The colony parameters, one flag per entry of the parameter registry.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Write DIR/convergence.csv and DIR/paths.csv (the sweep's columns). A folder holding a
    /// sweep's or compare's output is refused unless --force.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into an --out folder even if it holds other acs3d output (those files stay; only
    /// convergence.csv and paths.csv are replaced).
    #[arg(long, requires = "out")]
    pub force: bool,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write the best path as a GeoJSON LineString Feature (map coordinates).
    #[arg(long, value_name = "FILE")]
    pub geojson: Option<PathBuf>,
    #[command(flatten)]
    pub waypoints: WaypointArgs,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The experiment file (TOML).
    pub experiment: PathBuf,
    /// Output folder (default results/<name>/, or results/<name>/shards/K-of-N/ with --shard).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Run only shard K of N (1-based): run r belongs to shard (r mod N) + 1.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Continue a sweep: skip the runs already in the journal.
    #[arg(long)]
    pub resume: bool,
    /// Print the number of runs and cells and exit.
    #[arg(long)]
    pub dry_run: bool,
    /// No progress and no summary line.
    #[arg(long)]
    pub quiet: bool,
    /// Replace a folder that holds another experiment (or start this one over).
    #[arg(long)]
    pub force: bool,
    /// Refuse a scenario whose build and runs are estimated to need more memory (4GiB, 512MiB, bytes).
    #[arg(long, value_name = "SIZE", default_value_t = MemorySize::DEFAULT)]
    pub max_memory: MemorySize,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Folder of the merged tables.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into a folder that already holds acs3d output.
    #[arg(long)]
    pub force: bool,
    /// The shard folders (all N of them).
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A sweep folder (runs.csv; convergence.csv for hit1 and auc).
    pub dir: PathBuf,
    /// The baseline variant.
    #[arg(long, default_value = "basic")]
    pub baseline: String,
    /// Significance level of the Holm-adjusted p-values.
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// Metrics to compare; default final, hit1 and auc (only final when convergence.csv is
    /// absent, as in a committed folder); success (share of runs with a path, Fisher's exact
    /// test) only when named. The report is DIR/comparison.csv|md for the default selection,
    /// else DIR/comparison-<metrics>.csv|md, so a committed report is not replaced by another one.
    /// The turning metrics (turning, max-turn, turns) need runs.csv's turning columns and leave
    /// out the runs without a path.
    #[arg(long = "metric", value_name = "METRIC", value_enum)]
    pub metrics: Vec<crate::ops::compare::Metric>,
    /// Which baseline cells a variant cell is compared with: those whose parameters agree
    /// (parameters), or the one of the same cell key whatever its parameters (cell: for a tuned
    /// baseline with its own values).
    #[arg(
        long = "match",
        value_name = "RULE",
        value_enum,
        default_value = "parameters"
    )]
    pub matching: crate::ops::compare::Matching,
    /// Write the report to FILE.csv and FILE.md instead.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Exit with status 3 unless, in every cell, every variant is better than the baseline on
    /// `final` (Holm-adjusted one-sided p < alpha) with A12 >= 0.71.
    #[arg(long)]
    pub require_improvement: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A sweep folder.
    pub dir: PathBuf,
    /// Also draw the convergence and path figures of every cell (by default only when no
    /// scenario has more than 4 cells; they need convergence_summary.csv and paths.csv).
    #[arg(long)]
    pub per_cell: bool,
}
