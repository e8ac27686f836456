//! Prints, per built-in scenario, the mean window, allowed-set and exception sizes per source node.
//!
//! `cargo run --release -p acs3d-engine --example allowed_sets`
use acs3d_engine::{BUILTIN, EngineError, builtin};

fn main() -> Result<(), EngineError> {
    for (name, _) in BUILTIN {
        let sc = builtin(name)?.build()?;
        let (mut area, mut exceptions, mut allowed, mut sources) = (0usize, 0usize, 0usize, 0usize);
        for a in 0..sc.segments() {
            for s in (0..sc.slots()).filter(|&s| sc.is_active(a, s)) {
                area += sc.forward_window(a, s).area();
                exceptions += sc.forward_exceptions(a, s).map_or(0, <[u32]>::len);
                allowed += (0..sc.slots()).filter(|&t| sc.allowed(a, s, t)).count();
                sources += 1;
            }
        }
        let n = sources as f64;
        println!(
            "{name}: {sources} source nodes; per source: window {:.1}, allowed {:.1}, blocked inside the window {:.1}",
            area as f64 / n,
            allowed as f64 / n,
            exceptions as f64 / n
        );
    }
    Ok(())
}
