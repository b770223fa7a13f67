use std::time::Instant;
use surfbench::geom::implicit::Implicit;
fn main() {
    let h = Implicit::Heart;
    let o = [0.3123, -2.71, 0.4411];
    let d = [0.1, 0.95, -0.05];
    let t0 = Instant::now();
    let mut p = None;
    for _ in 0..100 {
        p = h.line_poly_int(o, d);
    }
    println!("compose {:?}", t0.elapsed() / 100);
    let (p, _) = p.unwrap();
    let t0 = Instant::now();
    let mut r = vec![];
    for _ in 0..100 {
        r = surfbench::numeric::certified::real_roots_int(&p, 0.0, f64::INFINITY).unwrap();
    }
    println!("roots {:?} {:?}", t0.elapsed() / 100, r);
}
