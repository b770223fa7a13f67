//! Property tests of the lecture's formulas (proptest, fixed seed printed on failure).
//! Set SURFBENCH_PROPTEST_SEED to reproduce or vary a run; PROPTEST_CASES to change the count.

use crate::common;
use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;

fn seed() -> u64 {
    common::proptest_seed(0x5eed_2026)
}

fn config(cases: u32) -> Config {
    common::proptest_config(cases, 0x5eed_2026)
}
use surfbench::geom::affine::Affine;
use surfbench::geom::closed::ClosedForm;
use surfbench::geom::curvature::{h_implicit_std, k_implicit_std};
use surfbench::geom::derivative::{implicit_autodiff, parametric_autodiff};
use surfbench::geom::implicit::Implicit;
use surfbench::geom::parametric::{Curve, Parametric};
use surfbench::tolerance;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// |cos| of the angle between two vectors.
fn cosine(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a.dot(b) / (a.norm() * b.norm())).abs()
}

fn ring_torus() -> impl Strategy<Value = (f64, f64)> {
    (0.5f64..4.0, 0.05f64..0.9).prop_map(|(big, frac)| (big, big * frac))
}

fn st() -> impl Strategy<Value = (f64, f64)> {
    (0.0f64..std::f64::consts::TAU, 0.0f64..std::f64::consts::TAU)
}

fn rigid() -> impl Strategy<Value = Affine> {
    (prop::array::uniform3(-1.0f64..1.0), -3.0f64..3.0, prop::array::uniform3(-5.0f64..5.0))
        .prop_filter("axis must be non-zero", |(a, _, _)| Vector3::from(*a).norm() > 1e-3)
        .prop_map(|(axis, ang, w)| Affine::rotate(axis, ang).unwrap().then(&Affine::translate(w).unwrap()).unwrap())
}

/// A random affine map with condition number at most ~1e3.
fn general_map() -> impl Strategy<Value = Affine> {
    (prop::array::uniform9(-2.0f64..2.0), prop::array::uniform3(-3.0f64..3.0)).prop_filter_map("well conditioned", |(u, w)| {
        let mut m = Matrix4::identity();
        for i in 0..3 {
            for j in 0..3 {
                m[(i, j)] = u[3 * i + j];
            }
            m[(3, i)] = w[i];
        }
        Affine::new(m).ok().filter(|a| a.condition < 1e3)
    })
}

fn parametric_surface() -> impl Strategy<Value = Parametric> {
    prop_oneof![
        ring_torus().prop_map(|(major, minor)| Parametric::Torus { major, minor }),
        (0.1f64..10.0).prop_map(|r| Parametric::RationalSphere { r }),
        (prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-1.0f64..1.0), prop::array::uniform3(-1.0f64..1.0))
            .prop_map(|(a, b, v)| Parametric::Cylinder { curve: Curve::Ellipse { center: [0.0; 3], a, b }, v }),
        prop::array::uniform4(prop::array::uniform4(prop::array::uniform3(-2.0f64..2.0))).prop_map(|ctrl| Parametric::Bezier { ctrl }),
    ]
}

