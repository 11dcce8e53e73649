//! The `mlsslice` binary: parse → run → exit code. Everything else is in the library.

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser as _;

/// Exit code after Ctrl-C, SIGTERM or SIGHUP (128 + SIGINT, what shells use after Ctrl-C;
/// the handler is not told which of the three signals arrived).
const INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    let cli = slicer_cli::Cli::parse();
    // Ctrl-C, SIGTERM, SIGHUP (ctrlc's `termination` feature): outputs are written to a
    // temporary file and renamed, so the target is never partial; remove the temporary
    // files in progress and stop. (Without the handler the default action of these signals
    // would leave them as `.NAME.*.partial` beside the target.)
    let handler = ctrlc::set_handler(|| {
        let removed = mls_core::remove_partial_files();
        #[allow(clippy::print_stderr)] // the binary's one place to report an interruption
        {
            eprintln!(
                "error: interrupted (Ctrl-C, SIGTERM or SIGHUP): stopped with no partial output left{}",
                if removed.is_empty() {
                    String::new()
                } else {
                    format!(" ({} unfinished temporary file(s) removed)", removed.len())
                }
            );
        }
        std::process::exit(INTERRUPTED);
    });
    if let Err(err) = handler {
        #[allow(clippy::print_stderr)]
        {
            eprintln!(
                "warning: cannot install the Ctrl-C/SIGTERM handler ({err}); an interruption may leave a .partial temporary file"
            );
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = slicer_cli::run(cli, &mut out).and_then(|code| {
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
