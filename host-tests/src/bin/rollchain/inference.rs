//! `rollchain inference recovery|coverage|paper|events --out DIR`: the fit of the push
//! validated (docs/fit.md).

use crate::failure::Failure;
use clap::{Args, ValueEnum};
use rollchain_host::experiment::fit::prior::Model;
use rollchain_host::experiment::fit::Options;
use rollchain_host::experiment::setups::{Name, Setup};
use rollchain_host::run::files::write_atomic;
use rollchain_host::studies::inference::{coverage, events, paper, recovery};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum Study {
    /// Records at known parameters (full simulation) fitted back with every model: recovery.md.
    Recovery,
    /// The intervals' coverage over records from the prior: coverage.md, coverage.svg.
    Coverage,
    /// Which pushes the paper's printed summaries allow (Fig. 12's 2D, Fig. 3's profile): paper.md.
    Paper,
    /// Eqs. (22)-(23) against the simulation's sign changes (Fig. 12's set-up): events.md.
    Events,
}

#[derive(Args, Debug)]
pub(crate) struct InferenceArgs {
    /// Which study.
    #[arg(value_enum)]
    study: Study,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// A short run (few draws and records), for CI.
    #[arg(long)]
    quick: bool,
}

fn run_err<E: std::error::Error + Send + Sync + 'static>(e: E) -> Failure {
    Failure::Run(e.into())
}

pub(crate) fn run(a: InferenceArgs) -> Result<(), Failure> {
    std::fs::create_dir_all(&a.out).map_err(run_err)?;
    let write =
        |name: &str, text: &str| write_atomic(&a.out.join(name), text.as_bytes()).map_err(run_err);
    let opt = Options {
        simulations: if a.quick { 300 } else { 4000 },
        replicas: if a.quick { 20 } else { 200 },
        ..Options::default()
    };
    let text = match a.study {
        Study::Recovery => {
            let cases = recovery::cases();
            let picked: Vec<usize> = if a.quick {
                vec![1]
            } else {
                (0..cases.len()).collect()
            };
            let bar = crate::args::progress_bar(picked.len() as u64, "records");
            let mut results = Vec::new();
            for k in picked {
                results.push(recovery::recover(k, &cases[k], &opt).map_err(run_err)?);
                bar.inc(1);
            }
            bar.finish_and_clear();
            let t = recovery::table(&results, &opt);
            write("recovery.md", &t)?;
            t
        }
        Study::Coverage => {
            let mut setup = Setup::of(Name::Fig2);
            setup.duration = 3000.0;
            let records = if a.quick { 4 } else { 100 };
            let opt = Options {
                simulations: if a.quick { 300 } else { 2000 },
                replicas: 10,
                ..opt
            };
            let models = [Model::LogNormal, Model::Telegraph];
            let total = models.len() * records * (opt.simulations + opt.replicas);
            let bar = crate::args::progress_bar(total as u64, "simulations");
            let mut results = Vec::new();
            for m in models {
                results.push(
                    coverage::coverage(&setup, m, records, &opt, &|| bar.inc(1))
                        .map_err(run_err)?,
                );
            }
            bar.finish_and_clear();
            coverage::figure(&a.out.join("coverage.svg"), &results, &setup).map_err(run_err)?;
            let t = coverage::table(&results, &setup, &opt);
            write("coverage.md", &t)?;
            t
        }
        Study::Paper => {
            let n = if a.quick { 200 } else { 20000 };
            let bar = crate::args::progress_bar(n as u64, "draws");
            let d = paper::draws(n, &|| bar.inc(1)).map_err(run_err)?;
            bar.finish_and_clear();
            let t = paper::table(&d, n);
            write("paper.md", &t)?;
            t
        }
        Study::Events => {
            // the shipped push, and the first draw of the worked example (`inference paper`)
            // that both of the paper's summaries accept: its 2D is the paper's ~0.04 deg^2/s
            let shipped = Setup::of(Name::Fig12);
            let d = paper::draws(if a.quick { 400 } else { 2000 }, &|| {}).map_err(run_err)?;
            let mut setups = vec![shipped.clone()];
            if let Some(d) = d.iter().find(|d| d.fig12() && d.fig3()) {
                let mut s = paper::setup_of(&shipped, &d.x, d.seed);
                s.name = format!(
                    "fig12 with a push the paper's summaries accept (mu_b = {:.3}, seed {})",
                    d.x[0], d.seed
                );
                setups.push(s);
            }
            let mut t = String::new();
            for setup in setups {
                let e = events::intervals(&setup, setup.cylinder, 1e-2).map_err(run_err)?;
                t.push_str(&events_table(&setup, &e));
                t.push('\n');
            }
            write("events.md", &t)?;
            t
        }
    };
    println!("{text}");
    Ok(())
}

fn events_table(s: &Setup, e: &events::Intervals) -> String {
    format!(
        "## Eqs. (22)-(23) against the simulation's sign changes: {}\n\n\
         Push: {}; cylinder {}: {} sign changes in {} s.\n\n\
         | quantity | Eq. (22)-(23) from 2D | the simulation |\n|---|---|---|\n\
         | mean interval tau_bar (s) | >= D / omega_p^2 = {:.4} (2D = {:.4} deg²/s) | {:.4} |\n\
         | intervals < 1e-2 s | {:.1} % (at the bound) | {:.1} % (Eq. (23) at the true tau_bar: {:.1} %) |\n\
         | intervals >= delta t = {} s | {:.2e} % (at the bound) | {:.2e} % (Eq. (23) at the true tau_bar: {:.2e} %) |\n\
         | Kolmogorov-Smirnov distance to Eq. (23) at the true tau_bar | - | {:.3} |\n",
        s.name,
        s.push_model.describe(),
        e.cylinder,
        e.events,
        s.duration,
        e.bound,
        e.two_d,
        e.mean_interval,
        100.0 * e.below.1,
        100.0 * e.below.0,
        100.0 * e.below.2,
        s.snapshot,
        100.0 * e.above.1,
        100.0 * e.above.0,
        100.0 * e.above.2,
        e.ks
    )
}
