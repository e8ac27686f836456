use acs3d_engine::*;
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let sc = builtin(&a[1]).unwrap().build().unwrap();
    let q0: f64 = a[2].parse().unwrap();
    let rho: f64 = a[3].parse().unwrap();
    let mu: f64 = a[4].parse().unwrap();
    let t: usize = a[5].parse().unwrap();
    let seeds: u64 = a.get(6).map(|s| s.parse().unwrap()).unwrap_or(15);
    let h = if a.get(7).map(|s| s.as_str()) == Some("goal") {
        Heuristic::Goal
    } else {
        Heuristic::Segment
    };
    let opt = sc.optimum().unwrap().cost;
    for v in ["basic", "improved", "improved-literal"] {
        let alg = Algorithm::preset(v).unwrap();
        let p = ColonyParams {
            q0,
            rho,
            mu,
            critical_t: t,
            heuristic: h,
            ..Default::default()
        };
        let bests: Vec<f64> = (1000..1000 + seeds)
            .map(|s| run(&sc, &alg, &p, s).unwrap().best.unwrap().cost)
            .collect();
        let hits: usize = bests.iter().filter(|&&b| b <= opt * 1.0000001).count();
        println!(
            "{v:>17}: median {:.4} gap {:.4} min {:.4} max {:.4} opt-hits {hits}/{seeds}",
            median(bests.clone()),
            median(bests.clone()) / opt - 1.0,
            bests.iter().cloned().fold(f64::INFINITY, f64::min),
            bests.iter().cloned().fold(0.0, f64::max)
        );
    }
}
