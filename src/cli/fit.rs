//! `roughcontact fit` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct FitCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: FitCmd) -> Result<()> {
    bail!("'roughcontact fit' is not implemented yet")
}
