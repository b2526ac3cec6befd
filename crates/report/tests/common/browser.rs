//! Finding headless Chromium for the browser tests, and whether they must run.

use std::path::PathBuf;

/// `SPACEARM_REQUIRE_BROWSER=1`: a missing browser fails the test instead of skipping it.
pub fn required() -> bool {
    std::env::var("SPACEARM_REQUIRE_BROWSER").is_ok_and(|v| v == "1")
}

/// The first file `name` on `PATH`.
pub fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// `SPACEARM_CHROMIUM`, else the first of `chromium`, `chromium-browser`, `google-chrome` on
/// `PATH`.
pub fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SPACEARM_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|n| on_path(n))
}
