//! `roughcontact study` (not yet implemented).

use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct StudyCmd {
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(_a: StudyCmd) -> Result<()> {
    bail!("'roughcontact study' is not implemented yet")
}
