//! The command line's words.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(name = "patchboard", version, about = "Analog-computer emulator and model-diagnosis tool", long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a patch: print a summary, write the recorder's CSV and chart.
    Run(RunArgs),
    /// Validate a patch and print the compiled evaluation order.
    Check(PatchArgs),
    /// Check every pot's setting against its expression and the published table.
    Pots(PotsArgs),
    /// List every component kind.
    Kinds,
}

/// A patch with its modifications and overrides.
#[derive(Debug, Args)]
pub struct PatchArgs {
    /// The patch file (YAML).
    pub patch: PathBuf,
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    Rk4,
    Dopri,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub patch: PatchArgs,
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
    /// Stop at the first overload.
    #[arg(long)]
    pub halt_on_overload: bool,
    /// Write the recorder's samples (physical units) here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the recorder chart (PNG) here.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Layout::Overlay)]
    pub layout: Layout,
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
