//! Hook loads the rig measured: a CSV (comma, semicolon or tab) or a paste of bit MD, hook load
//! and operation, with optional time, block weight and weight on bit.
//!
//! A header row may name the columns in any order and give their units in brackets or
//! parentheses (`Bit depth (ft)`, `Hook load [klbf]`, `Block (kN)`). Without a header the
//! columns are bit MD, hook load, operation in the chosen unit system (SI: m and kN; oilfield:
//! ft and klbf). Every bad line gets its own message naming the line, the column and the reason;
//! the good lines are kept.

use super::trip::TripOperation;
use crate::case::{csv_separator as separator, quoted_cell as truncate};
use serde::{Deserialize, Serialize};

pub const MAX_MEASURED_BYTES: usize = 2 * 1024 * 1024;
pub const MAX_MEASURED_POINTS: usize = 20_000;
/// Most problems listed before reading stops.
const MAX_PROBLEMS: usize = 100;

const FOOT_M: f64 = 0.3048;
const POUND_FORCE_N: f64 = 4.448_221_615_260_5;

/// One hook load read at the rig.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeasuredPoint {
    pub bit_md_m: f64,
    /// As the weight indicator reads it, N (block included unless the file's block column says
    /// how much of it is block).
    pub hook_load_n: f64,
    pub operation: TripOperation,
    /// The time as written in the file, for the table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<String>,
    /// The block weight included in this reading, N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_weight_n: Option<f64>,
    /// The weight on bit of a sliding reading, N (else the case's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wob_n: Option<f64>,
    /// The line of the file it came from.
    #[serde(default)]
    pub line: usize,
}

/// A line that could not be read, and why.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct LineProblem {
    pub line: usize,
    pub message: String,
}

/// Which unit system a file without units in its header is in.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum UnitSystem {
    /// m and kN.
    #[default]
    Si,
    /// ft and klbf.
    Oilfield,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct MeasuredFile {
    pub points: Vec<MeasuredPoint>,
    pub problems: Vec<LineProblem>,
    /// The units each column was read in, in words ("bit MD in ft, hook load in klbf").
    pub units: String,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Column {
    Md,
    HookLoad,
    Operation,
    Time,
    Block,
    Wob,
}

const COLUMN_WORDS: [(Column, &str); 6] = [
    (Column::Md, "bit MD"),
    (Column::HookLoad, "hook load"),
    (Column::Operation, "operation"),
    (Column::Time, "time"),
    (Column::Block, "block weight"),
    (Column::Wob, "WOB"),
];

fn words(c: Column) -> &'static str {
    COLUMN_WORDS
        .iter()
        .find(|(k, _)| *k == c)
        .map_or("", |(_, w)| w)
}

/// The column a header cell names, and the unit in its brackets or after an underscore.
fn column_of(cell: &str) -> Option<(Column, Option<String>)> {
    let n = cell.trim().to_ascii_lowercase();
    let (base, unit) = match n.find(['(', '[']) {
        Some(i) => (
            n[..i].trim().to_string(),
            Some(n[i + 1..].trim_end_matches([')', ']']).trim().to_string()),
        ),
        None => (n.clone(), None),
    };
    // `bit_md_m`, `hook_load_kn`: the unit after the last underscore.
    let (base, unit) = match (unit, base.rsplit_once('_')) {
        (None, Some((b, u))) if unit_scale(u).is_some() => (b.to_string(), Some(u.to_string())),
        (u, _) => (base, u),
    };
    let base = base.replace(['_', '-'], " ");
    let has = |w: &str| base.contains(w);
    let column = if has("block") {
        Column::Block
    } else if has("wob") || has("weight on bit") {
        Column::Wob
    } else if has("hook") || has("load") || has("hkld") || base == "weight" {
        Column::HookLoad
    } else if has("op") || has("activity") || has("mode") {
        Column::Operation
    } else if has("time") || has("date") {
        Column::Time
    } else if has("md") || has("depth") || has("bit") {
        Column::Md
    } else {
        return None;
    };
    Some((column, unit))
}

