//! `northfinder`: simulate a dynamic gyro north finder, solve its records, run its Monte Carlo,
//! plot them (the commands are the library's, [`northfinder_cli`]).

use std::process::ExitCode;

use clap::Parser;
use northfinder_cli::{chain, run, Cli};

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("northfinder: error: {}", chain(&e));
            ExitCode::FAILURE
        }
    }
}
