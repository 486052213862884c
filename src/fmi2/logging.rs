//! Log categories and the host's logger (FMI 2.0 section 2.1.5). Messages of status
//! `fmi2Error` and `fmi2Fatal` always reach the logger, so that a failed call always says why.
//! The status categories `logStatusWarning` and `logStatusDiscard` start on (a discarded step
//! or a warning then says why even without debug logging); `logEvents` and `logAll` start as
//! `fmi2Instantiate`'s `loggingOn` says; `fmi2SetDebugLogging` switches any of them.

use super::state::Status;
use super::xml::LOG_CATEGORIES;

/// Receives the instance's messages (the exports wrap the host's C callback in it).
pub trait HostLogger: Send {
    /// Passes one message: its status, category and text.
    fn log(&self, status: Status, category: &str, message: &str);
}

/// Which categories are on, and where messages go.
pub struct Log {
    logger: Option<Box<dyn HostLogger>>,
    enabled: [bool; LOG_CATEGORIES.len()],
}

/// The category of a message of `status` that is not an event.
pub fn status_category(status: Status) -> &'static str {
    match status {
        Status::Warning => "logStatusWarning",
        Status::Discard => "logStatusDiscard",
        Status::Error => "logStatusError",
        Status::Fatal => "logStatusFatal",
        _ => "logEvents",
    }
}

impl Log {
    /// A log with the status categories on and the others as `logging_on` says; `logger` may
    /// be absent (a NULL callback).
    pub fn new(logger: Option<Box<dyn HostLogger>>, logging_on: bool) -> Log {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        for (on, (name, _)) in enabled.iter_mut().zip(LOG_CATEGORIES) {
            *on |= name.starts_with("logStatus");
        }
        Log { logger, enabled }
    }

    /// `fmi2SetDebugLogging`: no categories switches all; else the named ones. Returns the
    /// names it does not know.
    pub fn set(&mut self, logging_on: bool, categories: &[String]) -> Vec<String> {
        if categories.is_empty() {
            self.enabled = [logging_on; LOG_CATEGORIES.len()];
            return Vec::new();
        }
        let mut unknown = Vec::new();
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(k) => self.enabled[k] = logging_on,
                None => unknown.push(name.clone()),
            }
        }
        unknown
    }

    fn is_on(&self, category: &str) -> bool {
        let all = LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == "logAll")
            .is_some_and(|k| self.enabled[k]);
        all || LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == category)
            .is_some_and(|k| self.enabled[k])
    }

    /// Passes a message on if its category is on (errors always).
    pub fn message(&self, status: Status, category: &str, text: &str) {
        if let Some(logger) = &self.logger {
            if matches!(status, Status::Error | Status::Fatal) || self.is_on(category) {
                logger.log(status, category, text);
            }
        }
    }
}
