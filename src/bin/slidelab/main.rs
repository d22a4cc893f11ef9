//! `slidelab`: run cases from the command line.
//!
//! The commands, their arguments and their help come from the [`Cli`] type below (clap's derive
//! API): `slidelab --help`, `slidelab help COMMAND` or `slidelab COMMAND --help` prints them.
//!
//!   slidelab preset [NAME]          print a preset case as JSON (default: paper), naming its
//!                                   schema with "$schema"
//!   slidelab run CASE.json|- [--out DIR]
//!                                   run the case and its zero-amplitude twin; summary JSON on
//!                                   stdout, every series as CSV in DIR
//!   slidelab validate CASE.json|-   list the case's problems
//!   slidelab schema [case|study|design]
//!                                   print the JSON Schema of a case, study or design file
//!   slidelab sweep STUDY.json|- [--out DIR] [--plan]
//!                                   a one- or two-parameter sweep (JSON on stdout, CSV in DIR);
//!                                   --plan prints its points as JSON Lines for `batch` instead
//!   slidelab batch JOBS.jsonl|- [--shard I/N] [--out FILE]
//!                                   cases or sweep points, one a line, on every core; JSON Lines
//!   slidelab batch-merge SHARD.jsonl...  [--out FILE]
//!                                   the shards' outputs as one, as an unsharded batch gives it
//!   slidelab limit CASE.json|- [--min-hook-load-n N] [--tolerance-m M] [--max-md-m M]
//!                  [--envelope] [--min-bit-speed-fraction F] [--criteria LIST] [--out DIR]
//!                                   the sliding drilling limit with and without oscillators
//!   slidelab check-grid CASE.json|- [--out DIR]
//!                                   the case again with Δs and Δt halved: how far each figure moves
//!   slidelab optimize DESIGN.json|- [--out DIR]
//!                                   number and spacing of oscillators within pressure and fatigue
//!   slidelab broomstick CASE.json|- [--settings S.json] [--measured M.csv] [--out DIR]
//!                                   hook load against bit depth for a fan of friction factors
//!   slidelab calibrate CASE.json|- MEASURED.csv [--units si|oilfield] [--case-out C.json]
//!                                   friction factors fitted to measured hook loads
//!   slidelab odds CASE.json|- --open-hole P10,P50,P90 [--cased-hole P10,P50,P90]
//!                                   the sliding limit as P10/P50/P90
//!   slidelab bench [--repeat N] [--case paper|6000] [--path avx512|avx2|baseline] [--runs-only]
//!   slidelab bench --digests
//!                                   time the paper case, a 6000 m well, a sweep and a limit
//!   slidelab completions bash|zsh|fish|elvish|powershell
//!                                   a shell completion script on stdout
//!
//! Exit status (the same table is in `slidelab --help` and the README):
//!
//! | code | meaning                                                                          |
//! |------|----------------------------------------------------------------------------------|
//! | 0    | done; also `--help` and `--version`                                              |
//! | 1    | a run failed (the solver stopped, or the limit search met a depth it can't judge) |
//! | 2    | the input has problems: a file that is not JSON, or is not a valid case, study or |
//! |      | design, or a `limit` setting out of its range; each problem on stderr, by field  |
//! | 64   | the command line is wrong (unknown command or flag, missing or unparsable value) |
//! | 66   | an input file (or standard input) cannot be read                                 |
//! | 73   | the `--out` folder cannot be made or written                                     |
//!
//! 2 is kept for invalid input, as before the parser moved to clap, so that scripts testing for
//! it keep working; 64, 66 and 73 are `sysexits.h`'s EX_USAGE, EX_NOINPUT and EX_CANTCREAT.

use clap::builder::PossibleValuesParser;
use clap::{Args, CommandFactory, Parser, Subcommand};
use serde::Serialize;
use slidelab::case::{self, FieldError};
use slidelab::study::{self, limit, StudyError};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod batch;
mod bench;
mod digests;
mod export;
mod rig;

/// The exit statuses of the table in the module's documentation.
mod status {
    pub const RUN_FAILED: u8 = 1;
    pub const INVALID_INPUT: u8 = 2;
    pub const USAGE: u8 = 64;
    pub const NO_INPUT: u8 = 66;
    pub const CANNOT_WRITE: u8 = 73;
}

