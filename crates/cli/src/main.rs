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
            eprintln!("spacearm: {}", shorten_lines(&format!("{e:#}")));
            ExitCode::from(error::exit_code(&e))
        }
    }
}

/// Longest line of an error message printed whole.
const MAX_LINE: usize = 1000;

/// An error message with every line of more than [`MAX_LINE`] characters cut (a TOML syntax
/// error quotes its source line, which may be a list of a million numbers): a line followed by a
/// `^` marker line keeps a window around the marker, others their start and their end (where
/// the advice is); both say how long the line was.
fn shorten_lines(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::with_capacity(lines.len());
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let chars: Vec<char> = line.chars().collect();
        if chars.len() <= MAX_LINE {
            out.push(line.to_string());
            i += 1;
            continue;
        }
        let marker = lines.get(i + 1).and_then(|m| {
            let col = m.find('^')?;
            m[..col]
                .chars()
                .all(|c| c == ' ' || c == '|')
                .then_some(col)
        });
        match marker {
            Some(col) => {
                let start = col.saturating_sub(MAX_LINE / 2).min(chars.len());
                let end = (col + 20).min(chars.len());
                let gutter = line.find('|').map_or(0, |g| g + 2).min(start);
                let head: String = chars[..gutter].iter().collect();
                let window: String = chars[start..end].iter().collect();
                out.push(format!("{head}…{window}… ({} characters)", chars.len()));
                let gutter_text: String = lines[i + 1].chars().take(gutter).collect();
                out.push(format!("{gutter_text}{}^", " ".repeat(col - start + 1)));
                i += 2;
            }
            None => {
                // The start and the end: what failed, and the advice that usually ends a line.
                let head: String = chars[..MAX_LINE * 2 / 3].iter().collect();
                let tail: String = chars[chars.len() - MAX_LINE / 3..].iter().collect();
                out.push(format!("{head} … {tail} ({} characters)", chars.len()));
                i += 1;
            }
        }
    }
    let mut shortened = out.join("\n");
    if text.ends_with('\n') {
        // As the library gives it (a TOML error ends with one): Python gets the same text.
        shortened.push('\n');
    }
    shortened
}
