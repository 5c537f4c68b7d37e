//! `rubble`: collapse simulation of reinforced-concrete frames.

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
    let args = cli::Cli::parse();
    let code = match cli::dispatch(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    };
    // A command that otherwise succeeded reports a stdout it could not write.
    match cli::out::failure() {
        Some(status) if code == std::process::ExitCode::SUCCESS => status.into(),
        _ => code,
    }
}
