//! The command line: `run`, `merge`, `check`, `devices`, `bench`.

use crate::backend::{self, BackendKind};
use crate::bench;
use crate::output::folder::StagedFolder;
use crate::shard::ShardSpec;
use crate::sweep::parse;
use anyhow::Context;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

/// Rotor design sweeps by blade element momentum theory, on the GPU or the CPU.
#[derive(Parser, Debug)]
#[command(name = "rotorsweep", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate every design of a sweep file and write the output folder.
    Run {
        /// The sweep file (TOML).
        sweep: PathBuf,
        /// Output folder [default: out/<sweep file stem>/].
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Evaluation path.
        #[arg(long, value_enum, default_value_t = BackendKind::Auto)]
        backend: BackendKind,
        /// Print nothing but errors: no progress bar, no notices, no closing line.
        #[arg(short, long)]
        quiet: bool,
        /// CPU threads [default, or 0: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Replace whatever `--out` names, even a file or a folder that is not a
        /// rotorsweep output folder.
        #[arg(long)]
        force: bool,
        /// Evaluate only shard I of N (0-based, block-cyclic) and write a shard folder
        /// for `merge` [default out: out/<stem>.shard-I-of-N/].
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<ShardSpec>,
    },
    /// Merge the shard folders of one sweep into the outputs of a single run.
    Merge {
        /// Output folder.
        #[arg(short, long)]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(short, long)]
        quiet: bool,
        /// Replace whatever `--out` names, even a file or a folder that is not a
        /// rotorsweep output folder.
        #[arg(long)]
        force: bool,
        /// Shard folders (each of 0..N exactly once).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Validate a sweep file; print grid size, axes and estimated work.
    Check {
        /// The sweep file (TOML).
        sweep: PathBuf,
    },
    /// List GPU adapters and say which `auto` picks.
    Devices,
    /// The same grid through the CPU and GPU paths: designs/s, ratio, worst differences.
    Bench {
        /// A sweep file; without one, three built-in UH-60-like grids (fixed collective, trimmed, forward flight).
        sweep: Option<PathBuf>,
        /// GPU adapter next to the CPU path: `auto` a hardware one if any, `gpu` any (software too), `cpu` none.
        #[arg(long, value_enum, default_value_t = BackendKind::Auto)]
        backend: BackendKind,
        /// Designs measured on the CPU path (the GPU path runs the whole grid).
        #[arg(long)]
        cpu_designs: Option<u64>,
        /// CPU threads [default, or 0: all cores].
        #[arg(long)]
        threads: Option<usize>,
    },
}

fn parse_shard(text: &str) -> Result<ShardSpec, String> {
    ShardSpec::parse(text)
}

fn set_threads(threads: Option<usize>) -> anyhow::Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("setting the thread count")?;
    }
    Ok(())
}

/// Reads the sweep file at `path`, printing the notices about its tables (a polar
/// table extended to the full circle, stations outside a blade table) on stderr unless
/// `quiet`.
fn load(path: &Path, quiet: bool) -> anyhow::Result<crate::sweep::Sweep> {
    let s = parse::load(path)?;
    if !quiet {
        for notice in parse::notices(&s) {
            eprintln!("{notice}");
        }
    }
    Ok(s)
}

/// Runs the command line; errors are reported by `main` on one line. SIGINT, SIGTERM
/// and SIGHUP stop it cleanly (`crate::signals`).
pub fn main_with(cli: Cli) -> anyhow::Result<()> {
    let interrupt = crate::signals::install()?;
    match cli.command {
        Command::Run { sweep, out, backend, quiet, threads, force, shard } => {
            set_threads(threads)?;
            let s = load(&sweep, quiet)?;
            crate::run::check_points_limit(&s)?;
            let out = out.unwrap_or_else(|| {
                PathBuf::from("out")
                    .join(sweep.file_stem().map_or_else(|| "sweep".into(), |n| n.to_os_string()))
            });
            // The output's place is checked, locked and staged before any work.
            let reads: Vec<&Path> =
                std::iter::once(sweep.as_path()).chain(s.inputs.iter().map(|i| i.path.as_path())).collect();
            let folder = StagedFolder::create(&out, force, &reads)?;
            let mut evaluator = backend::select(backend, quiet)?;
            let info = evaluator.info();
            if !quiet {
                eprintln!(
                    "rotorsweep: {} designs of {} on {} ({})",
                    s.len(),
                    sweep.display(),
                    info.backend,
                    info.adapter
                );
            }
            let outcome = crate::run::run(&s, folder, evaluator.as_mut(), !quiet, interrupt, shard)?;
            if !quiet {
                eprintln!(
                    "rotorsweep: {} designs in {:.2} s ({:.0} designs/s); {} feasible in optimum.csv; output in {}",
                    outcome.designs,
                    outcome.wall_time_s,
                    outcome.designs as f64 / outcome.wall_time_s.max(1e-9),
                    outcome.optimum_rows,
                    out.display()
                );
            }
            Ok(())
        }
        Command::Merge { out, quiet, force, shards } => {
            let reads: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
            let folder = StagedFolder::create(&out, force, &reads)?;
            let designs = crate::shard::merge(folder, &shards)?;
            if !quiet {
                eprintln!(
                    "rotorsweep: merged {} shards ({designs} designs) into {}",
                    shards.len(),
                    out.display()
                );
            }
            Ok(())
        }
        Command::Check { sweep } => {
            let s = load(&sweep, false)?;
            print!("{}", crate::check::report(&s));
            Ok(())
        }
        Command::Devices => {
            print!("{}", backend::devices_report());
            Ok(())
        }
        Command::Bench { sweep, backend, cpu_designs, threads } => {
            set_threads(threads)?;
            bench::bench(sweep.as_deref(), backend, cpu_designs)
        }
    }
}
