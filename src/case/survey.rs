//! Survey files: CSV (comma, semicolon or tab) of MD, inclination and azimuth.
//!
//! A header row is optional; when present it may name the columns in any order (`md`,
//! `measured depth`, `inc`, `inclination`, `azi`, `azimuth`) and give the depth unit in
//! brackets or parentheses (`MD (ft)`, `MD [m]`). Without a header the columns are MD,
//! inclination, azimuth in metres and degrees. Blank lines and lines starting with `#` are
//! skipped. Every bad cell is reported with its row and column.

use super::{FieldError, SurveyStation};

pub const MAX_SURVEY_BYTES: usize = 2 * 1024 * 1024;
pub const MAX_SURVEY_ROWS: usize = 20_000;
const FIELD: &str = "well.trajectory.stations";
const FOOT_M: f64 = 0.3048;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Column {
    Md,
    Inclination,
    Azimuth,
}

fn column_of(name: &str) -> Option<Column> {
    let n = name.trim().to_ascii_lowercase();
    let base = n.split(['(', '[']).next().unwrap_or("").trim();
    match base {
        "md" | "measured depth" | "depth" | "md_m" | "md_ft" => Some(Column::Md),
        "inc" | "incl" | "inclination" | "inclination_deg" => Some(Column::Inclination),
        "azi" | "az" | "azimuth" | "azimuth_deg" => Some(Column::Azimuth),
        _ => None,
    }
}

/// The separator of a CSV line: tab, else semicolon, else comma.
pub(crate) fn separator(line: &str) -> char {
    if line.contains('\t') {
        '\t'
    } else if line.contains(';') {
        ';'
    } else {
        ','
    }
}

/// Parse a survey; every problem is reported, each naming the row and the column.
pub fn parse_survey_csv(text: &str) -> Result<Vec<SurveyStation>, Vec<FieldError>> {
    if text.len() > MAX_SURVEY_BYTES {
        return Err(vec![FieldError::new(
            FIELD,
            format!(
                "the survey file is {} bytes, more than the {} a survey may have",
                text.len(),
                MAX_SURVEY_BYTES
            ),
        )]);
    }
    let mut errors = Vec::new();
    let mut stations = Vec::new();
    // Where MD, inclination and azimuth are in each row (the header may reorder them).
    let mut positions = [0usize, 1, 2];
    let mut md_scale = 1.0;
    let mut seen_first = false;
    let mut sep = ',';
    for (k, raw) in text.lines().enumerate() {
        let row = k + 1;
        let line = raw.trim().trim_start_matches('\u{feff}');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !seen_first {
            seen_first = true;
            sep = separator(line);
            let cells: Vec<&str> = line.split(sep).collect();
            let is_header = cells.iter().any(|c| c.trim().parse::<f64>().is_err());
            if is_header {
                let cols: Vec<Option<Column>> = cells.iter().map(|c| column_of(c)).collect();
                let find = |want: Column| cols.iter().position(|c| *c == Some(want));
                match (
                    find(Column::Md),
                    find(Column::Inclination),
                    find(Column::Azimuth),
                ) {
                    (Some(a), Some(b), Some(c)) => {
                        let md_header = cells[a].to_ascii_lowercase();
                        if md_header.contains("ft") || md_header.contains("feet") {
                            md_scale = FOOT_M;
                        }
                        positions = [a, b, c];
                    }
                    _ => {
                        errors.push(FieldError::new(
                            FIELD,
                            format!("row {row}: the header must name MD, inclination and azimuth columns, got \"{}\"", truncate(line)),
                        ));
                        return Err(errors);
                    }
                }
                continue;
            }
        }
        if stations.len() >= MAX_SURVEY_ROWS {
            errors.push(FieldError::new(
                FIELD,
                format!("more than {MAX_SURVEY_ROWS} stations"),
            ));
            break;
        }
        let cells: Vec<&str> = line.split(sep).collect();
        let pos = positions;
        let mut values = [0.0f64; 3];
        let mut ok = true;
        for (slot, (&p, name)) in
            values
                .iter_mut()
                .zip(pos.iter().zip(["MD", "inclination", "azimuth"]))
        {
            match cells.get(p).map(|c| c.trim()) {
                None | Some("") => {
                    errors.push(FieldError::new(
                        FIELD,
                        format!("row {row}, column {} ({name}): missing", p + 1),
                    ));
                    ok = false;
                }
                Some(cell) => match cell.parse::<f64>() {
                    Ok(x) if x.is_finite() => *slot = x,
                    _ => {
                        errors.push(FieldError::new(
                            FIELD,
                            format!(
                                "row {row}, column {} ({name}): \"{}\" is not a number",
                                p + 1,
                                truncate(cell)
                            ),
                        ));
                        ok = false;
                    }
                },
            }
        }
        if errors.len() > 50 {
            errors.push(FieldError::new(
                FIELD,
                "more than 50 problems; stopped reading",
            ));
            break;
        }
        if ok {
            stations.push(SurveyStation {
                md_m: values[0] * md_scale,
                inclination_deg: values[1],
                azimuth_deg: values[2],
            });
        }
    }
    if errors.is_empty() && stations.is_empty() {
        errors.push(FieldError::new(FIELD, "the survey file has no stations"));
    }
    if errors.is_empty() {
        Ok(stations)
    } else {
        Err(errors)
    }
}

/// A cell quoted in a message, cut to 40 characters.
pub(crate) fn truncate(s: &str) -> String {
    let mut t: String = s.chars().take(40).collect();
    if t.len() < s.len() {
        t.push('…');
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_columns_and_reordered_headers_in_feet() {
        let s = parse_survey_csv("0,0,0\n500,0,10\n1400,90,10\n").unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!(s[2].inclination_deg, 90.0);
        let s = parse_survey_csv("Azimuth;Inc;MD (ft)\n10;0;0\n12;45;1000\n").unwrap();
        assert_eq!(s[1].azimuth_deg, 12.0);
        assert_eq!(s[1].inclination_deg, 45.0);
        assert!((s[1].md_m - 304.8).abs() < 1e-9);
        let s = parse_survey_csv("# exported\nmd\tinc\tazi\n0\t0\t0\n\n100\t1.5\t3\n").unwrap();
        assert_eq!(s.len(), 2);
    }

    #[test]
    fn text_in_a_number_column_names_row_and_column() {
        let e = parse_survey_csv("md,inc,azi\n0,0,0\n100,abc,0\n200,2\n").unwrap_err();
        assert_eq!(e.len(), 2);
        assert!(
            e[0].message.contains("row 3, column 2 (inclination)"),
            "{}",
            e[0].message
        );
        assert!(e[0].message.contains("\"abc\" is not a number"));
        assert!(e[1].message.contains("row 4, column 3 (azimuth): missing"));
        let e = parse_survey_csv("depth,foo,bar\n1,2,3\n").unwrap_err();
        assert!(e[0].message.contains("header"));
        assert!(parse_survey_csv("").unwrap_err()[0]
            .message
            .contains("no stations"));
        assert!(parse_survey_csv("0,NaN,0").is_err());
    }
}
