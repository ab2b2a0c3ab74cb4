//! Pixel reconstruction filters (pbrt's `PixelFilter`).
//!
//! Every filter of pbrt is separable, `f(x, y) = f_x(x) f_y(y)`, and so are
//! these: [`Filter::eval_x`] and [`Filter::eval_y`] are the two factors, and
//! the film evaluates them once per pixel column and row of a splat. As in
//! pbrt, `xwidth`/`ywidth` are the filter's *radius* (half-width) in pixels:
//! the support is `[-xwidth, xwidth] × [-ywidth, ywidth]`.
//!
//! | name | parameters (pbrt defaults) |
//! |---|---|
//! | `box` | xwidth 0.5, ywidth 0.5 |
//! | `triangle` | xwidth 2, ywidth 2 |
//! | `gaussian` | xwidth 2, ywidth 2, alpha 2 |
//! | `mitchell` | xwidth 2, ywidth 2, B 1/3, C 1/3 |
//! | `sinc` | xwidth 4, ywidth 4, tau 3 (Lanczos-windowed sinc; pbrt-v4's `lanczos`) |
//!
//! pbrt-v4 spells the radii `xradius`/`yradius` (accepted as synonyms) and
//! gives the Gaussian a standard deviation `sigma` (α = 1/(2σ²)); the
//! reader fills in pbrt-v4's defaults for pbrt-v4 files (Gaussian radius
//! 1.5, sigma 0.5).

mod r#box;
mod gaussian;
mod mitchell;
mod sinc;
mod triangle;

pub use r#box::BoxFilter;
pub use gaussian::GaussianFilter;
pub use mitchell::MitchellFilter;
pub use sinc::LanczosSincFilter;
pub use triangle::TriangleFilter;

use nyquist_scene::ParamError;
use nyquist_scene::info::{ComponentInfo, FloatParam, ParamDoc};
use nyquist_scene::scene_desc::NamedDesc;

/// A separable reconstruction filter.
pub trait Filter: Send + Sync + std::fmt::Debug {
    /// The registry name (`box`, `mitchell`, …).
    fn name(&self) -> &'static str;
    /// Radius (pbrt's xwidth, ywidth) in pixels.
    fn radius(&self) -> [f32; 2];
    /// The x factor at offset `x` from the pixel centre (0 outside the radius).
    fn eval_x(&self, x: f32) -> f32;
    /// The y factor at offset `y` from the pixel centre (0 outside the radius).
    fn eval_y(&self, y: f32) -> f32;
    /// True if the filter is a box of radius ½ (radius `[0.5, 0.5]`, weight
    /// 1 wherever |x| ≤ ½ and |y| ≤ ½): then the film puts a sample that
    /// lies inside a pixel (not on its edge) into that pixel with weight 1,
    /// without evaluating the filter — what the general splat computes.
    fn is_pixel_box(&self) -> bool {
        false
    }
    /// The filter's value at offset `p` = `eval_x(p[0]) * eval_y(p[1])`.
    fn evaluate(&self, p: [f32; 2]) -> f32 {
        self.eval_x(p[0]) * self.eval_y(p[1])
    }
    /// Replaces each x offset in `xs` by [`Filter::eval_x`] of it: the film
    /// asks for a sample's whole row of weights in one call (one dynamic
    /// call, and `eval_x` inlined into this loop, for each filter type).
    fn eval_x_in_place(&self, xs: &mut [f32]) {
        for x in xs {
            *x = self.eval_x(*x);
        }
    }
    /// [`Filter::eval_x_in_place`] for y offsets and [`Filter::eval_y`].
    fn eval_y_in_place(&self, ys: &mut [f32]) {
        for y in ys {
            *y = self.eval_y(*y);
        }
    }
}

/// `xwidth` with default `r`.
const fn xwidth(r: f32) -> FloatParam {
    FloatParam::new(
        "xwidth",
        r,
        "radius in x, in pixels (pbrt's xwidth; pbrt-v4: xradius)",
    )
}

/// `ywidth` with default `r`.
const fn ywidth(r: f32) -> FloatParam {
    FloatParam::new(
        "ywidth",
        r,
        "radius in y, in pixels (pbrt's ywidth; pbrt-v4: yradius)",
    )
}