const EXIT_STATUS_HELP: &str = "\
Exit status:
  0   done (also --help and --version)
  1   a run failed
  2   the input has problems (each on stderr, by field), or a limit setting is out of range
  64  the command line is wrong
  66  an input file or standard input cannot be read
  73  the --out folder cannot be made or written";

#[derive(Parser)]
#[command(
    name = "slidelab",
    version,
    about = "Axial drillstring dynamics with drag-reduction oscillators: hook load, friction and sliding limits",
    long_about = "Axial drillstring dynamics with drag-reduction oscillators: hook load, friction \
and sliding limits.\n\nEvery input is a JSON file (or `-` for standard input); `slidelab preset` \
prints one to start from and `slidelab schema` its JSON Schema. Results are JSON on standard \
output; `--out DIR` also writes them as CSV files (SI units) into DIR.",
    after_help = EXIT_STATUS_HELP,
    arg_required_else_help = true,
    max_term_width = 100
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a preset case as JSON, to edit and run
    #[command(
        long_about = "Print a preset case as JSON, to edit and run. Its first key, \"$schema\", \
names the case file's JSON Schema (`slidelab schema`) for editors; SlideLab ignores it."
    )]
    Preset {
        /// The preset
        #[arg(default_value = "paper", value_parser = preset_parser())]
        name: String,
    },
    /// Run a case and its twin without oscillators; print the summary as JSON
    #[command(
        long_about = "Run a case and its twin without oscillators (every tool's amplitude set to \
zero) and print the summary as JSON: friction reduction, mean hook load with and without the \
tools, the hook-load swing, margins to every limit criterion, warnings.\n\nWith --out DIR, also \
writes into DIR: time_series.csv (hook load, WOB and the probes against time), along_string.csv \
(window means along MD), space_time.csv and space_time_velocity.csv (each node's state and \
velocity against time, about 21 MB for the paper case) and summary.json. Each column is tagged \
with_osc or no_osc; SI units."
    )]
    Run {
        #[command(flatten)]
        input: CaseInput,
        #[command(flatten)]
        out: OutDir,
    },
    /// List a case's problems, each by field, or print "ok"
    Validate {
        #[command(flatten)]
        input: CaseInput,
    },
    /// Print the JSON Schema (draft 2020-12) of a case, study or design file
    Schema {
        /// Which file's schema
        #[arg(default_value = "case", value_parser = ["case", "study", "design"])]
        file: String,
    },
    /// Run a one- or two-parameter sweep of a study file
    #[command(
        long_about = "Run a one- or two-parameter sweep: a study file names a case (or a preset) \
and one or two parameters with their values. Each point runs with its twin without \
oscillators. Prints the table as JSON; with --out DIR, also writes DIR/sweep.csv.\n\nWith \
--plan, runs nothing and prints the study's points as JSON Lines, {coordinates, label, case} \
one a line: the input of `slidelab batch`, to spread a large sweep over machines."
    )]
    Sweep {
        /// The study file, or - for standard input
        #[arg(value_name = "STUDY.json|-")]
        input: PathBuf,
        #[command(flatten)]
        out: OutDir,
        /// Print the points as JSON Lines (the input of `slidelab batch`) instead of running them
        #[arg(long, conflicts_with = "out")]
        plan: bool,
    },
    /// Run a file of cases or sweep points, one a line (JSON Lines), on every core
    #[command(
        long_about = "Run a file of jobs, one JSON object a line (JSON Lines), on every core: a \
case (as `slidelab preset` prints it, on one line) gives {\"index\", \"jobs\", \"summary\"}, the summary \
of `slidelab run`; a sweep point {coordinates, label, case} (`slidelab sweep --plan`) gives \
{\"index\", \"point\"}, the sweep's row. Jobs are numbered from 0 in file order, blank lines \
skipped. A line that is not a valid job, or whose run fails, gives {\"index\", \"error\"} and \
the others run all the same; the exit status is then 2 (invalid) or 1 (run failed).\n\n\
--shard I/N runs only the jobs whose index is I-1 modulo N, so that N processes (a Slurm job \
array, Kubernetes indexed Jobs, GNU parallel) share a campaign; `slidelab batch-merge` of \
their outputs is, byte for byte, the output of one unsharded run."
    )]
    Batch {
        /// The jobs file, or - for standard input
        #[arg(value_name = "JOBS.jsonl|-")]
        input: PathBuf,
        /// Run only shard I of N (1 <= I <= N): the jobs whose index is I-1 modulo N
        #[arg(long, value_name = "I/N", value_parser = batch::parse_shard)]
        shard: Option<batch::Shard>,
        /// Write the output lines into this file rather than on standard output
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Merge the outputs of `batch --shard` into the output of one unsharded run
    #[command(
        long_about = "Merge the outputs of `slidelab batch --shard I/N`, in any order, into \
one file in job order: byte for byte what one unsharded `slidelab batch` prints. Refuses a job \
that appears twice or jobs that are missing (a shard's file not given), naming the file."
    )]
    BatchMerge {
        /// The shards' output files
        #[arg(value_name = "SHARD.jsonl", required = true)]
        inputs: Vec<PathBuf>,
        /// Write the merged lines into this file rather than on standard output
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Search the deepest TD that still slides, with and without the oscillators
    #[command(
        long_about = "Search the deepest TD that still slides, with and without the \
oscillators, criterion by criterion; each limit with its 95 % interval. Prints the result as \
JSON; with --out DIR, also writes DIR/limit.csv. A setting out of its range is refused (exit 2), \
never moved into it."
    )]
    Limit {
        #[command(flatten)]
        input: CaseInput,
        #[command(flatten)]
        settings: LimitFlags,
        #[command(flatten)]
        out: OutDir,
    },
    /// Run a case on its grid and with Δs and Δt halved: how far each figure moves
    #[command(
        long_about = "Run a case on its own grid and with Δs and Δt halved, and print every \
summary figure on both with its relative change, flagging those that moved more than 2 %. With \
--out DIR, also writes DIR/grid_check.csv."
    )]
    CheckGrid {
        #[command(flatten)]
        input: CaseInput,
        #[command(flatten)]
        out: OutDir,
    },
    /// Choose the number and spacing of oscillators within pressure and fatigue limits
    #[command(
        visible_alias = "optimise",
        long_about = "Choose the number and spacing of oscillators with the most friction \
reduction inside a pump-pressure budget and a Goodman fatigue limit, from a design file (a case \
or preset, the budget, each tool's pressure drop, the material's limits). Prints the result as \
JSON; with --out DIR, also writes DIR/designs.csv."
    )]
    Optimize {
        /// The design file, or - for standard input
        #[arg(value_name = "DESIGN.json|-")]
        input: PathBuf,
        #[command(flatten)]
        out: OutDir,
    },
    /// Hook load against bit depth for a fan of friction factors (the broomstick chart)
    #[command(
        long_about = "Hook load against bit depth, from a start depth to TD with the string \
following the bit, for pick-up, slack-off, rotating off bottom and sliding on bottom at the \
case's WOB, each for a fan of friction factors (default 0.10 to 0.40 by 0.05, cased and open \
hole apart), from the soft-string statics; and sliding with the case's oscillators from the \
dynamics at a few depths, the friction they mobilised between them. --settings takes a JSON \
file of `BroomstickSettings`; --measured adds a file of measured hook loads to the output. With \
--out DIR, also writes DIR/broomstick.csv."
    )]
    Broomstick {
        #[command(flatten)]
        input: CaseInput,
        /// Chart settings (JSON: start_md_m, step_m, open_hole_factors, cased_hole_factors,
        /// block_weight_n, operations, dynamics_depths)
        #[arg(long, value_name = "SETTINGS.json")]
        settings: Option<PathBuf>,
        /// Measured hook loads to put on the chart (CSV: bit MD, hook load, operation)
        #[arg(long, value_name = "MEASURED.csv")]
        measured: Option<PathBuf>,
        #[command(flatten)]
        measured_input: rig::MeasuredInput,
        #[command(flatten)]
        out: OutDir,
    },
    /// Fit the friction factors to measured hook loads (pick-up, slack-off, sliding)
    #[command(
        long_about = "Fit the cased- and open-hole friction factors to measured hook loads by \
least squares on the soft-string statics, per operation and jointly, each with its 95 % \
interval; list the residuals, flag outliers and say when pick-up and slack-off disagree. The \
measured file is CSV (comma, semicolon or tab): bit MD, hook load, operation, and optionally \
time, block weight and WOB, in any order under a header that may give units (`Bit depth (ft)`, \
`Hook load [klbf]`); without a header, bit MD, hook load, operation in --units. Each bad line is \
named on stderr and skipped. --case-out writes the case with the fitted factors put in. With \
--out DIR, also writes DIR/calibration.csv."
    )]
    Calibrate {
        #[command(flatten)]
        input: CaseInput,
        /// The measured hook loads, or - for standard input
        #[arg(value_name = "MEASURED.csv|-")]
        measured: PathBuf,
        #[command(flatten)]
        measured_input: rig::MeasuredInput,
        /// Write the case with the fitted factors put in
        #[arg(long, value_name = "CASE.json")]
        case_out: Option<PathBuf>,
        /// Which fit --case-out puts in
        #[arg(long, value_enum, default_value_t = rig::Which::Joint)]
        fit: rig::Which,
        #[command(flatten)]
        out: OutDir,
    },
    /// The sliding limit as P10/P50/P90 from a friction range
    #[command(
        long_about = "The sliding limit with and without the oscillators, and the extension \
they buy, as P10/P50/P90 (percentiles: the P10 limit is deeper nine times in ten) from the \
open- and cased-hole friction factors given as P10,P50,P90. One input varying maps exactly (the \
limit at the P90 friction is the P10 limit); both varying are searched on their 3 × 3 grid, \
interpolated and sampled, with the sampling error stated. With --out DIR, also writes \
DIR/odds.csv."
    )]
    Odds {
        #[command(flatten)]
        input: CaseInput,
        /// Open-hole friction factor as P10,P50,P90
        #[arg(long, value_name = "P10,P50,P90", value_parser = rig::quantiles_parser)]
        open_hole: Option<slidelab::study::odds::Quantiles>,
        /// Cased-hole friction factor as P10,P50,P90
        #[arg(long, value_name = "P10,P50,P90", value_parser = rig::quantiles_parser)]
        cased_hole: Option<slidelab::study::odds::Quantiles>,
        /// Samples where both vary
        #[arg(long, value_name = "N", default_value_t = 20_000)]
        samples: usize,
        #[command(flatten)]
        settings: LimitFlags,
        #[command(flatten)]
        out: OutDir,
    },
    /// Time the solver: the paper case, a 6000 m well, a sweep and a limit
    #[command(
        long_about = "Time the solver: run time, ns per node-step and peak memory for the paper \
case and a 6000 m well on every vector path this CPU has, a step with and without the analysis \
window's sums, a 10-point sweep and two sliding-limit searches. --digests instead prints a \
digest of ten cases' whole output on every vector path."
    )]
    Bench {
        /// Runs of each case; the median is shown
        #[arg(long, value_name = "N", default_value_t = 3,
              value_parser = clap::value_parser!(u64).range(1..=1000))]
        repeat: u64,
        /// Time only this case
        #[arg(long, value_name = "CASE", value_parser = ["paper", "6000"])]
        case: Option<String>,
        /// Time only this vector path
        #[arg(long, value_name = "PATH", value_parser = ["avx512", "avx2", "baseline"])]
        path: Option<String>,
        /// Only the table of single runs (no window, sweep or limit)
        #[arg(long)]
        runs_only: bool,
        /// Print a digest of each check case's output on every vector path instead
        #[arg(long, conflicts_with_all = ["repeat", "case", "path", "runs_only"])]
        digests: bool,
    },
    /// Print a shell completion script
    #[command(
        long_about = "Print a completion script for the shell on standard output. For example, \
in bash: `slidelab completions bash > ~/.local/share/bash-completion/completions/slidelab`; in \
zsh, into a folder on $fpath as `_slidelab`; in fish: `slidelab completions fish > \
~/.config/fish/completions/slidelab.fish`."
    )]
    Completions {
        /// The shell
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

#[derive(Args)]
struct CaseInput {
    /// The case file, or - for standard input
    #[arg(value_name = "CASE.json|-")]
    input: PathBuf,
}

#[derive(Args)]
struct OutDir {
    /// Also write the results as CSV files into this folder (made if missing)
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// The limit search's settings; each unset one keeps `LimitSettings::default()`'s value, and
/// each set one is checked by the library's `check_settings` (the one place of the ranges).
#[derive(Args)]
struct LimitFlags {
    /// The lowest hook load allowed, the minimum slack-off weight (N) [default: 0]
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    min_hook_load_n: Option<f64>,
    /// The search's resolution, 0.001 to 500 m [default: 10]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    tolerance_m: Option<f64>,
    /// The deepest TD searched, at most 20000 m [default: 12000]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    max_md_m: Option<f64>,
    /// Judge the vibration's extremes rather than the window means
    #[arg(long)]
    envelope: bool,
    /// Sliding to bottom: the bit's mean speed as a fraction of the hook's, 0 to 1 [default: 0.9]
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    min_bit_speed_fraction: Option<f64>,
    /// The criteria that govern the limit [default: hook_load,sliding_to_bottom,lockup]
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = criterion_parser())]
    criteria: Option<Vec<String>>,
}

