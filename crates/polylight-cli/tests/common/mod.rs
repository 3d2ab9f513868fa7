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

/// Runs the `polylight` binary with `args` (in `dir`, with `env` added) and `stdin` fed from a
/// thread, so that a large input cannot deadlock against a full stdout pipe; a run that exits
/// before reading all of it (bad arguments, a refused option) is not an error here.
pub fn run_with_stdin(args: &[&str], dir: Option<&Path>, env: &[(&str, &str)], stdin: Vec<u8>) -> std::process::Output {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut command = Command::new(env!("CARGO_BIN_EXE_polylight"));
    command.args(args).envs(env.iter().copied()).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped());
    if let Some(dir) = dir {
        command.current_dir(dir);
    }
    let mut child = command.spawn().expect("start polylight");
    let mut pipe = child.stdin.take().expect("stdin");
    let feeder = std::thread::spawn(move || {
        // A broken pipe is expected where the process exits early.
        let _ = pipe.write_all(&stdin);
    });
    let output = child.wait_with_output().expect("run polylight");
    feeder.join().expect("feeder thread");
    output
}