/// The radii of each filter (pbrt's defaults).
const BOX_RADIUS: [FloatParam; 2] = [xwidth(0.5), ywidth(0.5)];
const TRIANGLE_RADIUS: [FloatParam; 2] = [xwidth(2.0), ywidth(2.0)];
const GAUSSIAN_RADIUS: [FloatParam; 2] = [xwidth(2.0), ywidth(2.0)];
const MITCHELL_RADIUS: [FloatParam; 2] = [xwidth(2.0), ywidth(2.0)];
const SINC_RADIUS: [FloatParam; 2] = [xwidth(4.0), ywidth(4.0)];
const ALPHA: FloatParam = FloatParam::new("alpha", 2.0, "falloff rate");
const B: FloatParam = FloatParam::new("B", 1.0 / 3.0, "blur parameter");
const C: FloatParam = FloatParam::new("C", 1.0 / 3.0, "ringing parameter");
const SIGMA: ParamDoc = ParamDoc::optional(
    "sigma",
    "float",
    "pbrt-v4: standard deviation; given, alpha = 1/(2 sigma^2) (alpha is then ignored)",
);
const TAU: FloatParam = FloatParam::new("tau", 3.0, "number of sinc lobes in the window");

static FILTER_INFOS: &[ComponentInfo] = &[
    ComponentInfo {
        name: "box",
        doc: "constant weight over the radius (one sample per pixel reproduces the sample)",
        params: &[BOX_RADIUS[0].decl(), BOX_RADIUS[1].decl()],
    },
    ComponentInfo {
        name: "triangle",
        doc: "tent: (xwidth - |x|)(ywidth - |y|)",
        params: &[TRIANGLE_RADIUS[0].decl(), TRIANGLE_RADIUS[1].decl()],
    },
    ComponentInfo {
        name: "gaussian",
        doc: "exp(-alpha x^2) - exp(-alpha xwidth^2), per axis",
        params: &[
            GAUSSIAN_RADIUS[0].decl(),
            GAUSSIAN_RADIUS[1].decl(),
            ALPHA.decl(),
            SIGMA,
        ],
    },
    ComponentInfo {
        name: "mitchell",
        doc: "Mitchell–Netravali cubic (B, C), stretched to the radius",
        params: &[
            MITCHELL_RADIUS[0].decl(),
            MITCHELL_RADIUS[1].decl(),
            B.decl(),
            C.decl(),
        ],
    },
    ComponentInfo {
        name: "sinc",
        doc: "sinc(x) windowed by the Lanczos window sinc(x / tau), zero beyond the radius",
        params: &[SINC_RADIUS[0].decl(), SINC_RADIUS[1].decl(), TAU.decl()],
    },
];

/// The filters [`create_filter`] knows, with their parameters.
pub fn filter_infos() -> &'static [ComponentInfo] {
    FILTER_INFOS
}

fn positive(desc: &NamedDesc, p: &FloatParam) -> Result<f32, ParamError> {
    let v = p.read(&desc.params)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(desc.params.error_at(
            p.name,
            format!(
                "filter \"{}\": \"{}\" must be a positive number, got {v}",
                desc.kind, p.name
            ),
        ));
    }
    Ok(v)
}

fn finite(desc: &NamedDesc, p: &FloatParam) -> Result<f32, ParamError> {
    let v = p.read(&desc.params)?;
    if !v.is_finite() {
        return Err(desc.params.error_at(
            p.name,
            format!(
                "filter \"{}\": \"{}\" must be finite, got {v}",
                desc.kind, p.name
            ),
        ));
    }
    Ok(v)
}

/// A filter's radii, checked against [`MAX_FILTER_RADIUS`].
/// pbrt-v4's names `xradius`/`yradius` are read in place of `xwidth`/`ywidth`
/// when given.
fn radius(desc: &NamedDesc, decl: &[FloatParam; 2]) -> Result<[f32; 2], ParamError> {
    let v4_names = ["xradius", "yradius"];
    let decl: [FloatParam; 2] = [0, 1].map(|i| {
        if desc.params.contains(v4_names[i]) {
            decl[i].with_name(v4_names[i])
        } else {
            decl[i]
        }
    });
    let r = [positive(desc, &decl[0])?, positive(desc, &decl[1])?];
    for (p, r) in decl.iter().zip(r) {
        if r > MAX_FILTER_RADIUS {
            return Err(desc.params.error_at(
                p.name,
                format!(
                    "filter radius \"{}\" {r} exceeds the limit of {MAX_FILTER_RADIUS} pixels",
                    p.name
                ),
            ));
        }
    }
    Ok(r)
}

/// Largest accepted filter radius in pixels (a larger one would make every
/// splat touch millions of pixels).
pub const MAX_FILTER_RADIUS: f32 = 64.0;

