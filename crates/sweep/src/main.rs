//! `sweep`: run design studies of the tipoff solver.
//!
//! Exit codes (`sweep --help`, [`cli::TOP_HELP`]): 0 every point computed and classified
//! (out-of-regime and invalid points are findings), 1 launches failed or points are missing
//! (or a reproduction's check broke, an optimization found no confirmed optimum, or with
//! `--strict` a point is not ok), 2 bad input (or the run could not proceed); the error chain
//! is printed in full.
//!
//! The binary is glue over the `tipoff_study` engine: [`cli`] the command line (clap types,
//! help texts, value parsers), [`commands`] one handler per subcommand, [`check`] the
//! `sweep check` report, [`figures`] the figures of a results directory, [`reproduce`] the
//! paper's reproduction, [`report`] the HTML page of a results directory.

mod check;
mod cli;
mod commands;
mod figures;
mod optimize;
mod report;
mod reproduce;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match commands::dispatch(cli.command) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            print_error(&e);
            ExitCode::from(2)
        }
    }
}

/// The full chain on stderr, without a backtrace (RUST_BACKTRACE is for panics): `error:`,
/// then each cause as `  caused by:` with its further lines indented.
fn print_error(e: &anyhow::Error) {
    eprintln!("error: {e}");
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        let mut lines = text.trim_end().lines();
        eprintln!("  caused by: {}", lines.next().unwrap_or_default());
        for l in lines {
            eprintln!("    {l}");
        }
    }
}