/// The flag that sets each of `LimitSettings`' checked fields, to name it in a refusal.
const LIMIT_FLAGS: [(&str, &str); 5] = [
    ("min_hook_load_n", "--min-hook-load-n"),
    ("tolerance_m", "--tolerance-m"),
    ("max_md_m", "--max-md-m"),
    ("min_bit_speed_fraction", "--min-bit-speed-fraction"),
    ("criteria", "--criteria"),
];

/// The presets' names, with their descriptions, from the library's own list.
fn preset_parser() -> PossibleValuesParser {
    PossibleValuesParser::new(
        case::preset_names()
            .iter()
            .map(|&(name, about)| clap::builder::PossibleValue::new(name).help(about)),
    )
}

/// The limit criteria's names as the case and result files spell them (serde's).
fn criterion_parser() -> PossibleValuesParser {
    PossibleValuesParser::new(limit::ALL_CRITERIA.iter().map(|c| {
        let name = serde_json::to_value(c).expect("a criterion serialises");
        clap::builder::PossibleValue::new(name.as_str().expect("as a string").to_string())
            .help(c.words())
    }))
}

/// Why a command stopped, printed once on stderr by `main`.
enum Failure {
    /// The input could not be read: its name and the system's reason.
    NoInput(String, std::io::Error),
    /// The input was read but has problems: its name, and each problem by field.
    Invalid(String, Vec<FieldError>),
    /// A limit setting given on the command line is out of its range.
    Settings(Vec<FieldError>),
    /// The solver or the search stopped.
    RunFailed(String),
    /// The results folder could not be made or written.
    CannotWrite(PathBuf, std::io::Error),
    /// A batch wrote every line's output, but some lines were invalid or their runs failed
    /// (each already reported on stderr): the exit status to give.
    SomeJobsFailed(u8),
}

