//! The commands on rig data: the broomstick chart, friction calibration from measured hook
//! loads, and the sliding limit's odds from a friction range.

use super::{finish, read_input, read_text, Failure, LimitFlags, OutDir};
use clap::{Args, ValueEnum};
use slidelab::case::{self, FieldError};
use slidelab::export;
use slidelab::study::broomstick::{self, BroomstickSettings};
use slidelab::study::calibrate::{self, CalibrationSettings, Fitted};
use slidelab::study::measured::{self, MeasuredFile, UnitSystem};
use slidelab::study::odds::{self, OddsSettings, Quantiles};
use slidelab::study::StudyError;
use std::path::{Path, PathBuf};

/// The unit system of a measured file whose header gives no units.
#[derive(Clone, Copy, ValueEnum)]
pub enum Units {
    /// m and kN
    Si,
    /// ft and klbf
    Oilfield,
}

#[derive(Args)]
pub struct MeasuredInput {
    /// Units of a measured file whose header names none
    #[arg(long, value_enum, default_value_t = Units::Si)]
    units: Units,
    /// Block weight in every reading that does not give its own (N)
    #[arg(long, value_name = "N", default_value_t = 0.0)]
    block_weight_n: f64,
}

/// Read a measured file: each bad line on stderr, the good ones kept; none good is an error.
fn read_measured(path: &Path, units: Units) -> Result<MeasuredFile, Failure> {
    let (name, text) = read_text(path)?;
    let system = match units {
        Units::Si => UnitSystem::Si,
        Units::Oilfield => UnitSystem::Oilfield,
    };
    let file = measured::parse_measured_csv(&text, system);
    if file.points.is_empty() {
        let errors = file
            .problems
            .iter()
            .map(|p| FieldError::new(format!("line {}", p.line), p.message.clone()))
            .collect();
        return Err(Failure::Invalid(name, errors));
    }
    for p in &file.problems {
        eprintln!("{name}: line {}: {} (line skipped)", p.line, p.message);
    }
    eprintln!("{name}: {} points read ({})", file.points.len(), file.units);
    Ok(file)
}

/// `slidelab broomstick`.
pub fn broomstick_command(
    input: &Path,
    settings: Option<PathBuf>,
    measured: Option<PathBuf>,
    m: &MeasuredInput,
    out: &OutDir,
) -> Result<(), Failure> {
    let (name, c) = read_input(input, case::from_json)?;
    let mut s = match &settings {
        Some(path) => {
            read_input(path, |t| {
                serde_json::from_str::<BroomstickSettings>(t)
                    .map_err(|e| vec![FieldError::new("", e.to_string())])
            })?
            .1
        }
        None => BroomstickSettings::default(),
    };
    if m.block_weight_n != 0.0 {
        s.block_weight_n = m.block_weight_n;
    }
    let points = match &measured {
        Some(path) => read_measured(path, m.units)?.points,
        None => Vec::new(),
    };
    super::prepare_out(out)?;
    let result = broomstick::broomstick(&c, &s).map(|b| WithPoints {
        broomstick: b,
        measured: points,
    });
    finish(
        &name,
        out,
        result,
        |r| r,
        |dir, r| {
            std::fs::write(
                dir.join("broomstick.csv"),
                export::broomstick_csv(&r.broomstick),
            )
        },
    )
}

#[derive(serde::Serialize)]
struct WithPoints {
    broomstick: broomstick::Broomstick,
    measured: Vec<measured::MeasuredPoint>,
}

/// Which fit `--case-out` puts into the case.
#[derive(Clone, Copy, ValueEnum)]
pub enum Which {
    /// The joint fit of every operation with friction
    Joint,
    PickUp,
    SlackOff,
    Sliding,
}

/// `slidelab calibrate`.
pub fn calibrate_command(
    input: &Path,
    measured_path: &Path,
    m: &MeasuredInput,
    case_out: Option<PathBuf>,
    which: Which,
    out: &OutDir,
) -> Result<(), Failure> {
    let (name, c) = read_input(input, case::from_json)?;
    let file = read_measured(measured_path, m.units)?;
    super::prepare_out(out)?;
    let settings = CalibrationSettings {
        block_weight_n: m.block_weight_n,
    };
    let result = calibrate::calibrate(&c, &file.points, &settings).map_err(StudyError::Invalid);
    if let (Ok(cal), Some(path)) = (&result, &case_out) {
        let op = match which {
            Which::Joint => None,
            Which::PickUp => Some(slidelab::study::trip::TripOperation::PickUp),
            Which::SlackOff => Some(slidelab::study::trip::TripOperation::SlackOff),
            Which::Sliding => Some(slidelab::study::trip::TripOperation::Sliding),
        };
        let fit = match op {
            None => cal.joint.as_ref().or(cal.per_operation.first()),
            Some(op) => cal.per_operation.iter().find(|f| f.operations == [op]),
        };
        let Some(fit) = fit else {
            return Err(Failure::Invalid(
                measured_path.display().to_string(),
                vec![FieldError::new(
                    "--fit",
                    "no fit of that operation (too few points)",
                )],
            ));
        };
        let fitted = calibrate::apply(&c, fit.factors, fit.fitted);
        let text = serde_json::to_string_pretty(&fitted).expect("a case serialises") + "\n";
        std::fs::write(path, text).map_err(|e| Failure::CannotWrite(path.clone(), e))?;
        let which = match fit.fitted {
            Fitted::Both => "cased and open hole",
            Fitted::Cased => "cased hole",
            Fitted::Open => "open hole",
            Fitted::Common => "all hole",
        };
        eprintln!(
            "{}: the case with the fitted {which} factors",
            path.display()
        );
    }
    finish(
        &name,
        out,
        result,
        |r| r,
        |dir, r| std::fs::write(dir.join("calibration.csv"), export::calibration_csv(r)),
    )
}

/// Read "P10,P50,P90".
pub fn quantiles_parser(text: &str) -> Result<Quantiles, String> {
    let v: Result<Vec<f64>, _> = text.split(',').map(|x| x.trim().parse::<f64>()).collect();
    match v.as_deref() {
        Ok([p10, p50, p90]) => Ok(Quantiles {
            p10: *p10,
            p50: *p50,
            p90: *p90,
        }),
        _ => Err(format!(
            "expected three numbers P10,P50,P90, got \"{text}\""
        )),
    }
}

/// `slidelab odds`.
pub fn odds_command(
    input: &Path,
    open_hole: Option<Quantiles>,
    cased_hole: Option<Quantiles>,
    samples: usize,
    flags: &LimitFlags,
    out: &OutDir,
) -> Result<(), Failure> {
    let (name, c) = read_input(input, case::from_json)?;
    let settings = OddsSettings {
        open_hole,
        cased_hole,
        limit: super::limit_settings(flags)?,
        samples,
        ..OddsSettings::default()
    };
    super::prepare_out(out)?;
    let result = odds::odds(&c, &settings);
    finish(
        &name,
        out,
        result,
        |r| r,
        |dir, r| std::fs::write(dir.join("odds.csv"), export::odds_csv(r)),
    )
}
