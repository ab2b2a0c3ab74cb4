//! Scene-file parameters to sampler parameters, and the creation of the
//! render's sampler.

use nyquist_sampling::{
    ParamValue, Sampler, SamplerContext, SamplerParams, create_sampler, set_spp,
};
use nyquist_scene::params::{ParamData, ParamSet};
use nyquist_scene::scene_desc::NamedDesc;

use crate::error::RenderError;

/// Converts a `Sampler` directive's parameters (single integer, float, bool
/// or string values) to [`SamplerParams`].
pub fn to_sampler_params(p: &ParamSet) -> Result<SamplerParams, RenderError> {
    let mut out = SamplerParams::new();
    for q in p.iter() {
        let v = match &q.data {
            ParamData::Int(v) if v.len() == 1 => ParamValue::Int(v[0]),
            ParamData::Float(v) if v.len() == 1 => ParamValue::Float(v[0]),
            ParamData::Bool(v) if v.len() == 1 => ParamValue::Bool(v[0]),
            ParamData::Str(v) if v.len() == 1 => ParamValue::Str(v[0].clone()),
            other => {
                return Err(p
                    .error_at(
                        &q.name,
                        format!(
                            "sampler parameter \"{}\" must be a single integer, float, bool or string (got {} value(s) of type {})",
                            q.name,
                            other.len(),
                            other.type_name()
                        ),
                    )
                    .into());
            }
        };
        p.mark_used(&q.name);
        out.set(&q.name, v);
    }
    Ok(out)
}

/// Creates the sampler of `desc`; errors carry the directive's location,
/// or the parameter's own (its line, or the command-line option that set
/// it) when they are about one. A given `spp` replaces the directive's own
/// count (`pixelsamples`, or `xsamples` × `ysamples`) by the registry's
/// rule, [`set_spp`]: a grid sampler gets the most nearly square grid.
pub fn make_sampler(
    desc: &NamedDesc,
    spp: Option<u32>,
    ctx: SamplerContext,
) -> Result<Box<dyn Sampler>, RenderError> {
    let err = |e: nyquist_sampling::SamplerError| match e.param() {
        Some(name) if desc.params.contains(name) => {
            let located = desc.params.error_at(name, e.to_string());
            RenderError::Sampler {
                loc: located.loc,
                message: located.message,
            }
        }
        _ => RenderError::Sampler {
            loc: desc.loc.clone().or_else(|| desc.params.loc.clone()),
            message: e.to_string(),
        },
    };
    let mut params = to_sampler_params(&desc.params)?;
    if let Some(n) = spp {
        set_spp(&desc.kind, &mut params, n).map_err(err)?;
    }
    create_sampler(&desc.kind, &params, ctx).map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversion_and_spp_override() {
        let p = ParamSet::new()
            .with("pixelsamples", ParamData::Int(vec![4]))
            .with("jitter", ParamData::Bool(vec![false]));
        let sp = to_sampler_params(&p).unwrap();
        assert_eq!(sp.get("pixelsamples"), Some(&ParamValue::Int(4)));
        assert_eq!(sp.get("jitter"), Some(&ParamValue::Bool(false)));
        let bad = ParamSet::new().with("pixelsamples", ParamData::Int(vec![4, 5]));
        assert!(
            to_sampler_params(&bad)
                .unwrap_err()
                .to_string()
                .contains("single")
        );
        let s = make_sampler(
            &NamedDesc::new("random"),
            Some(7),
            SamplerContext::default(),
        )
        .unwrap();
        assert_eq!(s.samples_per_pixel(), 7);
        let Err(e) = make_sampler(&NamedDesc::new("nonesuch"), None, SamplerContext::default())
        else {
            panic!("an unknown sampler must be an error")
        };
        assert!(e.to_string().contains("unknown sampler"), "{e}");
        // A scene's xsamples × ysamples give way to the spp asked for.
        let scene = NamedDesc::new("stratified").with_params(
            ParamSet::new()
                .with("xsamples", ParamData::Int(vec![4]))
                .with("ysamples", ParamData::Int(vec![4])),
        );
        let s = make_sampler(&scene, Some(12), SamplerContext::default()).unwrap();
        assert_eq!(s.samples_per_pixel(), 12);
        let s = make_sampler(&scene, None, SamplerContext::default()).unwrap();
        assert_eq!(s.samples_per_pixel(), 16);
    }
}