proptest! {
    #![proptest_config(config(256))]

    /// (2.2): N = P_s × P_t is perpendicular to both tangents.
    #[test]
    fn normal_is_perpendicular_to_tangents(s in parametric_surface(), u in 0.05f64..0.95, v in 0.05f64..0.95) {
        let [[s0, s1], [t0, t1]] = s.domain();
        let j = s.jet_analytic(s0 + u * (s1 - s0), t0 + v * (t1 - t0));
        let n = j.ps.cross(&j.pt);
        prop_assume!(n.norm() > 1e-6 * j.ps.norm() * j.pt.norm());
        let tol = tolerance::NORMAL_EXACT.value;
        prop_assert!(cosine(&n, &j.ps) <= tol && cosine(&n, &j.pt) <= tol, "seed {}: {:?}", seed(), s.kind());
    }

    /// (2.1): ∇F of the implicit torus is perpendicular to the tangents of the parametric torus.
    #[test]
    fn gradient_is_perpendicular_to_tangents((big, r) in ring_torus(), (u, v) in st()) {
        let par = Parametric::Torus { major: big, minor: r };
        let imp = Implicit::Torus { major: big, minor: r };
        let j = par.jet_analytic(u, v);
        let g = imp.grad_analytic(&j.p);
        let tol = tolerance::NORMAL_EXACT.value;
        prop_assert!(cosine(&g, &j.ps) <= tol && cosine(&g, &j.pt) <= tol, "seed {}", seed());
    }

    /// §2.3: N_old·M_u⁻ᵀ is perpendicular to the deformed tangents v_old·M_u, for any M.
    #[test]
    fn deformed_normal_is_perpendicular_to_deformed_tangents((big, r) in ring_torus(), (u, v) in st(), m in general_map()) {
        let j = Parametric::Torus { major: big, minor: r }.jet_analytic(u, v);
        let n_old = Implicit::Torus { major: big, minor: r }.grad_analytic(&j.p);
        let n_new = m.normal(&n_old);
        let tol = tolerance::PER_CONDITION.value * m.condition;
        for t in [j.ps, j.pt] {
            prop_assert!(cosine(&n_new, &m.tangent(&t)) <= tol, "seed {}: cond {}", seed(), m.condition);
        }
    }

    /// §4: K and H are invariant under rigid motions (through F_new of (1.1)).
    #[test]
    fn curvature_is_invariant_under_rigid_motion((big, r) in ring_torus(), (u, v) in st(), m in rigid()) {
        let base = Implicit::Torus { major: big, minor: r };
        let p = Parametric::Torus { major: big, minor: r }.point(u, v);
        let moved = Implicit::Deformed { base: Box::new(base.clone()), map: m.clone() };
        let (_, g0, h0) = implicit_autodiff(&base, &p);
        let (_, g1, h1) = implicit_autodiff(&moved, &m.point(&p));
        let kmax = 1.0 / r;
        let tol = tolerance::PER_CONDITION.value * 10.0;
        prop_assert!((k_implicit_std(&g0, &h0) - k_implicit_std(&g1, &h1)).abs() <= tol * kmax * kmax, "seed {}", seed());
        prop_assert!((h_implicit_std(&g0, &h0) - h_implicit_std(&g1, &h1)).abs() <= tol * kmax, "seed {}", seed());
    }

    /// §4: under uniform scaling by s, K scales by 1/s² and |H| by 1/s.
    #[test]
    fn curvature_scales_under_uniform_scaling((big, r) in ring_torus(), (u, v) in st(), e in -2.0f64..2.0) {
        let sc = 10f64.powf(e);
        let base = Implicit::Torus { major: big, minor: r };
        let p = Parametric::Torus { major: big, minor: r }.point(u, v);
        let m = Affine::scale([sc; 3]).unwrap();
        let scaled = Implicit::Deformed { base: Box::new(base.clone()), map: m.clone() };
        let (_, g0, h0) = implicit_autodiff(&base, &p);
        let (_, g1, h1) = implicit_autodiff(&scaled, &m.point(&p));
        let kmax = 1.0 / r;
        let tol = tolerance::PER_CONDITION.value * 10.0;
        let (k0, k1) = (k_implicit_std(&g0, &h0), k_implicit_std(&g1, &h1));
        let (hh0, hh1) = (h_implicit_std(&g0, &h0), h_implicit_std(&g1, &h1));
        prop_assert!((k1 * sc * sc - k0).abs() <= tol * kmax * kmax, "seed {}: K {k0} vs {k1} at s = {sc}", seed());
        prop_assert!((hh1.abs() * sc - hh0.abs()).abs() <= tol * kmax, "seed {}: H {hh0} vs {hh1} at s = {sc}", seed());
    }

    /// §1.4: the blend's gradient never exceeds its Lipschitz bound, so sphere tracing is safe.
    #[test]
    fn blend_gradient_respects_the_lipschitz_bound(p in prop::array::uniform3(-3.0f64..3.0), k in 0.01f64..1.0) {
        let b = surfbench::geom::procedural::Blend::two_spheres([-0.6, 0.0, 0.0], 0.7, [0.6, 0.1, 0.0], 0.5, k);
        let g = b.grad_analytic(&Vector3::from(p));
        prop_assert!(g.norm() <= surfbench::geom::procedural::Blend::LIPSCHITZ * (1.0 + tolerance::NORMAL_EXACT.value), "seed {}: |grad| = {}", seed(), g.norm());
    }

    /// §4.3: the ellipsoid's K and H through the deformed sphere (1.1) equal the closed form.
    #[test]
    fn ellipsoid_through_deformed_sphere_matches_closed_form(a in 0.2f64..5.0, b in 0.2f64..5.0, c in 0.2f64..5.0, s in -3.0f64..3.0, t in -3.0f64..3.0) {
        let m = Affine::scale([a, b, c]).unwrap();
        let f_new = Implicit::Deformed { base: Box::new(Implicit::Sphere { center: [0.0; 3], r: 1.0 }), map: m.clone() };
        let s_new = Parametric::Deformed { base: Box::new(Parametric::RationalSphere { r: 1.0 }), map: m.clone() };
        let p = s_new.point(s, t);
        let r = ClosedForm::Ellipsoid { a, b, c }.reference(&p);
        let (_, g, h) = implicit_autodiff(&f_new, &p);
        let tol = tolerance::PER_CONDITION.value * m.condition;
        prop_assert!(rel(k_implicit_std(&g, &h), r.k) <= tol, "seed {}: K", seed());
        prop_assert!(rel(h_implicit_std(&g, &h), r.h_for(&(-g.normalize()))) <= tol, "seed {}: H", seed());
        // And through S_new (1.2) with (4.3), (4.4).
        let j = parametric_autodiff(&s_new, [s, t]);
        let n = j.ps.cross(&j.pt).normalize();
        prop_assert!(rel(surfbench::geom::curvature::k_43(&j), r.k) <= tol, "seed {}: K(4.3)", seed());
        prop_assert!(rel(surfbench::geom::curvature::h_44(&j), r.h_for(&n)) <= tol, "seed {}: H(4.4)", seed());
    }
}
