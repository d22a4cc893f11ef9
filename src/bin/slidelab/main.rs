//! `slidelab`: run cases from the command line.
//!
//!   slidelab preset [NAME]          print a preset case as JSON (default: paper)
//!   slidelab run CASE.json|- [--out DIR]
//!                                   run the case and its zero-amplitude twin; summary JSON on
//!                                   stdout, every series as CSV in DIR
//!   slidelab validate CASE.json|-   list the case's problems (exit 2 if any)
//!   slidelab bench [--repeat N]     time the paper case and a 6000 m well

use slidelab::case::{self, Case, FieldError};
use slidelab::study;
use std::io::Read;
use std::path::Path;
use std::process::ExitCode;

mod bench;
mod export;

fn usage() -> ExitCode {
    eprintln!(
        "usage:\n  slidelab preset [paper|no_oscillators|one_tool_near_bit|long_lateral]\n  slidelab run CASE.json|- [--out DIR]\n  slidelab validate CASE.json|-\n  slidelab bench [--repeat N]"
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
