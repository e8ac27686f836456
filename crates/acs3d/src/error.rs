//! Errors a user can fix (exit status 2), interruption, and one-line reporting at the CLI edge.

use std::path::Path;

/// Bad input: a file, a flag or a value the user gave. Reported on one line, exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InputError(pub String);

/// The sweep was stopped by Ctrl-C after the runs in flight finished (exit status 130).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// An [`InputError`] as an `anyhow::Error`.
pub fn input(message: impl Into<String>) -> anyhow::Error {
    InputError(message.into()).into()
}

/// 1-based line and column of a byte offset in `text`, as an editor shows them.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A TOML parse or type error as one line: `FILE:LINE:COLUMN: message`.
pub fn toml_error(path: &Path, text: &str, err: &toml::de::Error) -> anyhow::Error {
    let message = one_line(err.message());
    match err.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            input(format!("{}:{line}:{column}: {message}", path.display()))
        }
        None => input(format!("{}: {message}", path.display())),
    }
}

/// Joins the lines of a message into one.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The exit status for an error: 2 for bad input, 130 for an interruption, 1 otherwise.
pub fn exit_status(err: &anyhow::Error) -> u8 {
    if err.chain().any(|e| e.is::<InputError>()) {
        2
    } else if err.chain().any(|e| e.is::<Interrupted>()) {
        130
    } else {
        1
    }
}

/// The error with its causes, on one line.
pub fn report(err: &anyhow::Error) -> String {
    one_line(&format!("{err:#}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_is_one_based() {
        let text = "a = 1\nbb = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 6), (2, 1));
        assert_eq!(line_column(text, 8), (2, 3));
    }

    #[test]
    fn input_errors_exit_2_through_context() {
        let err = input("bad").context("while loading");
        assert_eq!(exit_status(&err), 2);
        assert_eq!(exit_status(&anyhow::anyhow!("io")), 1);
    }
}
