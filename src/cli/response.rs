//! `roughcontact response` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct ResponseCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: ResponseCmd) -> Result<()> {
    bail!("'roughcontact response' is not implemented yet")
}
