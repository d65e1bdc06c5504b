//! `roughcontact deck` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct DeckCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: DeckCmd) -> Result<()> {
    bail!("'roughcontact deck' is not implemented yet")
}
