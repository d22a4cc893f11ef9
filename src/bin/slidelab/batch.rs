//! `slidelab batch`: a campaign of cases or sweep points as JSON Lines, run on every core, and
//! split over machines with `--shard I/N` (a Slurm job array, Kubernetes indexed Jobs, GNU
//! parallel); `slidelab batch-merge` puts the shards' outputs back together.
//!
//! Each non-blank input line is one job, numbered from 0 in the order of the file (blank lines
//! are skipped and not numbered), and is either
//! - a case, as `slidelab preset` prints it (on one line): its output is the summary that
//!   `slidelab run` prints, `{"index": K, "summary": {…}}`; or
//! - a sweep point `{"coordinates": [..], "label": "..", "case": {…}}` (what `slidelab sweep
//!   --plan` prints): its output is the sweep's row, `{"index": K, "point": {…}}`.
//!
//! A line that is not a valid job gives `{"index": K, "error": {"kind": "invalid", "message",
//! "fields"}}` and a run that fails `{"index": K, "error": {"kind": "run_failed", "message"}}`;
//! the other lines run all the same. Every output line also carries `"jobs"`, the file's number
//! of jobs, so that a merge sees a missing shard even when it held only the last jobs. Output
//! lines are in index order, so that the unsharded
//! output and the merge of the shards' outputs are the same bytes.
//!
//! Shard I of N (1 ≤ I ≤ N) takes the jobs whose index is I − 1 modulo N: round robin, so that
//! a campaign sorted by size still splits evenly.

use crate::{read_text, status, Failure};
use serde::Serialize;
use serde_json::Value;
use slidelab::case::{self, Case, FieldError};
use slidelab::dynamics::{RunDigest, Simulation};
use slidelab::study::sweep::{StudyCase, StudyPoint};
use slidelab::study::{parallel, summarise};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `--shard I/N`: this process's share of a campaign.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shard {
    /// 1-based, as Slurm's `--array=1-N` and `jest --shard` count.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    fn takes(self, job: usize) -> bool {
        job % self.count == self.index - 1
    }
}

/// clap's parser of `I/N`.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("expected I/N (shard I of N, e.g. 2/8), got '{text}'"))?;
    let number = |s: &str, what: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("{what} must be a whole number, got '{s}'"))
    };
    let index = number(i, "I")?;
    let count = number(n, "N")?;
    if count == 0 {
        return Err("N must be at least 1".into());
    }
    if index == 0 || index > count {
        return Err(format!("I must be from 1 to N = {count}, got {index}"));
    }
    Ok(Shard { index, count })
}

/// One input line, decoded.
enum Job {
    Case(Box<Case>),
    Point(Box<StudyCase>),
}

/// What one line gives: exactly one of `summary`, `point` and `error`.
#[derive(Serialize)]
struct Output {
    index: usize,
    /// The number of jobs in the whole file (every shard's): the merge checks that none is missing
    /// at the end, where a gap in the indices cannot show.
    jobs: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    summary: Option<slidelab::study::Summary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    point: Option<StudyPoint>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<JobError>,
}

#[derive(Serialize)]
struct JobError {
    /// "invalid" (the line is not a valid case or point; `fields` says where) or "run_failed".
    kind: &'static str,
    message: String,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    fields: Vec<FieldError>,
}

/// Decode one line: a sweep point if it has a `"case"` object, else a case.
fn decode(line: &str) -> Result<Job, Vec<FieldError>> {
    // A syntax error has no field: the message says where in the line.
    let value: Value =
        serde_json::from_str(line).map_err(|e| vec![FieldError::new("", e.to_string())])?;
    let Value::Object(mut obj) = value else {
        return Err(vec![FieldError::new(
            "",
            "must be a JSON object: a case, or a sweep point {coordinates, label, case}",
        )]);
    };
    let Some(case_value) = obj.remove("case") else {
        return case::from_value(Value::Object(obj)).map(|c| Job::Case(Box::new(c)));
    };
    // A point as `slidelab sweep --plan` prints it; the page's plan also carries the indices of
    // its distinct runs, which mean nothing here and are ignored.
    obj.remove("run");
    obj.remove("twin_run");
    let coordinates = match obj.remove("coordinates") {
        None => Vec::new(),
        Some(v) => serde_json::from_value::<Vec<f64>>(v).map_err(|e| {
            vec![FieldError::new(
                "coordinates",
                format!("must be an array of numbers: {e}"),
            )]
        })?,
    };
    let label = match obj.remove("label") {
        None => String::new(),
        Some(Value::String(s)) => s,
        Some(_) => return Err(vec![FieldError::new("label", "must be a string")]),
    };
    if let Some(key) = obj.keys().next() {
        return Err(vec![FieldError::new(
            key.as_str(),
            "unknown field of a sweep point (expected coordinates, label, case)",
        )]);
    }
    let case = case::from_value(case_value).map_err(|errors| {
        errors
            .into_iter()
            .map(|mut e| {
                e.field = if e.field.is_empty() || e.field == "?" {
                    "case".into()
                } else {
                    format!("case.{}", e.field)
                };
                e
            })
            .collect::<Vec<_>>()
    })?;
    Ok(Job::Point(Box::new(StudyCase {
        coordinates,
        label,
        case,
    })))
}

