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
//! | `sinc` | xwidth 4, ywidth 4, tau 3 (Lanczos-windowed sinc) |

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
use nyquist_scene::info::{ComponentInfo, ParamDoc};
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
    /// The filter's value at offset `p` = `eval_x(p[0]) * eval_y(p[1])`.
    fn evaluate(&self, p: [f32; 2]) -> f32 {
        self.eval_x(p[0]) * self.eval_y(p[1])
    }
}

const XWIDTH: &str = "radius in x, in pixels (pbrt's xwidth)";
const YWIDTH: &str = "radius in y, in pixels (pbrt's ywidth)";

/// The filters [`create_filter`] knows, with their parameters.
pub fn filter_infos() -> &'static [ComponentInfo] {
    &[
        ComponentInfo {
            name: "box",
            doc: "constant weight over the radius (one sample per pixel reproduces the sample)",
            params: &[
                ParamDoc {
                    name: "xwidth",
                    ty: "float",
                    default: "0.5",
                    doc: XWIDTH,
                },
                ParamDoc {
                    name: "ywidth",
                    ty: "float",
                    default: "0.5",
                    doc: YWIDTH,
                },
            ],
        },
        ComponentInfo {
            name: "triangle",
            doc: "tent: (xwidth - |x|)(ywidth - |y|)",
            params: &[
                ParamDoc {
                    name: "xwidth",
                    ty: "float",
                    default: "2",
                    doc: XWIDTH,
                },
                ParamDoc {
                    name: "ywidth",
                    ty: "float",
                    default: "2",
                    doc: YWIDTH,
                },
            ],
        },
        ComponentInfo {
            name: "gaussian",
            doc: "exp(-alpha x^2) - exp(-alpha xwidth^2), per axis",
            params: &[
                ParamDoc {
                    name: "xwidth",
                    ty: "float",
                    default: "2",
                    doc: XWIDTH,
                },
                ParamDoc {
                    name: "ywidth",
                    ty: "float",
                    default: "2",
                    doc: YWIDTH,
                },
                ParamDoc {
                    name: "alpha",
                    ty: "float",
                    default: "2",
                    doc: "falloff rate",
                },
            ],
        },
        ComponentInfo {
            name: "mitchell",
            doc: "Mitchell–Netravali cubic (B, C), stretched to the radius",
            params: &[
                ParamDoc {
                    name: "xwidth",
                    ty: "float",
                    default: "2",
                    doc: XWIDTH,
                },
                ParamDoc {
                    name: "ywidth",
                    ty: "float",
                    default: "2",
                    doc: YWIDTH,
                },
                ParamDoc {
                    name: "B",
                    ty: "float",
                    default: "1/3",
                    doc: "blur parameter",
                },
                ParamDoc {
                    name: "C",
                    ty: "float",
                    default: "1/3",
                    doc: "ringing parameter",
                },
            ],
        },
        ComponentInfo {
            name: "sinc",
            doc: "sinc(x) windowed by the Lanczos window sinc(x / tau), zero beyond the radius",
            params: &[
                ParamDoc {
                    name: "xwidth",
                    ty: "float",
                    default: "4",
                    doc: XWIDTH,
                },
                ParamDoc {
                    name: "ywidth",
                    ty: "float",
                    default: "4",
                    doc: YWIDTH,
                },
                ParamDoc {
                    name: "tau",
                    ty: "float",
                    default: "3",
                    doc: "number of sinc lobes in the window",
                },
            ],
        },
    ]
}

fn positive(desc: &NamedDesc, name: &str, default: f32) -> Result<f32, ParamError> {
    let v = desc.params.float(name, default)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(desc.params.error_at(
            name,
            format!(
                "filter \"{}\": \"{name}\" must be a positive number, got {v}",
                desc.kind
            ),
        ));
    }
    Ok(v)
}

fn nonneg(desc: &NamedDesc, name: &str, default: f32) -> Result<f32, ParamError> {
    let v = desc.params.float(name, default)?;
    if !v.is_finite() {
        return Err(desc.params.error_at(
            name,
            format!(
                "filter \"{}\": \"{name}\" must be finite, got {v}",
                desc.kind
            ),
        ));
    }
    Ok(v)
}

/// Largest accepted filter radius in pixels (a larger one would make every
/// splat touch millions of pixels).
pub const MAX_FILTER_RADIUS: f32 = 64.0;

/// Creates the filter `desc.kind` from pbrt-named parameters; unknown
/// parameters and unknown filters are errors located at the directive.
pub fn create_filter(desc: &NamedDesc) -> Result<Box<dyn Filter>, ParamError> {
    let info = filter_infos()
        .iter()
        .find(|i| i.name == desc.kind)
        .ok_or_else(|| ParamError {
            loc: desc.loc.clone().or_else(|| desc.params.loc.clone()),
            message: nyquist_scene::info::unknown_component("filter", &desc.kind, filter_infos()),
        })?;
    let d = |n: &str| -> f32 {
        info.params
            .iter()
            .find(|p| p.name == n)
            .map(|p| match p.default {
                "1/3" => 1.0 / 3.0,
                s => s.parse().unwrap_or(0.0),
            })
            .unwrap_or(0.0)
    };
    let rx = positive(desc, "xwidth", d("xwidth"))?;
    let ry = positive(desc, "ywidth", d("ywidth"))?;
    for (n, r) in [("xwidth", rx), ("ywidth", ry)] {
        if r > MAX_FILTER_RADIUS {
            return Err(desc.params.error_at(
                n,
                format!(
                    "filter radius \"{n}\" {r} exceeds the limit of {MAX_FILTER_RADIUS} pixels"
                ),
            ));
        }
    }
    let radius = [rx, ry];
    let filter: Box<dyn Filter> = match info.name {
        "box" => Box::new(BoxFilter::new(radius)),
        "triangle" => Box::new(TriangleFilter::new(radius)),
        "gaussian" => Box::new(GaussianFilter::new(radius, positive(desc, "alpha", 2.0)?)),
        "mitchell" => Box::new(MitchellFilter::new(
            radius,
            nonneg(desc, "B", 1.0 / 3.0)?,
            nonneg(desc, "C", 1.0 / 3.0)?,
        )),
        "sinc" => Box::new(LanczosSincFilter::new(radius, positive(desc, "tau", 3.0)?)),
        _ => unreachable!("filter_infos and create_filter disagree"),
    };
    let known: Vec<&str> = info.params.iter().map(|p| p.name).collect();
    desc.params
        .check_all_used(&format!("PixelFilter \"{}\"", desc.kind), &known)?;
    Ok(filter)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_scene::params::{ParamData, ParamSet};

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
