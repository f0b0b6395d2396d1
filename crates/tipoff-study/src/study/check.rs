//! The [`Builder`]: what every check of a study file knows (the file's path) and how a check
//! refuses (a [`StudyError::Key`] naming the file, the dotted key and the rule). Its checks are
//! methods in the modules of the study file's parts (`axes.rs`, `conflicts.rs`, `design.rs`,
//! ...); `build.rs` calls them in the order the errors are reported.

use std::path::Path;

use crate::error::StudyError;
use crate::overrides::KeyError;

/// The checks of one study file.
pub(super) struct Builder<'a> {
    /// The study file, named in every error.
    pub(super) path: &'a Path,
}

impl Builder<'_> {
    /// A refusal at `key` for `reason`.
    pub(super) fn err(&self, key: impl Into<String>, reason: impl Into<String>) -> StudyError {
        StudyError::key(self.path, key, reason)
    }

    /// A refusal of the overrides (the key and the reason they give).
    pub(super) fn key_err(&self, e: KeyError) -> StudyError {
        self.err(e.key, e.reason)
    }

    /// A table of rules `(broken, key, reason)`, checked in order: the first rule broken is
    /// the error.
    pub(super) fn refuse_first<R: AsRef<str>>(
        &self,
        rules: &[(bool, String, R)],
    ) -> Result<(), StudyError> {
        match rules.iter().find(|(broken, ..)| *broken) {
            Some((_, key, reason)) => Err(self.err(key.clone(), reason.as_ref())),
            None => Ok(()),
        }
    }
}