fn invalid(index: usize, fields: Vec<FieldError>) -> Output {
    let message = fields
        .iter()
        .map(|e| {
            if e.field.is_empty() || e.field == "?" {
                e.message.clone()
            } else {
                format!("{}: {}", e.field, e.message)
            }
        })
        .collect::<Vec<_>>()
        .join("; ");
    Output {
        index,
        jobs: 0,
        summary: None,
        point: None,
        error: Some(JobError {
            kind: "invalid",
            message,
            fields,
        }),
    }
}

/// Run this shard's jobs of the text; every line of the shard gives one output, in index order.
fn run_jobs(text: &str, shard: Shard) -> Vec<Output> {
    // Decode and validate first, so that the runs below are only of cases that will run.
    let mut decoded: Vec<(usize, Result<Job, Vec<FieldError>>)> = Vec::new();
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let jobs = lines.len();
    for (index, line) in lines
        .into_iter()
        .enumerate()
        .filter(|(k, _)| shard.takes(*k))
    {
        let job = decode(line).and_then(|job| {
            let c = match &job {
                Job::Case(c) => c.as_ref(),
                Job::Point(p) => &p.case,
            };
            let errors = slidelab::validate(c);
            if errors.is_empty() {
                Ok(job)
            } else {
                Err(errors)
            }
        });
        decoded.push((index, job));
    }
    // Every run of the shard (each job's case and its twin) over the cores, digests only (the
    // same digest as a full run's, without its series).
    let mut runs: Vec<Case> = Vec::new();
    for (_, job) in &decoded {
        if let Ok(job) = job {
            let c = match job {
                Job::Case(c) => c.as_ref(),
                Job::Point(p) => &p.case,
            };
            runs.push(c.clone());
            runs.push(c.without_oscillators());
        }
    }
    let digests = parallel::map(&runs, |c| {
        Simulation::new(c).digest_only().run().map(|o| o.digest)
    });
    let mut digests = digests.into_iter();
    decoded
        .into_iter()
        .map(|(index, job)| {
            let job = match job {
                Ok(job) => job,
                Err(fields) => return invalid(index, fields),
            };
            let with = digests.next().expect("one digest per run");
            let without = digests.next().expect("one twin per run");
            let (with, without): (RunDigest, RunDigest) = match (with, without) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(e), _) | (_, Err(e)) => {
                    return Output {
                        index,
                        jobs: 0,
                        summary: None,
                        point: None,
                        error: Some(JobError {
                            kind: "run_failed",
                            message: e.to_string(),
                            fields: Vec::new(),
                        }),
                    }
                }
            };
            match job {
                Job::Case(c) => Output {
                    index,
                    jobs: 0,
                    summary: Some(summarise(&c, &with, &without)),
                    point: None,
                    error: None,
                },
                Job::Point(p) => {
                    let summary = summarise(&p.case, &with, &without);
                    Output {
                        index,
                        jobs: 0,
                        summary: None,
                        point: Some(StudyPoint::new(&p, &summary, &with)),
                        error: None,
                    }
                }
            }
        })
        .map(|o| Output { jobs, ..o })
        .collect()
}

/// Write lines to `--out FILE` or stdout.
fn write_lines(out: Option<&Path>, lines: &[String]) -> Result<(), Failure> {
    let mut text = String::new();
    for l in lines {
        text.push_str(l);
        text.push('\n');
    }
    match out {
        Some(path) => std::fs::write(path, text).map_err(|e| Failure::CannotWrite(path.into(), e)),
        None => {
            let mut stdout = std::io::stdout().lock();
            let _ = stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush());
            Ok(())
        }
    }
}

