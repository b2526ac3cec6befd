//! The `spacearm` command: a thin shell over `spacearm_cli`.

use std::process::ExitCode;

use clap::Parser;
use spacearm_cli::args::{Cli, Command};
use spacearm_cli::{commands, error};

/// Exit status after SIGINT or SIGTERM (128 + SIGINT, as shells report an interrupted command).
const EXIT_INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Ctrl-C or SIGTERM: remove the staging folders of results being written (an earlier result
    // in --out stays as it was; a sweep's journal stays for --resume), then exit.
    let interrupted = commands::interrupted_message(&cli.command);
    let _ = ctrlc::set_handler(move || {
        spacearm_sim::output::remove_staging();
        eprintln!("spacearm: {interrupted}");
        std::process::exit(EXIT_INTERRUPTED);
    });
    let mut stdout = std::io::stdout().lock();
    let result = match &cli.command {
        Command::Run(args) => commands::run(args, &mut stdout),
        Command::Presets => commands::presets_list(&mut stdout),
        Command::Show(args) => commands::show(args, &mut stdout),
        Command::Check(args) => commands::check(args, &mut stdout),
        Command::Sweep(args) => commands::sweep(args, &mut stdout),
        Command::SweepMerge(args) => commands::sweep_merge(args, &mut stdout),
        Command::Reproduce(args) => commands::reproduce(args, &mut stdout),
        Command::Robot(args) => commands::robot(args, &mut stdout),
        Command::Replay(args) => commands::replay(args, &mut stdout),
        Command::Tune(args) => spacearm_cli::tune::tune(args, &mut stdout),
        Command::Export(args) => spacearm_cli::export::export(args, &mut stdout),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(_) if spacearm_sim::output::interrupted() => {
            // The handler removed the staging folders under a write that then failed: it is
            // about to report the interrupt and exit 130, so this thread reports nothing.
            loop {
                std::thread::park();
            }
        }
        Err(e) => {
            eprintln!(
                "spacearm: {}",
                spacearm_sim::values::shorten_lines(&format!("{e:#}"))
            );
            ExitCode::from(error::exit_code(&e))
        }
    }
}
