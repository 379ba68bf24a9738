//! Command-line adapter: `gelsim run` and `gelsim check`.

mod progress;
mod run;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// gelsim: reduced-order magneto-photo-elastic simulator for soft hydrogel robots.
#[derive(Debug, Parser)]
#[command(name = "gelsim", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene headless and print a summary.
    Run {
        /// Scene file (YAML), e.g. launch_configs/strip_lit.yaml.
        scene: PathBuf,
        /// Sim time to run, s (default: the scene's duration_s).
        #[arg(long)]
        duration: Option<f64>,
        /// Also write the summary as JSON here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a scene and print which sub-models will run and why.
    Check {
        /// Scene file (YAML).
        scene: PathBuf,
    },
}

/// Entry point of the `gelsim` binary.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scene,
            duration,
            out,
        } => run::run(&scene, duration, out.as_deref()),
        Command::Check { scene } => run::check(&scene),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