/// Run a batch; every line's output is written even when some fail, and then the failure
/// carries the exit status of the worst line.
pub fn run(input: &Path, shard: Shard, out: Option<&Path>) -> Result<(), Failure> {
    let (name, text) = read_text(input)?;
    let outputs = run_jobs(&text, shard);
    let mut worst = 0;
    let mut lines = Vec::with_capacity(outputs.len());
    for o in &outputs {
        if let Some(e) = &o.error {
            // The line's number in the file (1-based, blank lines counted) would differ from
            // the job's index only by the blank lines; the index is what the output carries.
            eprintln!("{name}: job {}: {}", o.index, e.message);
            worst = worst.max(match e.kind {
                "invalid" => status::INVALID_INPUT,
                _ => status::RUN_FAILED,
            });
        }
        lines.push(serde_json::to_string(o).expect("outputs serialise"));
    }
    write_lines(out, &lines)?;
    // Invalid input (2) outranks a failed run (1): either way, every good line has its output.
    match worst {
        0 => Ok(()),
        w => Err(Failure::SomeJobsFailed(w)),
    }
}

/// `slidelab batch-merge`: the shards' outputs as one file in index order, the same bytes as
/// an unsharded run's output. Refuses a job index seen twice (the same shard given twice) or a
/// gap (a shard missing), naming the files.
pub fn merge(inputs: &[PathBuf], out: Option<&Path>) -> Result<(), Failure> {
    let mut lines: Vec<(usize, String, String)> = Vec::new();
    // The campaign's number of jobs, which every line carries.
    let mut total: Option<u64> = None;
    for path in inputs {
        let (name, text) = read_text(path)?;
        for (k, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let value = serde_json::from_str::<Value>(line).ok();
            let field = |key: &str| value.as_ref().and_then(|v| v.get(key)?.as_u64());
            let (Some(index), Some(jobs)) = (field("index"), field("jobs")) else {
                let problem = FieldError::new(
                    format!("line {}", k + 1),
                    "not an output line of slidelab batch (a JSON object with \"index\" and \"jobs\")",
                );
                return Err(Failure::Invalid(name, vec![problem]));
            };
            if *total.get_or_insert(jobs) != jobs {
                let problem = FieldError::new(
                    format!("line {}", k + 1),
                    format!(
                        "from a batch of {jobs} jobs, the others' of {}: not one campaign",
                        total.unwrap_or(0)
                    ),
                );
                return Err(Failure::Invalid(name, vec![problem]));
            }
            lines.push((index as usize, name.clone(), line.to_string()));
        }
    }
    lines.sort_by_key(|(index, _, _)| *index);
    // Sorted, the indices must run 0, 1, 2, … with neither a repeat nor a gap.
    let mut expected = 0;
    for (index, name, _) in &lines {
        let problem = if *index < expected {
            format!("job {index} appears twice (the same shard given twice?)")
        } else if *index == expected + 1 {
            format!("job {expected} is missing (a shard's output not given?)")
        } else if *index > expected {
            let last = index - 1;
            format!("jobs {expected} to {last} are missing (a shard's output not given?)")
        } else {
            expected += 1;
            continue;
        };
        return Err(Failure::Invalid(
            name.clone(),
            vec![FieldError::new("index", problem)],
        ));
    }
    let total = total.unwrap_or(0) as usize;
    if expected < total {
        let problem = if expected + 1 == total {
            format!("job {expected}, the last of {total}, is missing (a shard's output not given?)")
        } else {
            format!("jobs {expected} to {}, the last of {total}, are missing (a shard's output not given?)", total - 1)
        };
        let name = inputs
            .last()
            .map_or(String::new(), |p| p.display().to_string());
        return Err(Failure::Invalid(
            name,
            vec![FieldError::new("index", problem)],
        ));
    }
    let text: Vec<String> = lines.into_iter().map(|(_, _, l)| l).collect();
    write_lines(out, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_round_robin_and_cover_every_job_once() {
        let shards: Vec<Shard> = (1..=3)
            .map(|i| parse_shard(&format!("{i}/3")).unwrap())
            .collect();
        for job in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.takes(job)).count(), 1, "{job}");
        }
        assert!(Shard::WHOLE.takes(7));
    }

    #[test]
    fn bad_shards_are_refused_with_a_reason() {
        for (text, reason) in [
            ("3", "expected I/N"),
            ("0/4", "from 1 to N"),
            ("5/4", "from 1 to N"),
            ("1/0", "at least 1"),
            ("a/4", "whole number"),
        ] {
            let e = parse_shard(text).unwrap_err();
            assert!(e.contains(reason), "{text}: {e}");
        }
    }
}
