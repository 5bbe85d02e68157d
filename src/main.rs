//! The `rotorsweep` binary: a thin shell over the library's command line.
//!
//! Exit status: 0 success; 1 bad input or a failed run (one line on stderr); 2 a usage
//! error (clap); 130, 143, 129 after SIGINT, SIGTERM, SIGHUP (`rotorsweep::signals`).

use clap::Parser;

fn main() {
    rotorsweep::gpu::context::quiet_vulkan_layers();
    let cli = rotorsweep::cli::Cli::parse();
    let result = rotorsweep::cli::main_with(cli);
    if let Err(e) = result {
        if let Some(signal) = rotorsweep::signals::received() {
            rotorsweep::signals::terminate(signal);
        }
        let text = format!("{e:#}").replace('\n', " ");
        eprintln!("Error: {text}");
        std::process::exit(1);
    }
}
