//! The one error shape that leaves the crate. Every layer keeps its own structured error
//! (`FieldError` lists, `RunError`, `StudyError`, the limit search's `CheckError`); at a
//! boundary each becomes an [`Error`], which the browser binding hands to JavaScript as
//! `{kind, message, fields, td_m?}` and the command line prints as its message.

use crate::case::FieldError;
use crate::dynamics::RunError;
use crate::study::limit::CheckError;
use crate::study::StudyError;
use serde::Serialize;

/// What went wrong, in the kinds a caller acts on differently.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The input is wrong: every problem, each named by its field. `td_m` is set when the
    /// problem was found at a depth the sliding-limit search tried rather than the case's own.
    Invalid {
        fields: Vec<FieldError>,
        td_m: Option<f64>,
    },
    /// A run's solution became non-finite (at `time_s`; at a tried depth `td_m` in a search).
    Diverged { message: String, td_m: Option<f64> },
    /// Data built by the caller that could not be decoded, or a failure inside the crate
    /// (a chart that could not be drawn).
    Internal { message: String },
}

/// [`Error`] as it crosses to JavaScript: `kind` is "invalid", "diverged" or "internal".
#[derive(Serialize)]
struct Report<'a> {
    kind: &'static str,
    message: String,
    fields: &'a [FieldError],
    #[serde(skip_serializing_if = "Option::is_none")]
    td_m: Option<f64>,
}

impl Error {
    /// One input that is wrong.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Invalid {
            fields: vec![FieldError::new(field, message)],
            td_m: None,
        }
    }

    pub fn internal(message: impl Into<String>) -> Error {
        Error::Internal {
            message: message.into(),
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Error::Invalid { .. } => "invalid",
            Error::Diverged { .. } => "diverged",
            Error::Internal { .. } => "internal",
        }
    }

    pub fn fields(&self) -> &[FieldError] {
        match self {
            Error::Invalid { fields, .. } => fields,
            _ => &[],
        }
    }

    /// The value a JavaScript caller receives: `{kind, message, fields, td_m?}`.
    pub fn report(&self) -> impl Serialize + '_ {
        let td_m = match self {
            Error::Invalid { td_m, .. } | Error::Diverged { td_m, .. } => *td_m,
            Error::Internal { .. } => None,
        };
        Report {
            kind: self.kind(),
            message: self.to_string(),
            fields: self.fields(),
            td_m,
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = |td_m: &Option<f64>| {
            td_m.map(|td| format!("at TD {td:.1} m "))
                .unwrap_or_default()
        };
        match self {
            Error::Invalid { fields, td_m } => {
                let list: Vec<String> = fields.iter().map(FieldError::to_string).collect();
                write!(f, "{}the case is not valid: {}", at(td_m), list.join("; "))
            }
            Error::Diverged { message, td_m } => write!(f, "{}{message}", at(td_m)),
            Error::Internal { message } => write!(f, "{message}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<Vec<FieldError>> for Error {
    fn from(fields: Vec<FieldError>) -> Error {
        Error::Invalid { fields, td_m: None }
    }
}

impl From<RunError> for Error {
    fn from(e: RunError) -> Error {
        Error::Diverged {
            message: e.to_string(),
            td_m: None,
        }
    }
}

impl From<CheckError> for Error {
    fn from(e: CheckError) -> Error {
        match e {
            CheckError::Invalid { td_m, errors } => Error::Invalid {
                fields: errors,
                td_m: Some(td_m),
            },
            CheckError::Diverged { td_m, message } => Error::Diverged {
                message,
                td_m: Some(td_m),
            },
        }
    }
}

impl From<StudyError> for Error {
    fn from(e: StudyError) -> Error {
        match e {
            StudyError::Invalid(fields) => fields.into(),
            StudyError::Run(e) => e.into(),
            StudyError::Limit(e) => e.into(),
        }
    }
}

impl From<crate::plot::DrawError> for Error {
    fn from(e: crate::plot::DrawError) -> Error {
        Error::internal(e.0)
    }
}
