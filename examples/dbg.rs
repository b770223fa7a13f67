use twofloat::TwoFloat;
use num_traits::One;
fn main() {
    println!("{:?}", surfbench::affine::Affine::scale([1.0, 1.0, 1e-300]).map(|a| a.condition));
    let nine = <TwoFloat as num_traits::NumCast>::from(9.0f64).unwrap();
    let one = TwoFloat::one();
    let k = one / nine;
    println!("{:?} {} {}", k, k.hi(), k.lo());
    let t = TwoFloat::from(1.0) / TwoFloat::from(9.0);
    println!("{:?}", t);
}
