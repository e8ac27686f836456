//! Prints a digest of every built graph (active nodes, windows, masks, exceptions in both
//! directions) and the optimum's cost bits, for built-in scenarios and synthetic seabeds: a build
//! that is made faster must print the same lines.
//!
//! `cargo run --release -p acs3d-engine --example graph_digest -- [PLANES LATERAL LEVELS]`
use acs3d_engine::relief::Relief;
use acs3d_engine::{BUILTIN, ScenarioSpec, SeabedSpec, VehicleLimits, builtin, model::Scenario};

/// FNV-1a over the bytes fed to it.
struct Digest(u64);

impl Digest {
    fn feed(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn feed_u32(&mut self, v: u32) {
        self.feed(&v.to_le_bytes());
    }
}

fn digest(sc: &Scenario) -> (u64, u64) {
    let (mut forward, mut backward) =
        (Digest(0xcbf2_9ce4_8422_2325), Digest(0xcbf2_9ce4_8422_2325));
    for a in 0..sc.segments() {
        for s in 0..sc.slots() {
            forward.feed(&[u8::from(sc.is_active(a, s))]);
            for (d, w, mask, exceptions) in [
                (
                    &mut forward,
                    sc.forward_window(a, s),
                    sc.forward_mask(a, s),
                    sc.forward_exceptions(a, s),
                ),
                (
                    &mut backward,
                    sc.backward_window(a, s),
                    sc.backward_mask(a, s),
                    sc.backward_exceptions(a, s),
                ),
            ] {
                for v in [w.i0, w.i1, w.k0, w.k1] {
                    d.feed(&v.to_le_bytes());
                }
                d.feed(mask);
                match exceptions {
                    None => d.feed(&[0xff]),
                    Some(e) => {
                        d.feed_u32(e.len() as u32);
                        e.iter().for_each(|&x| d.feed_u32(x));
                    }
                }
            }
        }
    }
    (forward.0, backward.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<usize>())
        .collect::<Result<_, _>>()?;
    let (p, l, v) = match args[..] {
        [p, l, v] => (p, l, v),
        _ => (61, 61, 31),
    };
    let limits = |h: f64, pitch: f64| VehicleLimits {
        max_heading_deg: (h > 0.0).then_some(h),
        max_pitch_deg: (pitch > 0.0).then_some(pitch),
        max_turn_deg: None,
    };
    let mut specs: Vec<ScenarioSpec> = Vec::new();
    for (name, _) in BUILTIN {
        specs.push(builtin(name)?);
    }
    for (h, pitch) in [
        (45.0, 30.0),
        (45.0, 10.0),
        (60.0, 0.0),
        (0.0, 20.0),
        (80.0, 45.0),
    ] {
        specs.push(ScenarioSpec::Seabed(SeabedSpec::synthetic(
            p,
            l,
            v,
            limits(h, pitch),
        )));
        specs.push(ScenarioSpec::Seabed(SeabedSpec::synthetic_relief(
            p,
            l,
            v,
            Relief::Ridges { seed: 1 },
            limits(h, pitch),
        )));
    }
    for spec in specs {
        let sc = spec.build()?;
        let (f, b) = digest(&sc);
        println!(
            "{}: forward {f:016x} backward {b:016x} area {} / {} optimum {:?}",
            sc.name(),
            sc.forward_area(),
            sc.backward_area(),
            sc.optimum().map(|o| o.cost.to_bits())
        );
    }
    Ok(())
}