/// Metres per unit of length.
fn length_scale(unit: &str) -> Option<f64> {
    Some(match unit.trim() {
        "m" | "metre" | "meter" | "metres" | "meters" => 1.0,
        "ft" | "feet" | "foot" => FOOT_M,
        _ => return None,
    })
}

/// Newtons per unit of force (a tonne-force is the weight of 1000 kg).
fn force_scale(unit: &str) -> Option<f64> {
    Some(match unit.trim() {
        "n" => 1.0,
        "kn" => 1e3,
        "dan" => 10.0,
        "kdan" => 1e4,
        "t" | "tonne" | "tonnes" | "tf" => 1e3 * crate::string::GRAVITY_M_S2,
        "lbf" | "lb" | "lbs" => POUND_FORCE_N,
        "klbf" | "klb" | "kip" | "kips" | "1000 lbf" | "klbs" => 1e3 * POUND_FORCE_N,
        _ => return None,
    })
}

/// A unit as the message writes it (`kn` → `kN`).
fn canonical_unit(unit: &str) -> String {
    match unit.trim() {
        "n" => "N".into(),
        "kn" => "kN".into(),
        "dan" => "daN".into(),
        "kdan" => "kdaN".into(),
        "metre" | "meter" | "metres" | "meters" => "m".into(),
        "feet" | "foot" => "ft".into(),
        other => other.into(),
    }
}

fn unit_scale(unit: &str) -> Option<f64> {
    length_scale(unit).or_else(|| force_scale(unit))
}

/// The operation a cell names.
pub fn operation_of(cell: &str) -> Option<TripOperation> {
    let n: String = cell
        .trim()
        .to_ascii_lowercase()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect();
    Some(match n.as_str() {
        "pickup" | "pu" | "puw" | "pooh" | "tripout" | "up" => TripOperation::PickUp,
        "slackoff" | "so" | "sow" | "rih" | "tripin" | "down" => TripOperation::SlackOff,
        "rotating" | "rot" | "rob" | "rotate" | "rotatingoffbottom" | "freerotating" | "fr"
        | "rotw" => TripOperation::Rotating,
        "sliding" | "slide" | "slid" | "onbottom" | "drilling" => TripOperation::Sliding,
        _ => return None,
    })
}

/// Read a file of measured hook loads: the good lines as points, every bad one as a problem.
pub fn parse_measured_csv(text: &str, units: UnitSystem) -> MeasuredFile {
    let mut problems = Vec::new();
    let mut points = Vec::new();
    let (default_md, default_force, default_words) = match units {
        UnitSystem::Si => (1.0, 1e3, ("m", "kN")),
        UnitSystem::Oilfield => (FOOT_M, 1e3 * POUND_FORCE_N, ("ft", "klbf")),
    };
    let mut layout: Vec<(Column, f64)> = vec![
        (Column::Md, default_md),
        (Column::HookLoad, default_force),
        (Column::Operation, 1.0),
    ];
    let mut unit_words = format!(
        "bit MD in {}, hook load in {} (no header)",
        default_words.0, default_words.1
    );
    if text.len() > MAX_MEASURED_BYTES {
        problems.push(LineProblem {
            line: 0,
            message: format!(
                "the file is {} bytes, more than the {MAX_MEASURED_BYTES} a file of measurements may have",
                text.len()
            ),
        });
        return MeasuredFile {
            points,
            problems,
            units: unit_words,
        };
    }
    let mut seen_first = false;
    let mut sep = ',';
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = raw.trim().trim_start_matches('\u{feff}');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if problems.len() >= MAX_PROBLEMS {
            problems.push(LineProblem {
                line: line_no,
                message: format!("more than {MAX_PROBLEMS} problems; stopped reading here"),
            });
            break;
        }
        if !seen_first {
            seen_first = true;
            sep = separator(line);
            let cells: Vec<&str> = line.split(sep).collect();
            let first_is_number = cells
                .first()
                .is_some_and(|c| c.trim().parse::<f64>().is_ok());
            if !first_is_number {
                match read_header(&cells, default_md, default_force) {
                    Ok((l, w)) => {
                        layout = l;
                        unit_words = w;
                    }
                    Err(message) => {
                        problems.push(LineProblem {
                            line: line_no,
                            message,
                        });
                        return MeasuredFile {
                            points,
                            problems,
                            units: unit_words,
                        };
                    }
                }
                continue;
            }
        }
        if points.len() >= MAX_MEASURED_POINTS {
            problems.push(LineProblem {
                line: line_no,
                message: format!("more than {MAX_MEASURED_POINTS} points; the rest is not read"),
            });
            break;
        }
        let cells: Vec<&str> = line.split(sep).collect();
        match read_line(&cells, &layout, line_no) {
            Ok(p) => points.push(p),
            Err(messages) => problems.extend(messages.into_iter().map(|message| LineProblem {
                line: line_no,
                message,
            })),
        }
    }
    if points.is_empty() && problems.is_empty() {
        problems.push(LineProblem {
            line: 0,
            message: "no measurements: expected lines of bit MD, hook load, operation".into(),
        });
    }
    MeasuredFile {
        points,
        problems,
        units: unit_words,
    }
}

