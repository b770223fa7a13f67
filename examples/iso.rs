use surfbench::checks::embree::oracle::{trace, Mesh};
fn main() {
    let c = surfbench::spec::load(std::path::Path::new("cases/embree/shapes.toml")).unwrap();
    let m = c
        .surfaces
        .iter()
        .find(|m| m.name == "embree-ellipsoid-sheared")
        .unwrap();
    println!("bound {:?}", m.bound);
    let imp = m.implicit.as_ref().unwrap();
    // extent check: max |F<0 point - center| over a grid
    let (cx, r) = (nalgebra::Vector3::from(m.bound.0), m.bound.1);
    let mut far: f64 = 0.0;
    let n = 60;
    for i in 0..=n {
        for j in 0..=n {
            for k in 0..=n {
                let p = cx
                    + nalgebra::Vector3::new(i as f64, j as f64, k as f64) * (6.0 * r / n as f64)
                    - nalgebra::Vector3::repeat(3.0 * r);
                if imp.value(&p) < 0.0 {
                    far = far.max((p - cx).norm());
                }
            }
        }
    }
    println!("max inside distance from bound centre {far}, bound radius {r}");
    let mesh = Mesh::isosurface(&|p| imp.value(p), m.bound.0, m.bound.1 * 1.05, 64);
    let _ = trace(&mesh, &[]);
}
