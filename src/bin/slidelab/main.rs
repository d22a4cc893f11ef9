//! `slidelab`: run cases from the command line.
//!
//!   slidelab preset [NAME]          print a preset case as JSON (default: paper)
//!   slidelab run CASE.json|- [--out DIR]
//!                                   run the case and its zero-amplitude twin; summary JSON on
//!                                   stdout, every series as CSV in DIR
//!   slidelab validate CASE.json|-   list the case's problems (exit 2 if any)
//!   slidelab sweep STUDY.json [--out DIR]
//!                                   a one- or two-parameter sweep (JSON on stdout, CSV in DIR)
//!   slidelab limit CASE.json [--min-hook-load-n N] [--tolerance-m M] [--out DIR]
//!                                   the sliding drilling limit with and without oscillators
//!   slidelab optimize DESIGN.json [--out DIR]
//!                                   number and spacing of oscillators within pressure and fatigue
//!   slidelab bench [--repeat N]     time the paper case, a 6000 m well, a sweep and a limit

use slidelab::case::{self, Case, FieldError};
use slidelab::study;
use std::io::Read;
use std::path::Path;
use std::process::ExitCode;

mod bench;
mod export;

fn usage() -> ExitCode {
    eprintln!(
        "usage:\n  slidelab preset [paper|no_oscillators|one_tool_near_bit|long_lateral]\n  slidelab run CASE.json|- [--out DIR]\n  slidelab validate CASE.json|-\n  slidelab sweep STUDY.json [--out DIR]\n  slidelab limit CASE.json [--min-hook-load-n N] [--tolerance-m M] [--envelope] [--out DIR]\n  slidelab optimize DESIGN.json [--out DIR]\n  slidelab bench [--repeat N]"
    );
    ExitCode::from(64)
}

fn read_case(arg: &str) -> Result<Case, ExitCode> {
    let text = if arg == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map_err(|e| {
            eprintln!("cannot read the case from standard input: {e}");
            ExitCode::from(2)
        })?;
        s
    } else {
        std::fs::read_to_string(arg).map_err(|e| {
            eprintln!("cannot read {arg}: {e}");
            ExitCode::from(2)
        })?
    };
    case::from_json(&text).map_err(|errors| report(&errors))
}

fn report(errors: &[FieldError]) -> ExitCode {
    eprintln!("the case has {} problem(s):", errors.len());
    for e in errors {
        eprintln!("  {e}");
    }
    ExitCode::from(2)
}

fn read_text(arg: &str) -> Result<String, ExitCode> {
    let mut s = String::new();
    let r = if arg == "-" {
        std::io::stdin().read_to_string(&mut s).map(|_| ())
    } else {
        std::fs::read_to_string(arg).map(|t| s = t)
    };
    r.map_err(|e| {
        eprintln!("cannot read {arg}: {e}");
        ExitCode::from(2)
    })?;
    Ok(s)
}

fn out_dir(args: &[String]) -> Option<String> {
    let k = args.iter().position(|a| a == "--out")?;
    args.get(k + 1).cloned()
}

