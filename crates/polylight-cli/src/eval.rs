//! `polylight eval`: placeholder until the eval verb lands.

use anyhow::Result;
use std::process::ExitCode;

/// Arguments of `polylight eval`.
#[derive(clap::Args)]
pub struct EvalArgs {}

pub fn run(_args: &EvalArgs) -> Result<ExitCode> {
    anyhow::bail!("eval is not built yet")
}
