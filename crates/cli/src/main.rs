//! The `spacearm` command (in progress).

fn main() {
    eprintln!("spacearm: no commands yet; see README.md");
    std::process::exit(2);
}
