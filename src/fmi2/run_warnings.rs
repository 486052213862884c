//! The warnings an FMU run logged, kept for the summary it writes at `fmi2Terminate`
//! (`results_dir`): the summary's `warnings` are the sentences the run printed, as the CLI's
//! are (docs/interface.md).

/// Most distinct sentences kept; a run that logs more is told of their number.
pub const MAX_KEPT: usize = 100;

/// The distinct warning sentences of a run, in the order first logged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunWarnings {
    kept: Vec<String>,
    /// Distinct sentences past [`MAX_KEPT`], 1.
    more: usize,
}

impl RunWarnings {
    /// Notes `text`, logged as a warning; a sentence already kept is not kept again.
    pub fn push(&mut self, text: &str) {
        if self.kept.iter().any(|k| k == text) {
            return;
        }
        if self.kept.len() < MAX_KEPT {
            self.kept.push(text.to_string());
        } else {
            self.more += 1;
        }
    }

    /// Forgets every sentence: a new run.
    pub fn clear(&mut self) {
        self.kept.clear();
        self.more = 0;
    }

    /// The sentences for a summary, with one more naming how many were not kept.
    pub fn sentences(&self) -> Vec<String> {
        let mut out = self.kept.clone();
        if self.more > 0 {
            out.push(format!(
                "the run logged {} more distinct warnings than the {MAX_KEPT} kept here; the host's log has them all",
                self.more
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_are_kept_once_and_past_the_limit_counted() {
        let mut w = RunWarnings::default();
        w.push("a");
        w.push("b");
        w.push("a");
        assert_eq!(w.sentences(), ["a", "b"]);
        for k in 0..MAX_KEPT + 5 {
            w.push(&format!("w{k}"));
        }
        let s = w.sentences();
        assert_eq!(s.len(), MAX_KEPT + 1);
        assert!(s[MAX_KEPT].contains("7 more distinct warnings"), "{}", s[MAX_KEPT]);
        w.clear();
        assert!(w.sentences().is_empty());
    }
}
