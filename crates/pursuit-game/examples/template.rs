//! Writes a preset out as a TOML scenario template.
//!
//! ```text
//! cargo run -p skfacl-pursuit-game --example template -- case3 [OUT.toml]
//! ```
//! Without `OUT.toml` the template is printed.

use skfacl_pursuit_game::Scenario;

fn main() -> Result<(), skfacl_pursuit_game::Error> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "case1".into());
    let scenario = Scenario::preset(&name)?;
    match args.next() {
        Some(path) => {
            scenario.save(&path)?;
            println!("wrote {path}");
        }
        None => print!("{}", scenario.to_toml()?),
    }
    Ok(())
}