fn flag_f64(args: &[String], name: &str) -> Option<f64> {
    let k = args.iter().position(|a| a == name)?;
    args.get(k + 1)?.parse().ok()
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

fn study_error(e: study::StudyError) -> ExitCode {
    match e {
        study::StudyError::Invalid(errors) => report(&errors),
        e => {
            eprintln!("{e}");
            ExitCode::from(1)
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = args.first() else {
        return usage();
    };
    match cmd.as_str() {
        "preset" => {
            let name = args.get(1).map_or("paper", String::as_str);
            match case::preset(name) {
                Some(c) => {
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&c).expect("case serialises")
                    );
                    ExitCode::SUCCESS
                }
                None => {
                    eprintln!("no preset named {name}");
                    usage()
                }
            }
        }
        "validate" => {
            let Some(path) = args.get(1) else {
                return usage();
            };
            let c = match read_case(path) {
                Ok(c) => c,
                Err(code) => return code,
            };
            let errors = case::validate(&c);
            if errors.is_empty() {
                println!("ok");
                ExitCode::SUCCESS
            } else {
                report(&errors)
            }
        }
        "run" => {
            let Some(path) = args.get(1) else {
                return usage();
            };
            let out_dir = match args.iter().position(|a| a == "--out") {
                Some(k) => match args.get(k + 1) {
                    Some(d) => Some(d.clone()),
                    None => return usage(),
                },
                None => None,
            };
            let c = match read_case(path) {
                Ok(c) => c,
                Err(code) => return code,
            };
            match study::run_pair(&c) {
                Ok(pair) => {
                    if let Some(dir) = out_dir {
                        if let Err(e) = export::write_csv_dir(Path::new(&dir), &pair) {
                            eprintln!("cannot write results to {dir}: {e}");
                            return ExitCode::from(1);
                        }
                    }
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&pair.summary).expect("summary serialises")
                    );
                    ExitCode::SUCCESS
                }
                Err(study::StudyError::Invalid(errors)) => report(&errors),
                Err(e) => {
                    eprintln!("{e}");
                    ExitCode::from(1)
                }
            }
        }
        "sweep" => {
            let Some(path) = args.get(1) else {
                return usage();
            };
            let text = match read_text(path) {
                Ok(t) => t,
                Err(code) => return code,
            };
            let study = match study::sweep::from_json(&text) {
                Ok(s) => s,
                Err(errors) => return report(&errors),
            };
            match study::sweep::run(&study) {
                Ok(result) => {
                    if let Some(dir) = out_dir(&args) {
                        if let Err(e) = export::write_sweep(Path::new(&dir), &result) {
                            eprintln!("cannot write results to {dir}: {e}");
                            return ExitCode::from(1);
                        }
                    }
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&result).expect("serialises")
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => study_error(e),
            }
        }
        "limit" => {
            let Some(path) = args.get(1) else {
                return usage();
            };
            let c = match read_case(path) {
                Ok(c) => c,
                Err(code) => return code,
            };
            let mut settings = study::limit::LimitSettings::default();
            if let Some(v) = flag_f64(&args, "--min-hook-load-n") {
                settings.min_hook_load_n = v;
            }
            if let Some(v) = flag_f64(&args, "--tolerance-m") {
                settings.tolerance_m = v.max(0.5);
            }
            if args.iter().any(|a| a == "--envelope") {
                settings.basis = study::limit::Basis::Envelope;
            }
            if let Some(v) = flag_f64(&args, "--max-md-m") {
                settings.max_md_m = v;
            }
            match study::limit::sliding_limit(&c, &settings) {
                Ok(result) => {
                    if let Some(dir) = out_dir(&args) {
                        let csv = format!(
                            "limit_md_m,limit_md_no_osc_m,governing,governing_md_m,extension_m\n{},{},{:?},{},{}\n",
                            opt(result.limit_md_m), opt(result.limit_md_no_osc_m), result.governing, result.governing_md_m, opt(result.extension_m)
                        );
                        if let Err(e) = std::fs::create_dir_all(&dir)
                            .and_then(|_| std::fs::write(Path::new(&dir).join("limit.csv"), csv))
                        {
                            eprintln!("cannot write results to {dir}: {e}");
                            return ExitCode::from(1);
                        }
                    }
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&result).expect("serialises")
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => study_error(e),
            }
        }
        "optimize" | "optimise" => {
            let Some(path) = args.get(1) else {
                return usage();
            };
            let text = match read_text(path) {
                Ok(t) => t,
                Err(code) => return code,
            };
            let design = match study::design::from_json(&text) {
                Ok(d) => d,
                Err(errors) => return report(&errors),
            };
            match study::design::optimise(&design) {
                Ok(result) => {
                    if let Some(dir) = out_dir(&args) {
                        if let Err(e) = export::write_design(Path::new(&dir), &result) {
                            eprintln!("cannot write results to {dir}: {e}");
                            return ExitCode::from(1);
                        }
                    }
                    println!(
                        "{}",
                        serde_json::to_string_pretty(&result).expect("serialises")
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => study_error(e),
            }
        }
        "bench" => {
            let repeat = args
                .iter()
                .position(|a| a == "--repeat")
                .and_then(|k| args.get(k + 1))
                .and_then(|s| s.parse().ok())
                .unwrap_or(3);
            bench::run(repeat);
            ExitCode::SUCCESS
        }
        _ => usage(),
    }
}
