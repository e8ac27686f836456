use acs3d_engine::*;
use std::time::Instant;
fn main() {
    for name in ["paper-spheres", "paper-seabed", "book-case"] {
        let t = Instant::now();
        let sc = builtin(name).unwrap().build().unwrap();
        let opt = sc.optimum().map(|p| p.cost);
        let mut area = 0usize;
        let mut n = 0usize;
        for a in 0..sc.segments() {
            for s in 0..sc.slots() {
                if sc.is_active(a, s) {
                    area += sc.forward_window(a, s).area();
                    n += 1;
                }
            }
        }
        println!(
            "{name}: build {:?} optimum {:?} mean window {}",
            t.elapsed(),
            opt,
            area as f64 / n as f64
        );
        for v in ["basic", "improved", "improved-literal", "book"] {
            let alg = Algorithm::preset(v).unwrap();
            let t = Instant::now();
            match run(&sc, &alg, &ColonyParams::default(), 1) {
                Ok(r) => println!(
                    "  {v}: best {:?} it {:?} gap {:?} dead {} time {:?} ns/cand {:.2}",
                    r.best.as_ref().map(|b| b.cost),
                    r.best_iteration,
                    r.gap(),
                    r.dead_ants,
                    t.elapsed(),
                    t.elapsed().as_nanos() as f64 / r.candidates_weighed as f64
                ),
                Err(e) => println!("  {v}: {e}"),
            }
        }
    }
}