impl Failure {
    fn report(&self) -> ExitCode {
        match self {
            Failure::NoInput(name, e) => {
                eprintln!("slidelab: cannot read {name}: {e}");
                ExitCode::from(status::NO_INPUT)
            }
            Failure::Invalid(name, errors) => {
                for e in errors {
                    // A syntax error has no field: serde_path_to_error names it "?".
                    if e.field.is_empty() || e.field == "?" {
                        eprintln!("{name}: {}", e.message);
                    } else {
                        eprintln!("{name}: {}: {}", e.field, e.message);
                    }
                }
                ExitCode::from(status::INVALID_INPUT)
            }
            Failure::Settings(errors) => {
                for e in errors {
                    let flag = LIMIT_FLAGS
                        .iter()
                        .find(|(field, _)| *field == e.field)
                        .map_or(String::new(), |(_, flag)| format!(" (set by {flag})"));
                    eprintln!("slidelab limit: {e}{flag}");
                }
                ExitCode::from(status::INVALID_INPUT)
            }
            Failure::RunFailed(message) => {
                eprintln!("slidelab: {}", message.trim_end());
                ExitCode::from(status::RUN_FAILED)
            }
            Failure::CannotWrite(dir, e) => {
                eprintln!("slidelab: cannot write results to {}: {e}", dir.display());
                ExitCode::from(status::CANNOT_WRITE)
            }
            Failure::SomeJobsFailed(code) => ExitCode::from(*code),
        }
    }
}