type Layout = Vec<(Column, f64)>;

fn read_header(
    cells: &[&str],
    default_md: f64,
    default_force: f64,
) -> Result<(Layout, String), String> {
    let mut layout = Vec::new();
    let mut unit_words = Vec::new();
    for (k, cell) in cells.iter().enumerate() {
        let Some((column, unit)) = column_of(cell) else {
            return Err(format!(
                "header, column {}: \"{}\" is not a column this file can have (bit MD, hook load, operation, time, block weight, WOB)",
                k + 1,
                truncate(cell.trim())
            ));
        };
        if layout.iter().any(|(c, _)| *c == column) {
            return Err(format!(
                "header, column {}: a second {} column",
                k + 1,
                words(column)
            ));
        }
        let is_length = column == Column::Md;
        let is_force = matches!(column, Column::HookLoad | Column::Block | Column::Wob);
        let scale = match (&unit, is_length || is_force) {
            (Some(u), true) => match if is_length {
                length_scale(u)
            } else {
                force_scale(u)
            } {
                Some(s) => s,
                None => {
                    return Err(format!(
                        "header, column {} ({}): \"{u}\" is not a unit of {}",
                        k + 1,
                        words(column),
                        if is_length {
                            "length (m, ft)"
                        } else {
                            "force (N, kN, daN, kdaN, t, lbf, klbf)"
                        }
                    ))
                }
            },
            (None, true) => {
                if is_length {
                    default_md
                } else {
                    default_force
                }
            }
            (_, false) => 1.0,
        };
        if is_length || is_force {
            let shown = unit.as_deref().map(canonical_unit).unwrap_or_else(|| {
                if is_length {
                    if default_md == 1.0 {
                        "m".into()
                    } else {
                        "ft".into()
                    }
                } else if default_force == 1e3 {
                    "kN".into()
                } else {
                    "klbf".into()
                }
            });
            unit_words.push(format!("{} in {shown}", words(column)));
        }
        layout.push((column, scale));
    }
    for needed in [Column::Md, Column::HookLoad, Column::Operation] {
        if !layout.iter().any(|(c, _)| *c == needed) {
            return Err(format!(
                "header: no {} column (the file needs bit MD, hook load and operation)",
                words(needed)
            ));
        }
    }
    Ok((layout, unit_words.join(", ")))
}

