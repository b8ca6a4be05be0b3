//! `rollchain figure NAME`: one of the paper's numerical figures (Figs. 5-11), or all.

use crate::args::progress_bar;
use crate::failure::Failure;
use clap::Args;
use rollchain_host::figures;
use rollchain_host::figures::Figure;
use std::path::PathBuf;
#[derive(Args, Debug)]
pub(crate) struct FigureArgs {
    /// Which figure (fig9 runs fig8, whose slow drive is Fig. 9's polar plot).
    #[arg(value_enum)]
    name: Figure,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

pub(crate) fn run(a: FigureArgs) -> Result<(), Failure> {
    let bar = progress_bar(0, "figures");
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} figure {msg} ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let result = figures::run_named(a.name, &a.out, |name| bar.set_message(name.to_string()));
    bar.finish_and_clear();
    Ok(result?)
}
