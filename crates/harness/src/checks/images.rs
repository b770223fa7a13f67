//! Error images (`[image]`): the intersection errors where a person sees them. One camera
//! ray per pixel; per method, each pixel is coloured by log10 of the relative t error of the
//! nearest hit against the certified reference (3.1), with missed and spurious hits in
//! their own colours; plus the reference hit shaded by its normal (2.1) and by K (4.1b
//! standard form) and H (4.4 implicit standard form).

use crate::geom::curvature::{h_implicit_std, k_implicit_std};
use crate::geom::surface::Model;
use crate::intersect::{intersect, Method, Ray, Target};
pub use crate::rows::image::Image;
use crate::spec::{Camera, ImageSpec};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Colours of the error images.
pub const MISSED: [u8; 3] = [255, 0, 255];
pub(crate) const SPURIOUS: [u8; 3] = [0, 0, 0];
pub(crate) const BACKGROUND: [u8; 3] = [255, 255, 255];
/// The log10 error range of the colour scale.
pub const LOG_RANGE: (f64, f64) = (-17.0, 0.0);

/// Blue → cyan → green → yellow → red for x in [0, 1].
pub fn ramp(x: f64) -> [u8; 3] {
    let x = x.clamp(0.0, 1.0);
    let stops = [[0.0, 0.0, 140.0], [0.0, 200.0, 255.0], [40.0, 200.0, 40.0], [255.0, 230.0, 0.0], [220.0, 0.0, 0.0]];
    let s = x * 4.0;
    let i = (s.floor() as usize).min(3);
    let f = s - i as f64;
    let c = |k: usize| (stops[i][k] * (1.0 - f) + stops[i + 1][k] * f).round() as u8;
    [c(0), c(1), c(2)]
}

/// The colour of a relative error.
pub fn error_colour(e: f64) -> [u8; 3] {
    let l = if e > 0.0 { e.log10() } else { LOG_RANGE.0 };
    ramp((l - LOG_RANGE.0) / (LOG_RANGE.1 - LOG_RANGE.0))
}

/// Signed value → blue (negative), white (0), red (positive), by v/(1 + |v|).
fn diverging(v: f64) -> [u8; 3] {
    let c = v / (1.0 + v.abs());
    let a = (255.0 * (1.0 - c.abs())).round() as u8;
    if c >= 0.0 {
        [255, a, a]
    } else {
        [a, a, 255]
    }
}

/// The camera ray through the centre of pixel (i, j) of an n × n image.
pub fn pixel_ray(c: &Camera, n: usize, i: usize, j: usize) -> Ray {
    let eye = Vector3::from(c.eye);
    let f = (Vector3::from(c.look_at) - eye).normalize();
    let r = f.cross(&Vector3::from(c.up)).normalize();
    let u = r.cross(&f);
    let t = (c.fov.to_radians() / 2.0).tan();
    let x = (2.0 * (i as f64 + 0.5) / n as f64 - 1.0) * t;
    let y = (1.0 - 2.0 * (j as f64 + 0.5) / n as f64) * t;
    Ray { origin: eye, dir: (f + r * x + u * y).normalize(), t_min: 0.0, t_max: f64::INFINITY }
}

/// What one pixel saw: the reference nearest hit (t, point) and each method's nearest t.
struct Pixel {
    reference: Option<f64>,
    found: Vec<Option<f64>>,
    /// What the certified reference did for this pixel's ray.
    tally: crate::solver::reference::Tally,
}

fn encode(w: usize, h: usize, rgb: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = vec![];
    {
        let mut e = png::Encoder::new(&mut out, w as u32, h as u32);
        e.set_color(png::ColorType::Rgb);
        e.set_depth(png::BitDepth::Eight);
        let mut w = e.write_header().map_err(|x| x.to_string())?;
        w.write_image_data(rgb).map_err(|x| x.to_string())?;
    }
    Ok(out)
}