fn read_line(cells: &[&str], layout: &Layout, line: usize) -> Result<MeasuredPoint, Vec<String>> {
    let mut errors = Vec::new();
    let mut p = MeasuredPoint {
        bit_md_m: f64::NAN,
        hook_load_n: f64::NAN,
        operation: TripOperation::Rotating,
        time: None,
        block_weight_n: None,
        wob_n: None,
        line,
    };
    for (k, &(column, scale)) in layout.iter().enumerate() {
        let cell = cells.get(k).map_or("", |c| c.trim());
        let name = words(column);
        let optional = matches!(column, Column::Time | Column::Block | Column::Wob);
        if cell.is_empty() {
            if !optional {
                errors.push(format!("column {} ({name}): missing", k + 1));
            }
            continue;
        }
        match column {
            Column::Operation => match operation_of(cell) {
                Some(op) => p.operation = op,
                None => errors.push(format!(
                    "column {} (operation): \"{}\" is not an operation (pick-up, slack-off, rotating, sliding)",
                    k + 1,
                    truncate(cell)
                )),
            },
            Column::Time => p.time = Some(truncate(cell)),
            _ => match cell.parse::<f64>() {
                Ok(x) if x.is_finite() => {
                    let si = x * scale;
                    let bad = match column {
                        Column::Md if si <= 0.0 => Some("a bit depth must be positive"),
                        Column::HookLoad | Column::Block if si < 0.0 => {
                            Some("a weight indicator reads zero or more")
                        }
                        _ => None,
                    };
                    if let Some(why) = bad {
                        errors.push(format!("column {} ({name}): {x}: {why}", k + 1));
                    }
                    match column {
                        Column::Md => p.bit_md_m = si,
                        Column::HookLoad => p.hook_load_n = si,
                        Column::Block => p.block_weight_n = Some(si),
                        Column::Wob => p.wob_n = Some(si),
                        _ => {}
                    }
                }
                _ => errors.push(format!(
                    "column {} ({name}): \"{}\" is not a number",
                    k + 1,
                    truncate(cell)
                )),
            },
        }
    }
    if errors.is_empty() {
        Ok(p)
    } else {
        Err(errors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_in_si_and_headers_with_units() {
        let f = parse_measured_csv("1000,150,pu\n1000,120,so\n", UnitSystem::Si);
        assert!(f.problems.is_empty(), "{:?}", f.problems);
        assert_eq!(f.points.len(), 2);
        assert_eq!(f.points[0].hook_load_n, 150e3);
        assert_eq!(f.points[1].operation, TripOperation::SlackOff);
        let f = parse_measured_csv(
            "Time;Operation;Bit depth (ft);Hook load [klbf];Block (klbf)\n08:00;Pick up;10000;250.5;40\n",
            UnitSystem::Si,
        );
        assert!(f.problems.is_empty(), "{:?}", f.problems);
        let p = &f.points[0];
        assert!((p.bit_md_m - 3048.0).abs() < 1e-9);
        assert!((p.hook_load_n - 250.5e3 * POUND_FORCE_N).abs() < 1e-6);
        assert_eq!(p.block_weight_n, Some(40e3 * POUND_FORCE_N));
        assert_eq!(p.time.as_deref(), Some("08:00"));
        assert!(f.units.contains("bit MD in ft"), "{}", f.units);
        let f = parse_measured_csv(
            "bit_md_m,hook_load_kn,operation\n2000,99,ROT\n",
            UnitSystem::Oilfield,
        );
        assert_eq!(f.points[0].bit_md_m, 2000.0);
        assert_eq!(f.points[0].hook_load_n, 99e3);
    }

    #[test]
    fn every_bad_line_has_its_message_and_the_good_ones_stay() {
        let text = "md,hook load,operation\n1000,150,pu\n1100,abc,so\n1200,140\n1300,130,jump\n-5,120,so\n1400,110,so\n";
        let f = parse_measured_csv(text, UnitSystem::Si);
        assert_eq!(f.points.len(), 2);
        assert_eq!(f.points[1].line, 7);
        let lines: Vec<usize> = f.problems.iter().map(|p| p.line).collect();
        assert_eq!(lines, vec![3, 4, 5, 6]);
        assert!(f.problems[0]
            .message
            .contains("column 2 (hook load): \"abc\" is not a number"));
        assert!(f.problems[1]
            .message
            .contains("column 3 (operation): missing"));
        assert!(f.problems[2]
            .message
            .contains("\"jump\" is not an operation"));
        assert!(f.problems[3].message.contains("must be positive"));
    }

    #[test]
    fn a_header_without_a_needed_column_or_with_a_wrong_unit_is_named() {
        let f = parse_measured_csv("md,operation\n1,pu\n", UnitSystem::Si);
        assert!(f.problems[0].message.contains("no hook load column"));
        let f = parse_measured_csv("md (kN),hook load,op\n1,2,pu\n", UnitSystem::Si);
        assert!(
            f.problems[0].message.contains("not a unit of length"),
            "{:?}",
            f.problems
        );
        let f = parse_measured_csv("", UnitSystem::Si);
        assert!(f.problems[0].message.contains("no measurements"));
    }
}
