//! Prints a URDF robot's description as the model reads it: `cargo run -p spacearm-urdf
//! --example describe -- examples/robots/satellite-7dof.urdf` (the cli will offer the same as
//! `spacearm robot FILE.urdf`).
fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: describe FILE.urdf");
        std::process::exit(2);
    };
    match spacearm_urdf::Robot::from_file(&path) {
        Ok(robot) => println!("{robot}"),
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    }
}
