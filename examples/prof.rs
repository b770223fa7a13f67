use std::time::Instant;
use surfbench::implicit::Implicit;
fn main() {
    let h = Implicit::Heart;
    let o = [0.3123, -2.71, 0.4411]; let d = [0.1, 0.95, -0.05];
    let t0 = Instant::now();
    let mut p = None;
    for _ in 0..10 { p = h.line_poly_exact(o, d); }
    println!("compose {:?}", t0.elapsed()/10);
    let p = p.unwrap();
    let t0 = Instant::now();
    for _ in 0..10 { let _ = surfbench::certified::square_free(&p); }
    println!("squarefree {:?}", t0.elapsed()/10);
    let t0 = Instant::now();
    let mut r = vec![];
    for _ in 0..10 { r = surfbench::certified::real_roots(&p, 0.0, f64::INFINITY).unwrap(); }
    println!("roots {:?} {:?}", t0.elapsed()/10, r);
    println!("coeff bits {:?}", p.c.iter().map(|c| c.numer().bits()+c.denom().bits()).collect::<Vec<_>>());
}
