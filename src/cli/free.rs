//! `roughcontact free` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct FreeCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: FreeCmd) -> Result<()> {
    bail!("'roughcontact free' is not implemented yet")
}
