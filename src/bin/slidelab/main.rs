//! `slidelab`: run cases from the command line.
//!
//!   slidelab preset [NAME]          print a preset case as JSON (default: paper), naming its
//!                                   schema with "$schema"
//!   slidelab run CASE.json|- [--out DIR]
//!                                   run the case and its zero-amplitude twin; summary JSON on
//!                                   stdout, every series as CSV in DIR
//!   slidelab validate CASE.json|-   list the case's problems (exit 2 if any)
//!   slidelab schema                 print the JSON Schema of a case file
//!   slidelab sweep STUDY.json [--out DIR]
//!                                   a one- or two-parameter sweep (JSON on stdout, CSV in DIR)
//!   slidelab limit CASE.json [--min-hook-load-n N] [--tolerance-m M] [--envelope] [--out DIR]
//!                                   the sliding drilling limit with and without oscillators
//!   slidelab check-grid CASE.json [--out DIR]
//!                                   the case again with Δs and Δt halved: how far each figure moves
//!   slidelab optimize DESIGN.json [--out DIR]
//!                                   number and spacing of oscillators within pressure and fatigue
//!   slidelab bench [--repeat N] [--case paper|6000] [--path avx512|avx2|baseline] [--runs-only]
//!   slidelab bench --digests
//!                                   time the paper case, a 6000 m well, a sweep and a limit
//!
//! Exit status: 0 done, 1 a run or a write failed, 2 the input has problems (on stderr),
//! 64 the command line is wrong.

use serde::Serialize;
use slidelab::case::{self, FieldError};
use slidelab::study::{self, StudyError};
use std::io::Read;
use std::path::Path;
use std::process::ExitCode;

mod bench;
mod digests;
mod export;

const USAGE: &str = "usage:
  slidelab preset [paper|no_oscillators|one_tool_near_bit|long_lateral]
  slidelab run CASE.json|- [--out DIR]
  slidelab validate CASE.json|-
  slidelab schema
  slidelab sweep STUDY.json|- [--out DIR]
  slidelab limit CASE.json|- [--min-hook-load-n N] [--tolerance-m M] [--max-md-m M] [--envelope]
                 [--min-bit-speed-fraction F] [--criteria hook_load,sliding_to_bottom,lockup,vertical_buckling] [--out DIR]
  slidelab check-grid CASE.json|- [--out DIR]
  slidelab optimize DESIGN.json|- [--out DIR]
  slidelab bench [--repeat N] [--case paper|6000] [--path avx512|avx2|baseline] [--runs-only]
  slidelab bench --digests";

/// A case as a file: `"$schema"` first, so that an editor checks and completes it.
#[derive(Serialize)]
struct NamedCase<'a> {
    #[serde(rename = "$schema")]
    schema: &'a str,
    #[serde(flatten)]
    case: &'a case::Case,
}

fn usage() -> ExitCode {
    eprintln!("{USAGE}");
    ExitCode::from(64)
}

/// A file's text, or standard input for `-`.
fn read_text(arg: &str) -> Result<String, ExitCode> {
    let mut s = String::new();
    let r = if arg == "-" {
        std::io::stdin().read_to_string(&mut s).map(|_| ())
    } else {
        std::fs::read_to_string(arg).map(|t| s = t)
    };
    r.map_err(|e| {
        let what = if arg == "-" { "standard input" } else { arg };
        eprintln!("cannot read {what}: {e}");
        ExitCode::from(2)
    })?;
    Ok(s)
}

/// Read and decode the input named by the command's first argument.
fn read_input<T>(
    args: &[String],
    decode: impl Fn(&str) -> Result<T, Vec<FieldError>>,
) -> Result<T, ExitCode> {
    let path = args.get(1).ok_or_else(usage)?;
    let text = read_text(path)?;
    decode(&text).map_err(|errors| report(&errors))
}

fn report(errors: &[FieldError]) -> ExitCode {
    eprintln!("the input has {} problem(s):", errors.len());
    for e in errors {
        eprintln!("  {e}");
    }
    ExitCode::from(2)
}

fn flag_value<'a>(args: &'a [String], name: &str) -> Option<&'a String> {
    let k = args.iter().position(|a| a == name)?;
    args.get(k + 1)
}

fn flag_f64(args: &[String], name: &str) -> Result<Option<f64>, ExitCode> {
    match flag_value(args, name) {
        None if args.iter().any(|a| a == name) => Err(usage()),
        None => Ok(None),
        Some(v) => v.parse().map(Some).map_err(|_| {
            eprintln!("{name} takes a number, got {v}");
            ExitCode::from(64)
        }),
    }
}

