//! The command line's words.

use clap::{ArgMatches, Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// The command line, with each `compare` patch's own `--set`/`--mod` bound to it (clap keeps
/// where each value stood; the derive does not).
pub fn parse() -> Cli {
    let matches = Cli::command().get_matches();
    let mut cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    if let (Command::Compare(a), Some(m)) = (&mut cli.command, matches.subcommand_matches("compare")) {
        a.bind(m);
    }
    cli
}

#[derive(Debug, Parser)]
#[command(
    name = "patchboard",
    version,
    about = "Analog-computer emulator and model-diagnosis tool",
    long_about = None,
    after_help = "Exit codes: 0 done; 1 failed (a run that diverged, pots out of tolerance, `check --run` with an overload, a file that could not be written); 2 a bad patch, input or option (nothing was run); 3 halted on an overload (`--halt-on-overload`); 130 or 143 stopped by Ctrl-C or SIGTERM (no temporary is left)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a patch: print a summary, write the recorder's CSV and chart.
    Run(RunArgs),
    /// Validate a patch and print the compiled evaluation order; with --run, run it with its
    /// defaults and report every amplifier's scaling (exit 1 if any overloads).
    Check(CheckArgs),
    /// Check every pot's setting against its expression and the published table.
    Pots(PotsArgs),
    /// Run several patches on the same settings: one table of their pens, one chart.
    Compare(CompareArgs),
    /// Run a patch over a family of settings in parallel: a chart of the curves, one CSV per
    /// member and a summary (peak, final, overload, settling).
    Sweep(SweepArgs),
    /// From measured recordings to the named cause, the extended patch and its gain.
    Diagnose(DiagnoseArgs),
    /// Fit the patch's uncertain constants and initial states (`calibrate:` on its inputs) to
    /// a recording set; print them and write the calibrated patch.
    Calibrate(CalibrateArgs),
    /// Draw the patch board as a schematic (SVG or PNG), what the --mod files add or change
    /// highlighted.
    Draw(DrawArgs),
    /// Make a recording set from a patch (with hidden mods), with noise, lag and offsets.
    Synth(SynthArgs),
    /// List every component kind.
    Kinds,
}

/// A patch with its modifications and overrides.
#[derive(Debug, Clone, Args)]
pub struct PatchArgs {
    /// The patch file (YAML).
    pub patch: PathBuf,
    #[command(flatten)]
    pub over: Overrides,
}

/// What is changed in a patch before it is built.
#[derive(Debug, Clone, Args)]
pub struct Overrides {
    /// A modification to apply (repeatable, in order).
    #[arg(long = "mod", value_name = "MOD.yaml")]
    pub mods: Vec<PathBuf>,
    /// Override a run input or a parameter: NAME=VALUE (a number, or a command such as
    /// `{steps: [[0.5, 35]]}`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Which pot number to use: the dial settings, or the evaluated expressions.
    #[arg(long, value_enum, default_value_t = Pots::Settings)]
    pub pots: Pots,
}

