//! The `rotorsweep` binary: a thin shell over the library's command line.

use clap::Parser;

fn main() {
    let cli = rotorsweep::cli::Cli::parse();
    if let Err(e) = rotorsweep::cli::main_with(cli) {
        let text = format!("{e:#}").replace('\n', " ");
        eprintln!("Error: {text}");
        std::process::exit(1);
    }
}
