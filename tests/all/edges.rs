//! Every numeric field of a case at the edges of f64 (±1e308, the smallest subnormal, −0 and
//! 0): each has a defined outcome, listed here and in cases/README.md ("Numbers at the
//! edges"), and none panics or hangs. R: refused at load (exit 2, the message names the
//! file, its line and the field, or says the surface leaves the range); A: accepted and every
//! check passes; F: accepted, and the report shows what fails (a finding, every failed row
//! saying why).

use crate::common;

const VALUES: [&str; 5] = ["1e308", "-1e308", "5e-324", "-0.0", "0.0"];

/// (name, with [rays], the case body with X for the value, the outcome per value, what a
/// refusal names).
const FIELDS: &[(&str, bool, &str, &str, &str)] = &[
    ("radius", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=X\n", "RRRRR", "`radius`"),
    ("center", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ncenter=[X,0.0,0.0]\n", "RRAAA", "center"),
    ("axes", true, "[[surface]]\nname=\"s\"\nkind=\"ellipsoid\"\naxes=[X,1.0,1.0]\n", "RRRRR", "axes"),
    ("major", true, "[[surface]]\nname=\"s\"\nkind=\"torus\"\nmajor=X\nminor=0.5\n", "RRRRR", "`major`"),
    ("minor", true, "[[surface]]\nname=\"s\"\nkind=\"torus\"\nmajor=1.0\nminor=X\n", "RRRRR", "`minor`"),
    ("slope", true, "[[surface]]\nname=\"s\"\nkind=\"cone\"\nslope=X\n", "RRRRR", "`slope`"),
    ("cyl-radius", true, "[[surface]]\nname=\"s\"\nkind=\"cylinder\"\nradius=X\n", "RRRRR", "`radius`"),
    ("k", true, "[[surface]]\nname=\"s\"\nkind=\"blend\"\nc1=[0.0,0.0,0.0]\nr1=1.0\nc2=[1.0,0.0,0.0]\nr2=1.0\nk=X\n", "RRRRR", "`k`"),
    ("r1", true, "[[surface]]\nname=\"s\"\nkind=\"blend\"\nc1=[0.0,0.0,0.0]\nr1=X\nc2=[1.0,0.0,0.0]\nr2=1.0\nk=0.1\n", "RRRRR", "`r1`"),
    ("c1", true, "[[surface]]\nname=\"s\"\nkind=\"blend\"\nc1=[X,0.0,0.0]\nr1=1.0\nc2=[1.0,0.0,0.0]\nr2=1.0\nk=0.1\n", "RRAAA", "c1"),
    ("pitch", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cylinder\"\ncurve={kind=\"helix\", r=1.0, pitch=X}\nv=[0.0,0.0,1.0]\n", "RRAAA", "`pitch`"),
    ("helix-r", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cylinder\"\ncurve={kind=\"helix\", r=X, pitch=0.2}\nv=[0.0,0.0,1.0]\n", "RRRRR", "`r`"),
    ("ellipse-a", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cylinder\"\ncurve={kind=\"ellipse\", a=[X,0.0,0.0], b=[0.0,1.0,0.0]}\nv=[0.0,0.0,1.0]\n", "RRRRR", "`a`"),
    ("curve-coeffs", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cylinder\"\ncurve={kind=\"poly\", coeffs=[[0.0,0.0,0.0],[X,0.0,0.0],[0.0,1.0,0.0]]}\nv=[0.0,0.0,1.0]\n", "RRAAA", "coeffs"),
    ("v", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cylinder\"\ncurve={kind=\"ellipse\", a=[1.0,0.0,0.0], b=[0.0,1.0,0.0]}\nv=[X,0.0,1.0]\n", "RRAAA", "`v`"),
    ("apex", false, "[[surface]]\nname=\"s\"\nkind=\"generalized-cone\"\ncurve={kind=\"ellipse\", a=[1.0,0.0,0.0], b=[0.0,1.0,0.0]}\napex=[X,0.0,1.0]\n", "RRAAA", "apex"),
    ("ctrl", false, "[[surface]]\nname=\"s\"\nkind=\"bezier\"\nctrl=[[[0.0,0.0,0.0],[1.0,0.0,0.0],[2.0,0.0,0.0],[3.0,0.0,0.0]],[[0.0,1.0,0.0],[1.0,1.0,1.0],[2.0,1.0,1.0],[3.0,1.0,0.0]],[[0.0,2.0,0.0],[1.0,2.0,1.0],[2.0,2.0,X],[3.0,2.0,0.0]],[[0.0,3.0,0.0],[1.0,3.0,0.0],[2.0,3.0,0.0],[3.0,3.0,0.0]]]\n", "RRAAA", "ctrl"),
    ("normal", true, "[[surface]]\nname=\"s\"\nkind=\"plane\"\nnormal=[X,0.0,1.0]\n", "AAAAA", "normal"),
    ("offset", true, "[[surface]]\nname=\"s\"\nkind=\"plane\"\nnormal=[0.0,0.0,1.0]\noffset=X\n", "RRAAA", "offset"),
    ("quadric-coeffs", true, "[[surface]]\nname=\"s\"\nkind=\"quadric\"\ncoeffs=[X,1.0,1.0,0.0,0.0,0.0,0.0,0.0,0.0,-1.0]\n", "FFAAA", "coeffs"),
    ("deform-scale", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ndeform={steps=[{scale=[X,1.0,1.0]}]}\n", "RRRRR", "deform"),
    ("deform-translate", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ndeform={steps=[{translate=[X,0.0,0.0]}]}\n", "RRAAA", "deform"),
    ("deform-shear", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ndeform={steps=[{shear={from=\"x\", to=\"z\", k=X}}]}\n", "RRAAA", "deform"),
    ("deform-degrees", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ndeform={steps=[{rotate={axis=[0.0,0.0,1.0], degrees=X}}]}\n", "AAAAA", "deform"),
    ("deform-matrix", true, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\ndeform={matrix=[[X,0.0,0.0,0.0],[0.0,1.0,0.0,0.0],[0.0,0.0,1.0,0.0],[0.0,0.0,0.0,1.0]]}\n", "RRRRR", "deform"),
    ("origin", false, "[rays]\nexplicit=[{origin=[X,0.0,5.0], dir=[0.0,0.0,-1.0]}]\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "FFAAA", "origin"),
    ("dir", false, "[rays]\nexplicit=[{origin=[0.0,0.0,5.0], dir=[X,0.0,-1.0]}]\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "FFAAA", "dir"),
    // A range no ray can reach (t_min = 1e308; t_max ≤ 5e-324 from three radii out) is
    // vacuous: its classes fail, never pass.
    ("t_min", false, "[rays]\nrandom=2\nt_min=X\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "FAAAA", "t_min"),
    ("t_max", false, "[rays]\nrandom=2\nt_max=X\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "ARFFF", "t_max"),
    ("eye", false, "[image]\nsize=8\ncameras=[{name=\"c\", eye=[X,-5.0,0.0], look_at=[0.0,0.0,0.0], fov=40.0}]\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "AAAAA", "eye"),
    ("fov", false, "[image]\nsize=8\ncameras=[{name=\"c\", eye=[0.0,-5.0,0.0], look_at=[0.0,0.0,0.0], fov=X}]\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "RRARR", "`fov`"),
    ("tolerance", false, "[tolerances]\nresidual=X\n[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "ARAAA", "`residual`"),
    ("sample_box", false, "SB[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\n", "RRRRR", "`sample_box`"),
    ("points", false, "[[surface]]\nname=\"s\"\nkind=\"sphere\"\nradius=1.0\npoints=[[X,0.0,0.0]]\n", "RRRRR", "points[0]"),
];

const HEAD: &str =
    "name = \"edge\"\nsamples = 2\nformulas = [\"2.1\", \"2.2\", \"3.1\", \"3.2\", \"4.1b\", \"4.3\"]\nmethods = [\"autodiff\"]\n";

#[test]
fn every_numeric_field_at_the_f64_edges_has_a_defined_outcome() {
    let d = common::tmpdir("edges");
    let mut wrong = vec![];
    for (name, rays, body, outcomes, names) in FIELDS {
        for (v, want) in VALUES.iter().zip(outcomes.chars()) {
            let mut text = HEAD.to_string();
            if *rays {
                text.push_str("[rays]\nrandom = 2\n");
            }
            text.push_str(&body.replace("SB", "sample_box = X\n").replace('X', v));
            let case = common::write_case(&d, "c.toml", &text);
            let out = d.join(format!("o-{name}-{v}"));
            let (code, _, err) = common::run_bounded(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"], 60);
            let got = match code {
                Some(0) => 'A',
                Some(1) => 'F',
                Some(2) => 'R',
                c => panic!("{name} = {v}: exit {c:?}: {err}"),
            };
            assert!(!err.contains("panicked"), "{name} = {v}: {err}");
            if got != want {
                wrong.push(format!("{name} = {v}: {got}, listed {want}: {}", err.lines().next().unwrap_or("")));
                continue;
            }
            match got {
                'R' => {
                    let first = err.lines().next().unwrap_or("");
                    assert!(first.contains("c.toml:"), "{name} = {v}: no line: {first}");
                    assert!(
                        first.contains(names) || first.contains("bounding sphere") || first.contains("leaves the f64 range"),
                        "{name} = {v}: `{names}` not named: {first}"
                    );
                }
                'F' => {
                    let mut rd = csv::Reader::from_path(out.join("checks.csv")).unwrap();
                    let h = rd.headers().unwrap().clone();
                    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
                    let (p, e, val) = (col("pass"), col("error"), col("value"));
                    let mut failed = 0;
                    for r in rd.records().map(Result::unwrap) {
                        assert_ne!(&r[e], "NaN", "{name} = {v}: a NaN error: {:?}", r);
                        if &r[p] == "false" {
                            failed += 1;
                            assert!(!r[val].is_empty(), "{name} = {v}: a failed row without a value: {:?}", r);
                        }
                    }
                    assert!(failed > 0, "{name} = {v}: exit 1 without a failed row");
                }
                _ => {}
            }
        }
    }
    assert!(wrong.is_empty(), "outcomes differ from the list:\n{}", wrong.join("\n"));
}
