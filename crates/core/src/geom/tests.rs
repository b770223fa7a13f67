//! Tests of the geometry that compare it across files: hand-derived derivatives against
//! autodiff, exact compositions, parametrizations against their implicit forms.

mod implicit {
    #[allow(unused_imports)]
    use crate::geom::affine::Affine;
    use crate::geom::derivative::implicit_autodiff;
    use crate::geom::implicit::*;
    #[allow(unused_imports)]
    use crate::geom::procedural::Blend;
    #[allow(unused_imports)]
    use nalgebra::{Matrix3, Matrix4, Vector3};
    #[allow(unused_imports)]
    use num_rational::BigRational;
    #[allow(unused_imports)]
    use std::f64::consts::TAU;

    #[test]
    fn ellipsoid_line_quadratic_is_exact() {
        // Ellipsoid x²/4 + y² + z² = 1 as the unit sphere under diag(2,1,1), along the
        // x axis from (−3, 0, 0): F(L(t)) = (t − 3)²/4 − 1 → t = 1 and t = 5, exactly.
        let e = Implicit::Deformed {
            base: Box::new(Implicit::Sphere { center: [0.0; 3], r: 1.0 }),
            map: Affine::scale([2.0, 1.0, 1.0]).unwrap(),
        };
        let g = e.line_poly_exact([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap();
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        assert_eq!(g.c, vec![q(5, 4), q(-3, 2), q(1, 4)]);
        assert!(g.eval(&q(1, 1)) == q(0, 1) && g.eval(&q(5, 1)) == q(0, 1));
    }

    fn all_surfaces() -> Vec<(Implicit, Vector3<f64>)> {
        let m = Affine::scale([2.0, 0.5, 1.5])
            .unwrap()
            .then(&Affine::shear(0, 1, 0.3).unwrap())
            .unwrap()
            .then(&Affine::translate([0.2, -0.1, 0.4]).unwrap())
            .unwrap();
        let mut q = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 2.0, -0.5, -1.0));
        q[(0, 1)] = 0.3;
        q[(1, 0)] = 0.3;
        q[(2, 3)] = 0.2;
        q[(3, 2)] = 0.2;
        let p = Vector3::new(0.31, -0.47, 0.83);
        vec![
            (Implicit::Plane { n: [1.0, -2.0, 0.5], d: 0.3 }, p),
            (Implicit::Sphere { center: [0.1, 0.2, -0.3], r: 1.5 }, p),
            (Implicit::Cylinder { r: 0.7 }, p),
            (Implicit::Cone { k: 0.6 }, p),
            (Implicit::Torus { major: 1.0, minor: 0.3 }, p),
            (Implicit::Quadric { q }, p),
            (Implicit::CubicXyz, p),
            (Implicit::Heart, p),
            (Implicit::Deformed { base: Box::new(Implicit::Torus { major: 1.0, minor: 0.3 }), map: m }, p),
            (Implicit::Blend(Blend::two_spheres([-0.5, 0.0, 0.0], 0.6, [0.5, 0.1, 0.0], 0.5, 0.2)), p),
        ]
    }

    #[test]
    fn analytic_derivatives_match_autodiff() {
        for (s, p) in all_surfaces() {
            let (f, g, h) = implicit_autodiff(&s, &p);
            assert!((f - s.value(&p)).abs() <= 1e-14 * (1.0 + f.abs()), "{}", s.kind());
            let ga = s.grad_analytic(&p);
            let ha = s.hess_analytic(&p);
            assert!((ga - g).norm() <= 1e-13 * (1.0 + g.norm()), "{} grad {ga:?} vs {g:?}", s.kind());
            assert!((ha - h).norm() <= 1e-12 * (1.0 + h.norm()), "{} hess {ha:?} vs {h:?}", s.kind());
        }
    }

    #[test]
    fn line_poly_is_exact_for_offset_centres() {
        // |c|² − R² rounds in f64 (ε|c|² ≫ R² here); the exact composition must not.
        use crate::numeric::poly::Coeff;
        let (c, r) = ([0.0, 0.023584140361253645, 0.009530257318279528], 1.135223231027093e-6);
        let s = Implicit::Sphere { center: c, r };
        let o = [0.0, 0.023584140361253645, 0.009529122095048411];
        let p = s.line_poly_exact(o, [0.0, 0.0, -1.0]).unwrap();
        let q = |x: f64| BigRational::from_f64(x);
        let exact = (0..3).fold(-(q(r) * q(r)), |acc, i| acc + (q(o[i]) - q(c[i])) * (q(o[i]) - q(c[i])));
        assert_eq!(p.c[0], exact);
        // The f64 polynomial's constant term differs: that rounding once made a spawned ray
        // (property test `spawned_rays_do_not_self_hit`) "hit" its own sphere.
        let rounded_poly = s.poly().unwrap().to_rational();
        let pw = |x: f64, n: u32| (0..n).fold(q(1.0), |acc, _| acc * q(x));
        let old = rounded_poly.terms.iter().fold(q(0.0), |acc, (e, k)| acc + k.clone() * pw(o[0], e[0]) * pw(o[1], e[1]) * pw(o[2], e[2]));
        assert_ne!(old, exact);
    }

