//! Times runs of one variant by CPU time (from /proc/self/schedstat), not wall time.
use acs3d_engine::*;
fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sc = builtin(&args[1]).unwrap().build().unwrap();
    let alg = Algorithm::preset(&args[2]).unwrap();
    let n: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(5);
    let t = cpu_ns();
    let mut c = 0;
    for seed in 0..n {
        c += run(&sc, &alg, &ColonyParams::default(), seed)
            .unwrap()
            .candidates_weighed;
    }
    let el = cpu_ns() - t;
    println!(
        "{:.1} ms CPU per run, {:.2} ns/cand",
        el as f64 / n as f64 / 1e6,
        el as f64 / c as f64
    );
}
