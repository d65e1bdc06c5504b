//! `roughcontact static` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct StaticCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: StaticCmd) -> Result<()> {
    bail!("'roughcontact static' is not implemented yet")
}
