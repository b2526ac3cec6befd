//! Writes our values for the oracle comparison as JSON:
//! `cargo run -p spacearm-urdf --example oracle_case -- FILE.urdf case.json [STATES [SEED]]`
//! (25 random states and seed 1 by default, what `tests/oracles.rs` uses with seeds 1 and 2), then
//! `python scripts/oracle/compare.py case.json result.json` (what `tests/oracles.rs` does).
#[path = "../tests/oracle_support/mod.rs"]
mod oracle_support;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let number = |i: usize, default: u64| {
        args.get(i).map_or(default, |a| {
            a.parse().unwrap_or_else(|_| {
                eprintln!("oracle_case: argument {i} = {a:?}: expected a whole number");
                std::process::exit(2)
            })
        })
    };
    if !(3..=5).contains(&args.len()) {
        eprintln!("usage: oracle_case FILE.urdf OUT.json [STATES [SEED]]");
        std::process::exit(2);
    }
    let (states, seed) = (number(3, 25) as usize, number(4, 1));
    let path = std::fs::canonicalize(&args[1]).expect("URDF path");
    let robot = spacearm_urdf::Robot::from_file(&path).unwrap_or_else(|e| {
        eprintln!("{}: {e}", args[1]);
        std::process::exit(1)
    });
    let case = oracle_support::case_json(&robot, &path, states, seed);
    std::fs::write(&args[2], serde_json::to_string(&case).expect("json")).expect("write");
}