/// A case as a file: `"$schema"` first, so that an editor checks and completes it.
#[derive(Serialize)]
struct NamedCase<'a> {
    #[serde(rename = "$schema")]
    schema: &'a str,
    #[serde(flatten)]
    case: &'a case::Case,
}

/// An input file's name as messages give it, and its text; `-` is standard input.
fn read_text(path: &Path) -> Result<(String, String), Failure> {
    let (name, bytes) = if path.as_os_str() == "-" {
        let mut bytes = Vec::new();
        let name = "<stdin>".to_string();
        match std::io::stdin().read_to_end(&mut bytes) {
            Ok(_) => (name, bytes),
            Err(e) => return Err(Failure::NoInput(name, e)),
        }
    } else {
        let name = path.display().to_string();
        match std::fs::read(path) {
            Ok(bytes) => (name, bytes),
            Err(e) => return Err(Failure::NoInput(name, e)),
        }
    };
    // Read but not text: the input's problem, like a JSON syntax error.
    match String::from_utf8(bytes) {
        Ok(text) => Ok((name, text)),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let problem = FieldError::new("", format!("not UTF-8 text (byte {at})"));
            Err(Failure::Invalid(name, vec![problem]))
        }
    }
}

/// Read and decode an input file, each problem tagged with the file's name.
fn read_input<T>(
    path: &Path,
    decode: impl Fn(&str) -> Result<T, Vec<FieldError>>,
) -> Result<(String, T), Failure> {
    let (name, text) = read_text(path)?;
    match decode(&text) {
        Ok(value) => Ok((name, value)),
        Err(errors) => Err(Failure::Invalid(name, errors)),
    }
}