/// Print a result as JSON and write its CSV files to `--out DIR` if given; or report the error.
fn finish<T, J: Serialize>(
    args: &[String],
    result: Result<T, StudyError>,
    json: impl Fn(&T) -> &J,
    write: impl Fn(&Path, &T) -> std::io::Result<()>,
) -> ExitCode {
    let value = match result {
        Ok(v) => v,
        Err(StudyError::Invalid(errors)) => return report(&errors),
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(1);
        }
    };
    if let Some(dir) = flag_value(args, "--out") {
        if let Err(e) = std::fs::create_dir_all(dir).and_then(|_| write(Path::new(dir), &value)) {
            eprintln!("cannot write results to {dir}: {e}");
            return ExitCode::from(1);
        }
    }
    println!(
        "{}",
        serde_json::to_string_pretty(json(&value)).expect("results serialise")
    );
    ExitCode::SUCCESS
}

fn run(args: &[String]) -> Result<ExitCode, ExitCode> {
    let cmd = args.first().ok_or_else(usage)?;
    Ok(match cmd.as_str() {
        "preset" => {
            let name = args.get(1).map_or("paper", String::as_str);
            let c = case::preset(name).ok_or_else(|| {
                eprintln!("no preset named {name}");
                usage()
            })?;
            let named = NamedCase {
                schema: case::SCHEMA_FILE,
                case: &c,
            };
            println!(
                "{}",
                serde_json::to_string_pretty(&named).expect("case serialises")
            );
            ExitCode::SUCCESS
        }
        "schema" => {
            println!(
                "{}",
                serde_json::to_string_pretty(&case::json_schema()).expect("schema serialises")
            );
            ExitCode::SUCCESS
        }
        "validate" => {
            let c = read_input(args, case::from_json)?;
            let errors = slidelab::validate(&c);
            if !errors.is_empty() {
                return Err(report(&errors));
            }
            println!("ok");
            ExitCode::SUCCESS
        }
        "run" => {
            let c = read_input(args, case::from_json)?;
            finish(
                args,
                study::run_pair(&c),
                |p| &p.summary,
                export::write_csv_dir,
            )
        }
        "check-grid" => {
            let c = read_input(args, case::from_json)?;
            let result = study::grid_check::check_grid(&c);
            finish(args, result, |r| r, export::write_grid_check)
        }
        "sweep" => {
            let s = read_input(args, study::sweep::from_json)?;
            finish(args, study::sweep::run(&s), |r| r, export::write_sweep)
        }
        "limit" => {
            let c = read_input(args, case::from_json)?;
            let mut settings = study::limit::LimitSettings::default();
            if let Some(v) = flag_f64(args, "--min-hook-load-n")? {
                settings.min_hook_load_n = v;
            }
            if let Some(v) = flag_f64(args, "--tolerance-m")? {
                settings.tolerance_m = v.max(0.5);
            }
            if let Some(v) = flag_f64(args, "--max-md-m")? {
                settings.max_md_m = v;
            }
            if args.iter().any(|a| a == "--envelope") {
                settings.basis = study::limit::Basis::Envelope;
            }
            if let Some(v) = flag_f64(args, "--min-bit-speed-fraction")? {
                settings.min_bit_speed_fraction = v;
            }
            if let Some(list) = flag_value(args, "--criteria") {
                settings.criteria = list
                    .split(',')
                    .map(|name| {
                        serde_json::from_value(serde_json::Value::String(name.trim().into()))
                            .map_err(|_| {
                                eprintln!("--criteria: \"{name}\" is not one of hook_load, sliding_to_bottom, lockup, vertical_buckling");
                                ExitCode::from(2)
                            })
                    })
                    .collect::<Result<_, _>>()?;
            }
            let result = study::limit::sliding_limit(&c, &settings);
            finish(args, result, |r| r, export::write_limit)
        }
        "optimize" | "optimise" => {
            let d = read_input(args, study::design::from_json)?;
            finish(
                args,
                study::design::optimise(&d),
                |r| r,
                export::write_design,
            )
        }
        "bench" if args.iter().any(|a| a == "--digests") => {
            digests::print();
            ExitCode::SUCCESS
        }
        "bench" => {
            let repeat = flag_f64(args, "--repeat")?.map_or(3, |v| v.max(1.0) as usize);
            bench::run(&bench::Options {
                repeat,
                case: flag_value(args, "--case").cloned(),
                path: flag_value(args, "--path").cloned(),
                runs_only: args.iter().any(|a| a == "--runs-only"),
            });
            ExitCode::SUCCESS
        }
        _ => return Err(usage()),
    })
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    run(&args).unwrap_or_else(|code| code)
}
