//! Shared helpers of the CLI's integration tests (each test binary uses only some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A fresh folder under the system's temporary folder, removed on drop (`tempfile`).
pub struct TempDir(tempfile::TempDir);

impl TempDir {
    /// A new folder whose name starts with `polylight-<name>-`.
    pub fn new(name: &str) -> Self {
        Self(tempfile::Builder::new().prefix(&format!("polylight-{name}-")).tempdir().expect("create temp dir"))
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        self.0.path()
    }

    /// `file` inside the folder.
    pub fn path(&self, file: &str) -> PathBuf {
        self.0.path().join(file)
    }
}
