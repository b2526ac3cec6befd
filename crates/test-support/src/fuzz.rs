//! The long-running fuzzers' shared harness: the number of cases and the seed from the
//! environment, a seeded proptest runner, and the process's peak memory.

use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// The number of cases: `SPACEARM_FUZZ_CASES`, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("SPACEARM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The seed: `SPACEARM_FUZZ_SEED`, else 0.
pub fn seed() -> u64 {
    std::env::var("SPACEARM_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

/// A runner of `cases` cases from `seed`, the same inputs on every machine (ChaCha), keeping no
/// failure file.
pub fn runner(cases: u32, seed: u64) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
    )
}

/// The peak resident memory of this process (kB), from /proc; `None` where there is none.
pub fn peak_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::{Strategy, ValueTree};

    #[test]
    fn one_seed_gives_one_sequence_and_another_seed_another() {
        let draw = |seed| {
            let mut r = runner(1, seed);
            (0..5)
                .map(|_| (0u64..u64::MAX).new_tree(&mut r).unwrap().current())
                .collect::<Vec<_>>()
        };
        assert_eq!(draw(3), draw(3));
        assert_ne!(draw(3), draw(4));
        assert_eq!(runner(17, 0).config().cases, 17);
    }

    #[test]
    fn the_peak_memory_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(peak_kb().is_some_and(|kb| kb > 0));
        }
    }
}
