//! How an error reads: its cause chain, each piece once. Used by the command line's `main`
//! and by the study, which keeps the reason of every failed run.

/// The text of an error with its cause chain, each piece once: a cause whose text the message
/// above it already contains (an error type that prints its source inside its own message,
/// as many do) is not repeated.
pub fn error_text(e: &anyhow::Error) -> String {
    let mut pieces: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if pieces.iter().any(|p| p.contains(&text)) {
            continue;
        }
        pieces.push(text);
    }
    pieces.join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("checkpoint I/O at m.json: {source}")]
    struct Wrapper {
        #[source]
        source: std::io::Error,
    }

    #[test]
    fn a_cause_printed_inside_its_parent_appears_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file (os error 2)");
        let e = anyhow::Error::from(Wrapper { source: io }).context("loading model");
        let text = error_text(&e);
        assert_eq!(
            text,
            "loading model: checkpoint I/O at m.json: No such file (os error 2)"
        );
        let twice = anyhow::anyhow!("calibration refused: too few peaks")
            .context("calibration refused: too few peaks");
        assert_eq!(error_text(&twice), "calibration refused: too few peaks");
    }
}
