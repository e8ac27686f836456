use acs3d_engine::*;
fn main() {
    for name in ["paper-spheres", "paper-seabed", "book-case"] {
        let sc = builtin(name).unwrap().build().unwrap();
        let (mut area, mut exc, mut allowed, mut n) = (0usize, 0usize, 0usize, 0usize);
        for a in 0..sc.segments() {
            for s in 0..sc.slots() {
                if sc.is_active(a, s) {
                    area += sc.forward_window(a, s).area();
                    exc += sc.forward_exceptions(a, s).len();
                    allowed += (0..sc.slots()).filter(|&t| sc.allowed(a, s, t)).count();
                    n += 1;
                }
            }
        }
        let nf = n as f64;
        println!(
            "{name}: sources {n} window {:.1} allowed {:.1} exceptions {:.1}",
            area as f64 / nf,
            allowed as f64 / nf,
            exc as f64 / nf
        );
    }
}