/// Creates the filter `desc.kind` from pbrt-named parameters; unknown
/// parameters and unknown filters are errors located at the directive.
pub fn create_filter(desc: &NamedDesc) -> Result<Box<dyn Filter>, ParamError> {
    let kind = if desc.kind == "lanczos" {
        "sinc"
    } else {
        desc.kind.as_str()
    };
    let info = filter_infos()
        .iter()
        .find(|i| i.name == kind)
        .ok_or_else(|| ParamError {
            loc: desc.loc.clone().or_else(|| desc.params.loc.clone()),
            message: nyquist_scene::info::unknown_component("filter", &desc.kind, filter_infos()),
        })?;
    let filter: Box<dyn Filter> = match info.name {
        "box" => Box::new(BoxFilter::new(radius(desc, &BOX_RADIUS)?)),
        "triangle" => Box::new(TriangleFilter::new(radius(desc, &TRIANGLE_RADIUS)?)),
        "gaussian" => {
            let alpha = if desc.params.contains(SIGMA.name) {
                desc.params.mark_used(ALPHA.name);
                let s = positive(desc, &FloatParam::new(SIGMA.name, 0.5, SIGMA.doc))?;
                1.0 / (2.0 * s * s)
            } else {
                positive(desc, &ALPHA)?
            };
            Box::new(GaussianFilter::new(radius(desc, &GAUSSIAN_RADIUS)?, alpha))
        }
        "mitchell" => Box::new(MitchellFilter::new(
            radius(desc, &MITCHELL_RADIUS)?,
            finite(desc, &B)?,
            finite(desc, &C)?,
        )),
        "sinc" => Box::new(LanczosSincFilter::new(
            radius(desc, &SINC_RADIUS)?,
            positive(desc, &TAU)?,
        )),
        _ => unreachable!("filter_infos and create_filter disagree"),
    };
    let mut known: Vec<&str> = info.params.iter().map(|p| p.name).collect();
    known.extend(["xradius", "yradius"]);
    desc.params
        .check_all_used(&format!("PixelFilter \"{}\"", desc.kind), &known)?;
    Ok(filter)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_scene::params::{ParamData, ParamSet};

    /// Mitchell and Netravali's cubic written out from B and C, term by
    /// term in the order `MitchellFilter::cubic` evaluates it.
    fn mitchell_by_definition(b: f32, c: f32, t: f32) -> f32 {
        let t = t.abs();
        let v = if t < 1.0 {
            (12.0 - 9.0 * b - 6.0 * c) * t * t * t
                + (-18.0 + 12.0 * b + 6.0 * c) * t * t
                + (6.0 - 2.0 * b)
        } else if t < 2.0 {
            (-b - 6.0 * c) * t * t * t
                + (6.0 * b + 30.0 * c) * t * t
                + (-12.0 * b - 48.0 * c) * t
                + (8.0 * b + 24.0 * c)
        } else {
            0.0
        };
        v / 6.0
    }

    #[test]
    fn mitchell_coefficients_computed_once_give_the_same_bits() {
        for (b, c) in [(1.0 / 3.0, 1.0 / 3.0), (0.0, 0.5), (1.0, 0.0), (0.2, 0.4)] {
            let f = MitchellFilter::new([2.0, 2.0], b, c);
            for i in 0..=40_000 {
                let t = -2.1 + 4.2 * i as f32 / 40_000.0;
                assert_eq!(
                    f.cubic(t).to_bits(),
                    mitchell_by_definition(b, c, t).to_bits(),
                    "B {b} C {c} t {t}"
                );
            }
            // Every offset the film asks for, through the in-place row.
            let mut xs: Vec<f32> = (0..400).map(|i| -2.0 + i as f32 / 100.0).collect();
            let expected: Vec<f32> = xs.iter().map(|&x| f.eval_x(x)).collect();
            f.eval_x_in_place(&mut xs);
            assert_eq!(xs, expected);
        }
    }

    /// Midpoint-rule integral of a 1D factor over its support.
    fn integral(f: &dyn Fn(f32) -> f32, r: f32) -> f64 {
        let n = 200_000;
        let h = 2.0 * r as f64 / n as f64;
        (0..n)
            .map(|i| f((-r as f64 + (i as f64 + 0.5) * h) as f32) as f64 * h)
            .sum()
    }

    fn make(kind: &str, params: ParamSet) -> Box<dyn Filter> {
        create_filter(&NamedDesc::new(kind).with_params(params)).unwrap()
    }

    #[test]
    fn defaults_are_pbrts() {
        assert_eq!(make("box", ParamSet::new()).radius(), [0.5, 0.5]);
        assert_eq!(make("triangle", ParamSet::new()).radius(), [2.0, 2.0]);
        assert_eq!(make("gaussian", ParamSet::new()).radius(), [2.0, 2.0]);
        assert_eq!(make("mitchell", ParamSet::new()).radius(), [2.0, 2.0]);
        assert_eq!(make("sinc", ParamSet::new()).radius(), [4.0, 4.0]);
    }

    #[test]
    fn mitchell_values_and_integral() {
        let f = make("mitchell", ParamSet::new());
        // (6 - 2B)/6 with B = 1/3 is 8/9 at the centre.
        assert!((f.eval_x(0.0) - 8.0 / 9.0).abs() < 1e-6);
        assert!((f.evaluate([0.0, 0.0]) - 64.0 / 81.0).abs() < 1e-6);
        // At |2x/r| = 1: (B + 6C)/6 ... k(1) = (1/6)(6 - 9B/... ) = B/6 + C ... check closed form:
        // k(1) = ((12-9B-6C) + (-18+12B+6C) + (6-2B))/6 = B/6 = 1/18.
        assert!((f.eval_x(1.0) - 1.0 / 18.0).abs() < 1e-6);
        assert_eq!(f.eval_x(2.0), 0.0);
        assert_eq!(f.eval_x(-2.5), 0.0);
        // The cubic integrates to 1 in its natural units [-2, 2]; stretched
        // to radius r it integrates to r/2 = 1 for r = 2.
        let i = integral(&|x| f.eval_x(x), 2.0);
        assert!((i - 1.0).abs() < 1e-5, "{i}");
        // B = C = 0: the cubic is 1 at 0 and has negative lobes.
        let g = make(
            "mitchell",
            ParamSet::new()
                .with("B", ParamData::Float(vec![0.0]))
                .with("C", ParamData::Float(vec![0.5]))
                .with("xwidth", ParamData::Float(vec![3.0])),
        );
        assert!((g.eval_x(0.0) - 1.0).abs() < 1e-6);
        assert!(g.eval_x(2.0) < 0.0);
        let i = integral(&|x| g.eval_x(x), 3.0);
        assert!((i - 1.5).abs() < 1e-5, "{i}");
    }

    #[test]
    fn box_triangle_gaussian_sinc_values_and_integrals() {
        let b = make("box", ParamSet::new());
        assert_eq!(b.evaluate([0.49, -0.49]), 1.0);
        assert_eq!(b.eval_x(0.51), 0.0);
        assert!((integral(&|x| b.eval_x(x), 0.5) - 1.0).abs() < 1e-4);

        let t = make("triangle", ParamSet::new());
        assert_eq!(t.eval_x(0.0), 2.0);
        assert_eq!(t.eval_x(1.5), 0.5);
        assert_eq!(t.eval_x(2.5), 0.0);
        // ∫(r - |x|) = r² = 4.
        assert!((integral(&|x| t.eval_x(x), 2.0) - 4.0).abs() < 1e-4);

        let g = make("gaussian", ParamSet::new());
        let e = (-8.0f32).exp();
        assert!((g.eval_x(0.0) - (1.0 - e)).abs() < 1e-6);
        assert!((g.eval_x(1.0) - ((-2.0f32).exp() - e)).abs() < 1e-6);
        assert!(g.eval_x(2.0).abs() < 1e-7);
        // ∫ exp(-2x²) over [-2,2] = sqrt(pi/2) erf(2 sqrt 2), minus 4 e^-8.
        let erf_2sqrt2 = 0.999_936_657_516_334_f64;
        let expected = (std::f64::consts::PI / 2.0).sqrt() * erf_2sqrt2 - 4.0 * (-8.0f64).exp();
        assert!((integral(&|x| g.eval_x(x), 2.0) - expected).abs() < 1e-5);

        let s = make("sinc", ParamSet::new());
        assert!((s.eval_x(0.0) - 1.0).abs() < 1e-6);
        // Zeros of sinc at the integers.
        for k in 1..4 {
            assert!(s.eval_x(k as f32).abs() < 1e-6, "{}", s.eval_x(k as f32));
        }
        // sinc(1/2) * sinc(1/6)
        let expect = (2.0 / std::f32::consts::PI)
            * ((std::f32::consts::PI / 6.0).sin() / (std::f32::consts::PI / 6.0));
        assert!((s.eval_x(0.5) - expect).abs() < 1e-5);
        assert_eq!(s.eval_x(4.1), 0.0);
    }

    #[test]
    fn unknown_filter_and_parameter_are_errors() {
        let e = create_filter(&NamedDesc::new("blackman")).unwrap_err();
        assert!(e.message.contains("unknown filter \"blackman\""), "{e}");
        let e = create_filter(
            &NamedDesc::new("box")
                .with_params(ParamSet::new().with("alpha", ParamData::Float(vec![1.0]))),
        )
        .unwrap_err();
        assert!(
            e.message.contains("unknown parameter \"float alpha\""),
            "{e}"
        );
        let e = create_filter(
            &NamedDesc::new("box")
                .with_params(ParamSet::new().with("xwidth", ParamData::Float(vec![-1.0]))),
        )
        .unwrap_err();
        assert!(e.message.contains("positive"), "{e}");
    }
}