    #[test]
    fn poly_matches_eval() {
        for (s, p) in all_surfaces() {
            if let Some(poly) = s.poly() {
                let a = poly.eval([p[0], p[1], p[2]]);
                let b = s.value(&p);
                assert!((a - b).abs() <= 1e-13 * (1.0 + b.abs()), "{}: {a} vs {b}", s.kind());
            } else {
                assert_eq!(s.kind(), "blend");
            }
        }
        assert_eq!(Implicit::Heart.poly().unwrap().degree(), 6);
        // The exact rational polynomial agrees with the f64 one at a point.
        for (s, p) in all_surfaces() {
            if let Some(e) = s.poly_exact() {
                use num_traits::ToPrimitive;
                let q = |x: f64| BigRational::from_float(x).unwrap();
                let v = e.substitute(&[q(p[0]), q(p[1]), q(p[2])], |c| c.clone()).to_f64().unwrap();
                let b = s.value(&p);
                assert!((v - b).abs() <= 1e-12 * (1.0 + b.abs()), "{}: {v} vs {b}", s.kind());
            }
        }
        assert_eq!(Implicit::Torus { major: 2.0, minor: 1.0 }.poly().unwrap().degree(), 4);
    }
}

mod parametric {
    #[allow(unused_imports)]
    use crate::geom::affine::Affine;
    use crate::geom::derivative::parametric_autodiff;
    use crate::geom::parametric::*;
    #[allow(unused_imports)]
    use crate::geom::procedural::Blend;
    #[allow(unused_imports)]
    use nalgebra::{Matrix3, Matrix4, Vector3};
    #[allow(unused_imports)]
    use num_rational::BigRational;
    #[allow(unused_imports)]
    use std::f64::consts::TAU;

    pub(crate) fn samples() -> Vec<Parametric> {
        let circle = Curve::Ellipse { center: [0.1, 0.0, 0.2], a: [1.0, 0.0, 0.0], b: [0.0, 0.7, 0.0] };
        let poly = Curve::Poly { coeffs: vec![[0.0, 0.0, 1.0], [1.0, 0.5, 0.0], [0.2, -0.3, 0.4], [0.0, 0.1, 0.3]] };
        let mut ctrl = [[[0.0; 3]; 4]; 4];
        for (i, row) in ctrl.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                *c = [i as f64, j as f64, ((i * 3 + j * 5) % 4) as f64 * 0.3];
            }
        }
        let m = Affine::scale([2.0, 1.0, 0.5]).unwrap().then(&Affine::shear(1, 2, 0.4).unwrap()).unwrap();
        vec![
            Parametric::RationalSphere { r: 1.7 },
            Parametric::Torus { major: 2.0, minor: 0.5 },
            Parametric::Cylinder { curve: circle.clone(), v: [0.1, 0.2, 1.0] },
            Parametric::Cone { curve: circle.clone(), apex: [0.0, 0.3, 2.0] },
            Parametric::Ruled { u1: poly, u2: Curve::Helix { r: 0.8, pitch: 0.3 } },
            Parametric::Bezier { ctrl },
            Parametric::Deformed { base: Box::new(Parametric::Torus { major: 2.0, minor: 0.5 }), map: m },
        ]
    }

    #[test]
    fn analytic_jets_match_autodiff() {
        for s in samples() {
            for &(u, v) in &[(0.3, 0.4), (0.71, 0.12), (-0.5, 0.8)] {
                let a = s.jet_analytic(u, v);
                let d = parametric_autodiff(&s, [u, v]);
                let pairs = [(a.p, d.p), (a.ps, d.ps), (a.pt, d.pt), (a.pss, d.pss), (a.pst, d.pst), (a.ptt, d.ptt)];
                for (k, (x, y)) in pairs.iter().enumerate() {
                    assert!((x - y).norm() <= 1e-13 * (1.0 + y.norm()), "{} part {k}: {x:?} vs {y:?}", s.kind());
                }
            }
        }
    }

    #[test]
    fn rational_sphere_lies_on_sphere() {
        let s = Parametric::RationalSphere { r: 3.0 };
        for &(u, v) in &[(0.0, 0.0), (1.0, -2.0), (0.3, 0.9)] {
            assert!((s.point(u, v).norm() - 3.0).abs() < 1e-14);
        }
    }
}
