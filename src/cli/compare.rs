//! `roughcontact compare` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct CompareCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: CompareCmd) -> Result<()> {
    bail!("'roughcontact compare' is not implemented yet")
}
