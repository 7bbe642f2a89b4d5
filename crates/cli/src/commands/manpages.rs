//! The manual pages (roff, clap_mangen) of `dualspin` and of each subcommand, as
//! `(file name, text)`: `dualspin.1`, `dualspin-simulate.1`, `dualspin-scenario-show.1`, ….

use crate::args::Cli;
use anyhow::Result;

/// Every page, the top-level one first.
pub fn pages() -> Result<Vec<(String, String)>> {
    let cmd = <Cli as clap::CommandFactory>::command();
    let mut out = Vec::new();
    collect(&cmd, "dualspin", &mut out)?;
    Ok(out)
}

fn collect(cmd: &clap::Command, name: &str, out: &mut Vec<(String, String)>) -> Result<()> {
    let mut text = Vec::new();
    let page = cmd.clone().name(name.to_string());
    clap_mangen::Man::new(page).render(&mut text)?;
    out.push((format!("{name}.1"), String::from_utf8(text)?));
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        collect(sub, &format!("{name}-{}", sub.get_name()), out)?;
    }
    Ok(())
}
