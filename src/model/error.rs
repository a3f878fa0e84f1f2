//! A model file's errors: one line naming file, field and `line:column`.

use crate::expr;

/// An error in a model file: one line, with file, field and position.
///
/// ```
/// let file = "tests/bad_input/03_unknown_symbol.toml";
/// let e = pendula::Model::load(file.as_ref()).unwrap_err();
/// // the line the file's first comment expects, after `# expect: `
/// let text = std::fs::read_to_string(file).unwrap();
/// let expected = text.lines().next().unwrap().strip_prefix("# expect: ").unwrap();
/// assert_eq!(e.to_string(), expected);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}: {field}: {message}", self.place())]
pub struct ModelError {
    /// The model file.
    pub file: String,
    /// 1-based line (0 when the error concerns the whole file).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// The field, e.g. `bodies[0].position[1]`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl ModelError {
    /// `file:line:column`, or `file` alone when the error concerns the whole file.
    pub fn place(&self) -> String {
        if self.line == 0 {
            self.file.clone()
        } else {
            format!("{}:{}:{}", self.file, self.line, self.column)
        }
    }

    /// An error at byte `offset` of a file's text `src` (`None`: the whole file).
    pub fn at(
        file: &str,
        src: &str,
        offset: Option<usize>,
        field: &str,
        message: impl Into<String>,
    ) -> ModelError {
        let (line, column) = offset.map_or((0, 0), |o| expr::line_col(src, o));
        ModelError {
            file: file.to_string(),
            line,
            column,
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// An error about a file as a whole (no position applies).
    pub fn whole_file(
        file: impl Into<String>,
        field: &str,
        message: impl Into<String>,
    ) -> ModelError {
        ModelError {
            file: file.into(),
            line: 0,
            column: 0,
            field: field.to_string(),
            message: message.into(),
        }
    }
}
