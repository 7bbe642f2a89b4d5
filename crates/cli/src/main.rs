//! The `dualspin` command-line tool.

fn main() {
    println!("dualspin");
}
