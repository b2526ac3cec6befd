//! Writes our values for the oracle comparison as JSON:
//! `cargo run -p spacearm-urdf --example oracle_case -- FILE.urdf case.json`, then
//! `python scripts/oracle/compare.py case.json result.json` (what `tests/oracles.rs` does).
#[path = "../tests/oracle_support/mod.rs"]
mod oracle_support;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: oracle_case FILE.urdf OUT.json");
        std::process::exit(2);
    }
    let path = std::fs::canonicalize(&args[1]).expect("URDF path");
    let robot = spacearm_urdf::Robot::from_file(&path).unwrap_or_else(|e| {
        eprintln!("{}: {e}", args[1]);
        std::process::exit(1)
    });
    let case = oracle_support::case_json(&robot, &path, 5, 1);
    std::fs::write(&args[2], serde_json::to_string(&case).expect("json")).expect("write");
}
