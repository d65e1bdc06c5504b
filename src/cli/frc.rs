//! `roughcontact frc` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct FrcCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: FrcCmd) -> Result<()> {
    bail!("'roughcontact frc' is not implemented yet")
}
