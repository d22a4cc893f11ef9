//! The command line's files: the CSV layout of `slidelab::export`, written into a directory.

use slidelab::export;
use slidelab::study::PairOutput;
use std::path::Path;

pub fn write_csv_dir(dir: &Path, pair: &PairOutput) -> std::io::Result<()> {
    std::fs::write(
        dir.join("time_series.csv"),
        export::time_series_csv(&pair.with, &pair.without),
    )?;
    std::fs::write(
        dir.join("along_string.csv"),
        export::along_string_csv(&pair.with, &pair.without),
    )?;
    std::fs::write(
        dir.join("space_time.csv"),
        export::space_time_csv(&pair.with, &pair.without, export::SpaceTimeField::State),
    )?;
    std::fs::write(
        dir.join("space_time_velocity.csv"),
        export::space_time_csv(&pair.with, &pair.without, export::SpaceTimeField::Velocity),
    )?;
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&pair.summary).unwrap_or_default(),
    )
}

pub fn write_sweep(
    dir: &Path,
    result: &slidelab::study::sweep::StudyResult,
) -> std::io::Result<()> {
    std::fs::write(
        dir.join("sweep.csv"),
        export::sweep_csv(&result.parameters, &result.points),
    )
}

pub fn write_design(
    dir: &Path,
    result: &slidelab::study::design::DesignResult,
) -> std::io::Result<()> {
    std::fs::write(
        dir.join("designs.csv"),
        export::design_csv(&result.candidates),
    )
}

pub fn write_limit(dir: &Path, r: &slidelab::study::limit::LimitResult) -> std::io::Result<()> {
    std::fs::write(dir.join("limit.csv"), export::limit_csv(r))
}

pub fn write_grid_check(
    dir: &Path,
    r: &slidelab::study::grid_check::GridCheck,
) -> std::io::Result<()> {
    std::fs::write(dir.join("grid_check.csv"), export::grid_check_csv(r))
}
