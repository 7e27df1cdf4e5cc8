//! Errors of the measurement reader and writer.

use std::fmt;
use std::path::PathBuf;

/// Error reading or writing a measurement set. The Display names the file, and the
/// line and column where applicable, and says what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    /// A file or directory could not be read, written, created or renamed.
    #[error("{}: cannot {action}: {cause}", file.display())]
    Io {
        /// The file or directory involved.
        file: PathBuf,
        /// What was attempted, e.g. `read the file`.
        action: String,
        /// The I/O error. Shown in the message and deliberately not an error `source`, so a
        /// chain printer (anyhow's `{:#}`) shows it once (issue 12, class 6).
        cause: std::io::Error,
    },
    /// `dataset.toml` is not valid TOML, or a key is missing, of the wrong type or
    /// out of range.
    #[error("{}{}: {}{message}", file.display(), Pos(*line, column.map(|c| c.to_string())), KeyRef(key.as_deref()))]
    Toml {
        /// The `dataset.toml` file.
        file: PathBuf,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column (in characters), when known.
        column: Option<usize>,
        /// The key involved, e.g. `run[2].pinion_torque_Nm` (1-based run index),
        /// when there is one.
        key: Option<String>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A run CSV is malformed or its record is invalid.
    #[error("{}{}: {}{message}", file.display(), Pos(*line, None), ColumnRef(column.as_deref(), *column_number))]
    Csv {
        /// The CSV file.
        file: PathBuf,
        /// 1-based line of the file (comment lines counted), when relevant.
        line: Option<usize>,
        /// The column name, when relevant.
        column: Option<String>,
        /// 1-based column number, when relevant.
        column_number: Option<usize>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The target directory of a write already exists and `force` was not given.
    #[error("{}: already exists; refusing to overwrite it (use force to replace it)", dir.display())]
    AlreadyExists {
        /// The target directory.
        dir: PathBuf,
    },
    /// The dataset given to the writer is not a valid measurement set.
    #[error("{}: cannot write dataset: {message}", dir.display())]
    InvalidDataset {
        /// The target directory.
        dir: PathBuf,
        /// The key or run involved, e.g. `run[1].record`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

impl MeasureError {
    /// The file (or directory) the error is about.
    pub fn file(&self) -> &std::path::Path {
        match self {
            MeasureError::Io { file, .. } | MeasureError::Toml { file, .. } | MeasureError::Csv { file, .. } => file,
            MeasureError::AlreadyExists { dir } | MeasureError::InvalidDataset { dir, .. } => dir,
        }
    }

    /// The 1-based line the error is about, when known.
    pub fn line(&self) -> Option<usize> {
        match self {
            MeasureError::Toml { line, .. } | MeasureError::Csv { line, .. } => *line,
            _ => None,
        }
    }
}

/// `:line:column` suffix of a file name.
struct Pos(Option<usize>, Option<String>);

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.0 {
            write!(f, ":{line}")?;
            if let Some(col) = &self.1 {
                write!(f, ":{col}")?;
            }
        }
        Ok(())
    }
}

/// "`run[1].file`: " prefix of a TOML message.
struct KeyRef<'a>(Option<&'a str>);

impl fmt::Display for KeyRef<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(key) => write!(f, "`{key}`: "),
            None => Ok(()),
        }
    }
}

/// "column `dte_m` (column 2): " prefix of a CSV message.
struct ColumnRef<'a>(Option<&'a str>, Option<usize>);

impl fmt::Display for ColumnRef<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.0, self.1) {
            (Some(name), Some(n)) => write!(f, "column `{name}` (column {n}): "),
            (Some(name), None) => write!(f, "column `{name}`: "),
            (None, Some(n)) => write!(f, "column {n}: "),
            (None, None) => Ok(()),
        }
    }
}
