//! The `mlsslice` binary: parse → run → exit code. The slicing is the `mls_slicer`
//! library; this is its command line: the flags ([`args`]), their validation into library
//! settings ([`job`]), the subcommands ([`commands`]), the progress bar ([`progress`]) and
//! the signal handling that leaves no partial file ([`interrupt`]).

mod args;
mod commands;
mod flags;
mod interrupt;
mod job;
mod progress;
mod slabs;

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser as _;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    interrupt::install_handler();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = commands::run(cli, &mut out).and_then(|code| {
        out.flush()?;
        Ok(code)
    });
    match result {
        Ok(code) => code,
        Err(err) => {
            // A closed pipe (`mlsslice probe … | head`) is not a failure.
            if err.chain().any(|e| {
                e.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) {
                return ExitCode::SUCCESS;
            }
            #[allow(clippy::print_stderr)] // the binary's one place to report an error
            {
                eprintln!("error: {err:#}");
            }
            ExitCode::FAILURE
        }
    }
}