impl Overrides {
    /// These overrides on a given patch.
    pub fn on(&self, patch: &std::path::Path) -> PatchArgs {
        PatchArgs { patch: patch.to_path_buf(), over: self.clone() }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Pots {
    Settings,
    Computed,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Layout {
    /// All pens normalised to ±1 on one chart (the thesis's Figure 5).
    Overlay,
    /// One lane per pen, in physical units.
    Strips,
}

impl Layout {
    pub fn name(self) -> &'static str {
        match self {
            Layout::Overlay => "overlay",
            Layout::Strips => "strips",
        }
    }
}

/// The most worker threads `--jobs` may ask for: far more than any machine's cores, and each
/// thread costs its stack and a share of the work's memory.
pub const MAX_JOBS: usize = 256;

/// `--jobs N`: 1 to [`MAX_JOBS`].
fn jobs(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        _ => Err(format!("give 1 to {MAX_JOBS} worker threads")),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    Rk4,
    Dopri,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
    #[command(flatten)]
    pub run: RunSettings,
    /// Write the recorder's samples (physical units) here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the recorder chart here (`.png` or `.svg`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Layout::Overlay)]
    pub layout: Layout,
    /// How every pen moves with this run input, parameter or pot dial (repeat for more; with
    /// --sensitivity-csv): ∂pen/∂p stepped beside the run, exact across located switches (RK4).
    #[arg(long = "sensitivity", value_name = "NAME", requires = "sensitivity_csv", conflicts_with = "rep_op")]
    pub sensitivity: Vec<String>,
    /// Write the sensitivities here: `t`, then `d(PEN)/d(NAME)` per name and pen (physical
    /// units per unit of the name).
    #[arg(long, value_name = "FILE", requires = "sensitivity")]
    pub sensitivity_csv: Option<PathBuf>,
    /// Replay a recorded run of this recording set (with --run): its inputs as its manifest
    /// gives them (a recorded command column fed as recorded), recorded at its own instants.
    #[arg(long, value_name = "DIR", requires = "replay")]
    pub data: Option<PathBuf>,
    /// The run of --data to replay.
    #[arg(long = "run", value_name = "NAME", requires = "data")]
    pub replay: Option<String>,
    /// With --data: cut its runs into N segments first, as `diagnose --segments N` did, so that
    /// --run NAME.k replays a segment.
    #[arg(long, value_name = "N", default_value_t = 1, requires = "data")]
    pub segments: usize,
    /// Draw pen Y against pen X on the --plot chart instead (a phase portrait; repeatable).
    #[arg(long = "xy", value_name = "X_PEN:Y_PEN", requires = "plot")]
    pub xy: Vec<String>,
    /// Report every amplifier's peak |output| (machine units) and how to rescale it.
    #[arg(long)]
    pub scaling: bool,
    /// Write the scaling report as JSON here (implies --scaling).
    #[arg(long, value_name = "FILE")]
    pub scaling_json: Option<PathBuf>,
    /// Repetitive operation: N runs of --op-time each, every one from IC, recorded side by side
    /// (pen `x` of repetition k is `x#k`).
    #[arg(long, value_name = "N", requires = "op_time")]
    pub rep_op: Option<usize>,
    /// OPERATE time of each repetition, s.
    #[arg(long, value_name = "S", requires = "rep_op")]
    pub op_time: Option<f64>,
    /// A run input, parameter or pot stepped between repetitions: NAME=V1,V2,… (one value per
    /// repetition; repeatable).
    #[arg(long = "step", value_name = "NAME=V1,V2,…", requires = "rep_op")]
    pub steps: Vec<String>,
}

impl RunArgs {
    /// The repetitive operation asked for, validated: `None` for a single run.
    pub fn rep_op(&self) -> Result<Option<patchboard_engine::RepOp>, String> {
        let (Some(repetitions), Some(op_time)) = (self.rep_op, self.op_time) else { return Ok(None) };
        if !(1..=MAX_REPETITIONS).contains(&repetitions) {
            return Err(format!(
                "`--rep-op {repetitions}`: give 1 to {MAX_REPETITIONS} repetitions (each is recorded beside the others)"
            ));
        }
        let mut steps = Vec::new();
        for s in &self.steps {
            let (name, values) = s.split_once('=').ok_or_else(|| format!("`--step {s}` must read NAME=V1,V2,…"))?;
            let values: Result<Vec<f64>, _> = values.split(',').map(|v| v.trim().parse::<f64>()).collect();
            let values =
                values.map_err(|_| format!("`--step {s}`: the values must be numbers, separated by commas"))?;
            steps.push((name.trim().to_string(), values));
        }
        Ok(Some(patchboard_engine::RepOp { repetitions, op_time, steps }))
    }
}

/// The most repetitions `--rep-op` records: a panel's display shows tens of curves, and each
/// repetition is a column of every pen.
pub const MAX_REPETITIONS: usize = 1000;

#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
    /// Also run the patch with its defaults and report every amplifier's scaling.
    #[arg(long)]
    pub run: bool,
    /// With --run: print the scaling report as JSON instead of text.
    #[arg(long, requires = "run")]
    pub json: bool,
    /// With --run: write the scaling report as JSON here.
    #[arg(long, value_name = "FILE", requires = "run")]
    pub scaling_json: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
    #[command(flatten)]
    pub run: RunSettings,
    /// A run input, parameter or pot and its values: NAME=LO:HI:N (N values from LO to HI) or
    /// NAME=V1,V2,… (repeatable: several make a grid).
    #[arg(long = "vary", value_name = "NAME=LO:HI:N", required = true)]
    pub vary: Vec<String>,
    /// The pens to summarise and draw (default: every pen).
    #[arg(long = "pen", value_name = "ID")]
    pub pens: Vec<String>,
    /// Draw one lane per pen, one curve per member (`.png` or `.svg`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Draw each lane over the family's own range rather than its pen's full scale (to tell
    /// apart members that lie close together).
    #[arg(long)]
    pub zoom: bool,
    /// Write one CSV per member, summary.csv and summary.json here (made as needed).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: every core; at most 256).
    #[arg(long, value_name = "N", value_parser = jobs)]
    pub jobs: Option<usize>,
    /// The chart's title (default: the patch's title and what is swept).
    #[arg(long)]
    pub title: Option<String>,
}

#[derive(Debug, Args)]
pub struct DrawArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
    /// The schematic to write (`.svg` or `.png`).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// How long and how to step; each overrides the patch's `run:` defaults.
#[derive(Debug, Clone, Default, Args)]
pub struct RunSettings {
    /// Problem time to simulate, s (default: the patch's `run.t_end`, else 10).
    #[arg(long, value_name = "S")]
    pub t_end: Option<f64>,
    /// Step, s (fixed for rk4, first step for dopri; default: the patch's, else 0.001).
    #[arg(long, value_name = "S")]
    pub dt: Option<f64>,
    /// Recorder sample interval, s (default: the patch's, else 0.01).
    #[arg(long, value_name = "S")]
    pub sample: Option<f64>,
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Stop at the first overload (exit code 3).
    #[arg(long)]
    pub halt_on_overload: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The patches to run. --set and --mod written all after the last patch apply to every
    /// patch; otherwise each belongs to the patch it follows, and those before the first
    /// patch apply to every patch.
    #[arg(required = true, num_args = 1..)]
    pub patches: Vec<PathBuf>,
    /// Applied to every patch, or to the patch they follow (see above).
    #[command(flatten)]
    pub over: Overrides,
    /// Each patch's own --mod and --set, in the order of `patches` (filled by `parse`).
    #[arg(skip)]
    pub own: Vec<(Vec<PathBuf>, Vec<String>)>,
    #[command(flatten)]
    pub run: RunSettings,
    /// The pens to compare (default: every pen of the first patch).
    #[arg(long = "pen", value_name = "ID")]
    pub pens: Vec<String>,
    /// Draw one lane per pen, one trace per patch (`.png` or `.svg`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Write the table as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The chart's title (default: the patches' titles).
    #[arg(long)]
    pub title: Option<String>,
}

impl CompareArgs {
    /// Moves each --set and --mod that belongs to one patch from `over` into `own`.
    fn bind(&mut self, m: &ArgMatches) {
        let at = |id: &str| m.indices_of(id).map(|i| i.collect::<Vec<usize>>()).unwrap_or_default();
        let (patches, sets, mods) = (at("patches"), at("sets"), at("mods"));
        self.own = vec![(Vec::new(), Vec::new()); self.patches.len()];
        let Some(&last) = patches.last() else { return };
        if !sets.iter().chain(&mods).any(|&i| i < last) {
            return; // every setting after all the patches (the old form): each is for all
        }
        let owner = |i: usize| patches.iter().rposition(|&p| p < i);
        let mut global = Overrides { mods: Vec::new(), sets: Vec::new(), pots: self.over.pots };
        for (value, i) in std::mem::take(&mut self.over.sets).into_iter().zip(sets) {
            match owner(i) {
                Some(k) => self.own[k].1.push(value),
                None => global.sets.push(value),
            }
        }
        for (value, i) in std::mem::take(&mut self.over.mods).into_iter().zip(mods) {
            match owner(i) {
                Some(k) => self.own[k].0.push(value),
                None => global.mods.push(value),
            }
        }
        self.over = global;
    }
}

#[derive(Debug, Args)]
pub struct DiagnoseArgs {
    /// The patch that simulates the recorded system (default: the manifest's `patch:`).
    #[arg(long)]
    pub patch: Option<PathBuf>,
    #[command(flatten)]
    pub over: Overrides,
    /// The recording set: a directory with recordings.yaml and one CSV per run.
    #[arg(long, value_name = "DIR")]
    pub data: PathBuf,
    /// Where the report, the extended patch and the charts go (written as a whole).
    #[arg(long, value_name = "DIR", default_value = "diagnosis")]
    pub out: PathBuf,
    /// Worker threads (default: every core; at most 256).
    #[arg(long, value_name = "N", value_parser = jobs)]
    pub jobs: Option<usize>,
    /// The hypothesis modifications (default: hypotheses/ beside the patch).
    #[arg(long, value_name = "DIR")]
    pub catalogue: Option<PathBuf>,
    /// Offsets the recordings may carry: one per channel for every run, one per run and
    /// channel (transducers re-zeroed between runs), none, or whichever of the first two the
    /// best explanation supports (auto).
    #[arg(long, value_enum, default_value_t = OffsetsArg::Auto)]
    pub offsets: OffsetsArg,
    /// A slow linear drift per run: on every channel, on none, or on the channels where what
    /// the best explanation leaves trends enough to pay for it by BIC (auto).
    #[arg(long, value_enum, default_value_t = DriftArg::Auto)]
    pub drift: DriftArg,
    /// How many of the pots the screen finds most suspect are fitted (0: no pot screen).
    #[arg(long, value_name = "N", default_value_t = patchboard_diagnose::Options::POTS_FITTED)]
    pub pots_fitted: usize,
    /// Runs the fit never sees: the verdict, the gains and the ranking are judged on them (as
    /// `role: validation` in the manifest).
    #[arg(long, value_name = "RUN", num_args = 1..)]
    pub validate: Vec<String>,
    /// Cut every run into N consecutive segments of equal sample counts (`NAME.1` … `NAME.N`),
    /// each starting from its own first sample: one long record as several runs to hold out,
    /// or with --validate NAME.N its last part kept for validation.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub segments: usize,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The patch that simulates the recorded system (default: the manifest's `patch:`).
    #[arg(long)]
    pub patch: Option<PathBuf>,
    #[command(flatten)]
    pub over: Overrides,
    /// The recording set: a directory with recordings.yaml and one CSV per run.
    #[arg(long, value_name = "DIR")]
    pub data: PathBuf,
    /// Where the calibrated patch goes.
    #[arg(long, value_name = "FILE", default_value = "calibrated.yaml")]
    pub out: PathBuf,
    /// Offsets the recordings may carry, solved with the fit: one per run and channel
    /// (transducers re-zeroed between runs; auto reads so), one per channel for every run, or
    /// none (the recordings read the pens as they are).
    #[arg(long, value_enum, default_value_t = OffsetsArg::PerRun)]
    pub offsets: OffsetsArg,
    /// Cut every run into N consecutive segments, each from its own first sample (as for
    /// `diagnose`).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub segments: usize,
    /// Runs the calibration never fits (as `role: validation`): their own initial states are
    /// read from their records afterwards.
    #[arg(long, value_name = "RUN", num_args = 1..)]
    pub validate: Vec<String>,
}

/// `--drift`: on every channel, on none, or where it pays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DriftArg {
    On,
    Off,
    Auto,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OffsetsArg {
    Auto,
    Common,
    PerRun,
    None,
}

#[derive(Debug, Args)]
pub struct SynthArgs {
    /// The patch to record from (with --mod and --set: the hidden effects).
    #[arg(long)]
    pub patch: PathBuf,
    #[command(flatten)]
    pub over: Overrides,
    /// The runs to record: a manifest like recordings.yaml, each run with a `duration` (s),
    /// `channels:` the pens to record (default: every pen).
    #[arg(long, value_name = "MANIFEST")]
    pub runs: PathBuf,
    /// The recording set to write (replaced as a whole).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Gaussian noise, standard deviation as a fraction of full scale (e.g. 0.01).
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Slow (coloured) noise beside the white: a first-order Gauss–Markov process of this RMS,
    /// a fraction of full scale, with the correlation time of --noise-time.
    #[arg(long = "coloured-noise", value_name = "RMS", default_value_t = 0.0)]
    pub coloured: f64,
    /// The coloured noise's correlation time, s.
    #[arg(long = "noise-time", value_name = "S", default_value_t = 1.0)]
    pub coloured_time: f64,
    /// First-order lag on every channel, s.
    #[arg(long, default_value_t = 0.0)]
    pub lag: f64,
    /// First-order lag on one channel, PEN=S (repeatable).
    #[arg(long = "lag-on", value_name = "PEN=S")]
    pub lag_on: Vec<String>,
    /// An offset common to every run, PEN=V in the pen's units (repeatable).
    #[arg(long = "offset", value_name = "PEN=V")]
    pub offsets: Vec<String>,
    /// Offsets spread between runs: each run's drawn with this standard deviation, PEN=SD.
    #[arg(long = "offset-spread", value_name = "PEN=SD")]
    pub offset_spread: Vec<String>,
    /// A drift per run: its rate drawn with this standard deviation, PEN=SD per s.
    #[arg(long = "drift", value_name = "PEN=SD")]
    pub drift: Vec<String>,
    /// Quantise to this many bits over ±full scale.
    #[arg(long, value_name = "N")]
    pub bits: Option<u32>,
    /// The recorder starts at this time, s.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub start: f64,
    /// Sampling rate, Hz.
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

#[derive(Debug, Args)]
pub struct PotsArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
    /// The published pot table (default: table2.yaml beside the patch, if there is one).
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Print a JSON array of {pot, expression, computed, setting, published, status, …}.
    #[arg(long)]
    pub json: bool,
}
