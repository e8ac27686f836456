use acs3d_engine::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sc = builtin(&args[1]).unwrap().build().unwrap();
    let alg = Algorithm::preset(&args[2]).unwrap();
    let n: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(5);
    let t = std::time::Instant::now();
    let mut c = 0;
    for seed in 0..n {
        c += run(&sc, &alg, &ColonyParams::default(), seed)
            .unwrap()
            .candidates_weighed;
    }
    println!(
        "{:?} per run, {:.2} ns/cand",
        t.elapsed() / n as u32,
        t.elapsed().as_nanos() as f64 / c as f64
    );
}
