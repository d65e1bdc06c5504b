//! `roughcontact bench` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct BenchCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: BenchCmd) -> Result<()> {
    bail!("'roughcontact bench' is not implemented yet")
}