/// Every image of one surface: per camera, one error image per method plus the normal, K
/// and H shadings. Also a count per method of missed and spurious pixels, for the titles;
/// and what the certified reference did for the pixels.
pub fn render(
    case: &str,
    surface: &str,
    m: &Model,
    spec: &ImageSpec,
    methods: &[Method],
) -> Result<(Vec<Image>, crate::solver::reference::Tally), String> {
    let mut used = crate::solver::reference::Tally::ZERO;
    let Some(imp) = m.implicit.as_ref() else {
        return Ok((vec![], used));
    };
    let target = Target::of(m);
    let n = spec.size;
    let mut out = vec![];
    for cam in &spec.cameras {
        let pixels: Vec<Pixel> = (0..n * n)
            .into_par_iter()
            .map(|ij| {
                let ray = pixel_ray(cam, n, ij % n, ij / n);
                // A ray that passes the bounding sphere (centre c, radius B) by more than
                // 1e-6·B cannot hit the surface: skip the certified reference there.
                let c = Vector3::from(m.bound.0);
                let f = c - ray.origin;
                let s = f.dot(&ray.dir).max(0.0) / ray.dir.norm_squared();
                let miss = (ray.at(s) - c).norm() > m.bound.1 * (1.0 + 1e-6);
                let (reference, tally) = crate::solver::reference::traced(|| {
                    if miss {
                        None
                    } else {
                        match crate::checks::ray_reference::reference(m, &ray) {
                            Some(Ok(r)) => r.roots.first().copied(),
                            _ => None,
                        }
                    }
                });
                let found = methods.iter().map(|x| intersect(target, &ray, x).ok().and_then(|h| h.first().map(|h| h.t))).collect();
                Pixel { reference, found, tally }
            })
            .collect();
        for p in &pixels {
            used += p.tally;
        }
        let stem = format!("{}-{}", surface, cam.name);
        for (k, x) in methods.iter().enumerate() {
            let (mut missed, mut spurious, mut worst) = (0, 0, 0.0f64);
            let rgb: Vec<u8> = pixels
                .iter()
                .flat_map(|p| match (p.reference, p.found[k]) {
                    (None, None) => BACKGROUND,
                    (Some(_), None) => {
                        missed += 1;
                        MISSED
                    }
                    (None, Some(_)) => {
                        spurious += 1;
                        SPURIOUS
                    }
                    (Some(t0), Some(t)) => {
                        let e = (t - t0).abs() / t0.abs().max(m.scale);
                        worst = worst.max(e);
                        error_colour(e)
                    }
                })
                .collect();
            out.push(Image {
                case: case.into(),
                surface: surface.to_string(),
                camera: cam.name.clone(),
                file: crate::rows::image::file_stem(&format!("{stem}-{}", x.name().replace([':', '/', '@'], "_"))),
                title: format!("{}, camera {}: {} — worst {worst:.1e}, {missed} missed, {spurious} spurious", surface, cam.name, x.name()),
                png: encode(n, n, &rgb)?,
            });
        }
        // Shadings of the reference hit: normal (2.1), K and H (length-scaled).
        let mut normal = vec![];
        let mut kk = vec![];
        let mut hh = vec![];
        for (ij, p) in pixels.iter().enumerate() {
            let Some(t) = p.reference else {
                for b in [&mut normal, &mut kk, &mut hh] {
                    b.extend(BACKGROUND);
                }
                continue;
            };
            let q = pixel_ray(cam, n, ij % n, ij / n).at(t);
            let (_, g, h) = crate::geom::derivative::implicit_autodiff(imp, &q);
            let nv = g.normalize();
            normal.extend(nv.iter().map(|c| (127.5 * (c + 1.0)).round() as u8));
            kk.extend(diverging(k_implicit_std(&g, &h) * m.scale * m.scale));
            hh.extend(diverging(h_implicit_std(&g, &h) * m.scale));
        }
        for (what, buf, note) in [
            ("normal", normal, "normal (2.1), RGB = (n + 1)/2"),
            ("K", kk, "Gaussian curvature K·L², blue < 0 < red"),
            ("H", hh, "mean curvature H·L, blue < 0 < red"),
        ] {
            out.push(Image {
                case: case.into(),
                surface: surface.to_string(),
                camera: cam.name.clone(),
                file: crate::rows::image::file_stem(&format!("{stem}-{what}")),
                title: format!("{}, camera {}: {note}", surface, cam.name),
                png: encode(n, n, &buf)?,
            });
        }
    }
    Ok((out, used))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_distinct_and_monotone_at_the_ends() {
        assert_eq!(ramp(0.0), [0, 0, 140]);
        assert_eq!(ramp(1.0), [220, 0, 0]);
        for i in 0..=100 {
            let c = ramp(i as f64 / 100.0);
            assert_ne!(c, MISSED);
            assert_ne!(c, SPURIOUS);
            assert_ne!(c, BACKGROUND);
        }
        assert_eq!(error_colour(0.0), ramp(0.0));
        assert_eq!(error_colour(1.0), ramp(1.0));
    }

    #[test]
    fn the_centre_pixel_looks_at_the_target() {
        let c = Camera { name: "c".into(), eye: [0.0, -5.0, 0.0], look_at: [0.0; 3], up: [0.0, 0.0, 1.0], fov: 30.0 };
        let r = pixel_ray(&c, 3, 1, 1);
        assert!((r.dir - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        // Top-left pixel points up and left.
        let tl = pixel_ray(&c, 3, 0, 0);
        assert!(tl.dir.z > 0.0 && tl.dir.x < 0.0);
    }
}