/// Make the `--out` folder before any run, so that a folder that cannot be made is known
/// before minutes of computing rather than after.
fn prepare_out(out: &OutDir) -> Result<(), Failure> {
    match &out.out {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|e| Failure::CannotWrite(dir.clone(), e)),
        None => Ok(()),
    }
}

/// Print text on stdout. A closed pipe (`slidelab schema | head`) ends the output quietly.
fn print_stdout(text: &str) {
    let mut stdout = std::io::stdout().lock();
    let _ = writeln!(stdout, "{text}").and_then(|()| stdout.flush());
}

fn print_json(value: &impl Serialize) {
    print_stdout(&serde_json::to_string_pretty(value).expect("results serialise"));
}

/// Print a result as JSON and write its CSV files into `--out DIR` if given; or say why not.
fn finish<T, J: Serialize>(
    name: &str,
    out: &OutDir,
    result: Result<T, StudyError>,
    json: impl Fn(&T) -> &J,
    write: impl Fn(&Path, &T) -> std::io::Result<()>,
) -> Result<(), Failure> {
    let value = match result {
        Ok(v) => v,
        Err(StudyError::Invalid(errors)) => return Err(Failure::Invalid(name.into(), errors)),
        Err(e) => return Err(Failure::RunFailed(e.to_string())),
    };
    if let Some(dir) = &out.out {
        write(dir, &value).map_err(|e| Failure::CannotWrite(dir.clone(), e))?;
    }
    print_json(json(&value));
    Ok(())
}

fn limit_settings(flags: &LimitFlags) -> Result<limit::LimitSettings, Failure> {
    let mut settings = limit::LimitSettings::default();
    if let Some(v) = flags.min_hook_load_n {
        settings.min_hook_load_n = v;
    }
    if let Some(v) = flags.tolerance_m {
        settings.tolerance_m = v;
    }
    if let Some(v) = flags.max_md_m {
        settings.max_md_m = v;
    }
    if flags.envelope {
        settings.basis = limit::Basis::Envelope;
    }
    if let Some(v) = flags.min_bit_speed_fraction {
        settings.min_bit_speed_fraction = v;
    }
    if let Some(names) = &flags.criteria {
        settings.criteria = names
            .iter()
            .map(|name| {
                serde_json::from_value(serde_json::Value::String(name.clone()))
                    .expect("clap admits only the criteria's names")
            })
            .collect();
    }
    let errors = limit::check_settings(&settings);
    if errors.is_empty() {
        Ok(settings)
    } else {
        Err(Failure::Settings(errors))
    }
}

fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Preset { name } => {
            let c = case::preset(&name).expect("clap admits only the presets' names");
            print_json(&NamedCase {
                schema: case::SCHEMA_FILE,
                case: &c,
            });
            Ok(())
        }
        Command::Schema { file } => {
            let schema = match file.as_str() {
                "study" => study::sweep::json_schema(),
                "design" => study::design::json_schema(),
                _ => case::json_schema(),
            };
            print_json(&schema);
            Ok(())
        }
        Command::Validate { input } => {
            let (name, c) = read_input(&input.input, case::from_json)?;
            let errors = slidelab::validate(&c);
            if !errors.is_empty() {
                return Err(Failure::Invalid(name, errors));
            }
            print_stdout("ok");
            Ok(())
        }
        Command::Run { input, out } => {
            let (name, c) = read_input(&input.input, case::from_json)?;
            prepare_out(&out)?;
            finish(
                &name,
                &out,
                study::run_pair(&c),
                |p| &p.summary,
                export::write_csv_dir,
            )
        }
        Command::CheckGrid { input, out } => {
            let (name, c) = read_input(&input.input, case::from_json)?;
            prepare_out(&out)?;
            let result = study::grid_check::check_grid(&c);
            finish(&name, &out, result, |r| r, export::write_grid_check)
        }
        Command::Sweep {
            input, plan: true, ..
        } => {
            let (name, s) = read_input(&input, study::sweep::from_json)?;
            let plan = study::sweep::plan(&s).map_err(|errors| Failure::Invalid(name, errors))?;
            let mut text = String::new();
            for p in plan.points {
                let point = study::sweep::StudyCase {
                    coordinates: p.coordinates,
                    label: p.label,
                    case: p.case,
                };
                text.push_str(&serde_json::to_string(&point).expect("points serialise"));
                text.push('\n');
            }
            let mut stdout = std::io::stdout().lock();
            let _ = stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush());
            Ok(())
        }
        Command::Sweep { input, out, .. } => {
            let (name, s) = read_input(&input, study::sweep::from_json)?;
            prepare_out(&out)?;
            let result = study::sweep::run(&s);
            finish(&name, &out, result, |r| r, export::write_sweep)
        }
        Command::Limit {
            input,
            settings,
            out,
        } => {
            let (name, c) = read_input(&input.input, case::from_json)?;
            let settings = limit_settings(&settings)?;
            prepare_out(&out)?;
            let result = limit::sliding_limit(&c, &settings);
            finish(&name, &out, result, |r| r, export::write_limit)
        }
        Command::Optimize { input, out } => {
            let (name, d) = read_input(&input, study::design::from_json)?;
            prepare_out(&out)?;
            let result = study::design::optimise(&d);
            finish(&name, &out, result, |r| r, export::write_design)
        }
        Command::Broomstick {
            input,
            settings,
            measured,
            measured_input,
            out,
        } => rig::broomstick_command(&input.input, settings, measured, &measured_input, &out),
        Command::Calibrate {
            input,
            measured,
            measured_input,
            case_out,
            fit,
            out,
        } => rig::calibrate_command(
            &input.input,
            &measured,
            &measured_input,
            case_out,
            fit,
            &out,
        ),
        Command::Odds {
            input,
            open_hole,
            cased_hole,
            samples,
            settings,
            out,
        } => rig::odds_command(
            &input.input,
            open_hole,
            cased_hole,
            samples,
            &settings,
            &out,
        ),
        Command::Bench { digests: true, .. } => {
            digests::print();
            Ok(())
        }
        Command::Bench {
            repeat,
            case,
            path,
            runs_only,
            digests: false,
        } => {
            bench::run(&bench::Options {
                repeat: repeat as usize,
                case,
                path,
                runs_only,
            });
            Ok(())
        }
        Command::Batch { input, shard, out } => {
            batch::run(&input, shard.unwrap_or(batch::Shard::WHOLE), out.as_deref())
        }
        Command::BatchMerge { inputs, out } => batch::merge(&inputs, out.as_deref()),
        Command::Completions { shell } => {
            // Into memory first: clap_complete panics on a write error (a closed pipe).
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "slidelab", &mut script);
            let mut stdout = std::io::stdout().lock();
            let _ = stdout.write_all(&script).and_then(|()| stdout.flush());
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout and succeed; every other parse error (clap's
            // message with its suggestion or usage line) goes to stderr as a usage error.
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(status::USAGE)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
