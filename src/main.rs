//! `rubble`: collapse simulation of reinforced-concrete frames.

// The command's doc comments are also its `--help` text, which is plain text:
// units in brackets ("[s]") and placeholders ("<scene>") are meant literally.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

// Every `print!`/`println!` below goes through `cli::out`, which stops printing
// instead of panicking when stdout is closed or full.
macro_rules! println {
    () => {
        $crate::cli::out::print(format_args!(""), true)
    };
    ($($arg:tt)*) => {
        $crate::cli::out::print(format_args!($($arg)*), true)
    };
}

macro_rules! print {
    ($($arg:tt)*) => {
        $crate::cli::out::print(format_args!($($arg)*), false)
    };
}

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    // Before any thread: no stray "error: XDG_RUNTIME_DIR ..." line on renders.
    // SAFETY: nothing but this thread exists yet.
    unsafe { viewer::offscreen::ensure_runtime_dir() };
    // Bad arguments exit with 1 like every other refusal (clap's own 2 is the
    // status of a non-finite run); help and version still exit 0.
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(err) => {
            let _ = err.print();
            return if err.use_stderr() {
                std::process::ExitCode::FAILURE
            } else {
                std::process::ExitCode::SUCCESS
            };
        }
    };
    let code = match cli::dispatch(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            cli::recording_check::exit_status_of(&err)
        }
    };
    // A command that otherwise succeeded reports a stdout it could not write.
    match cli::out::failure() {
        Some(status) if code == std::process::ExitCode::SUCCESS => status.into(),
        _ => code,
    }
}
