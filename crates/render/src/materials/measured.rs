//! pbrt-v1's measured materials: Lafortune fits of measured reflectance
//! (`bluepaint`, `clay`, `felt`, `primer`, `skin`, `brushedmetal`).
//!
//! The coefficients are published data: they are the constants of pbrt-v1
//! release 1.05, `materials/bluepaint.cpp`, `clay.cpp`, `felt.cpp`,
//! `primer.cpp`, `skin.cpp` and `brushedmetal.cpp` (Pharr and Humphreys,
//! <https://github.com/mmp/pbrt-v1>), fits by Lafortune et al. (SIGGRAPH
//! 1997) of measured BRDFs. Per lobe: `Cx = Cy` (the fits are isotropic),
//! `Cz`, exponent, each per RGB channel. pbrt-v1 marks the five paints and
//! skins as diffuse lobes and brushed metal as glossy; all are sampled by
//! the cosine-weighted hemisphere.

#![allow(clippy::excessive_precision)] // the published constants, digit for digit

use nyquist_scene::{Rgb, SurfaceInteraction};

use super::{Material, frame};
use crate::bxdf::{Bsdf, Bxdf, Lafortune, LafortuneFit, LafortuneLobe};
use crate::textures::TextureEvalContext;

const fn rgb(v: [f32; 3]) -> Rgb {
    Rgb::new(v[0], v[1], v[2])
}

const fn lobe(xy: [f32; 3], z: [f32; 3], e: [f32; 3]) -> LafortuneLobe {
    LafortuneLobe {
        xy: rgb(xy),
        z: rgb(z),
        exponent: rgb(e),
    }
}

/// pbrt-v1 `bluepaint.cpp`.
pub static BLUEPAINT: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.3094, 0.39667, 0.70837]),
    lobes: [
        lobe(
            [0.870567, 0.857255, 0.670982],
            [0.803624, 0.774290, 0.586674],
            [21.820103, 18.597755, 7.472717],
        ),
        lobe(
            [-0.451218, -0.406681, -0.477976],
            [0.023123, 0.017625, 0.227295],
            [2.774499, 2.581499, 3.677653],
        ),
        lobe(
            [-1.031545, -1.029426, -1.026588],
            [0.706734, 0.696530, 0.687715],
            [66.899060, 63.767912, 57.489181],
        ),
    ],
};

/// pbrt-v1 `clay.cpp`.
pub static CLAY: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.383626, 0.260749, 0.274207]),
    lobes: [
        lobe(
            [-1.089701, -1.102701, -1.107603],
            [-1.354682, -2.714801, -1.569866],
            [17.968505, 11.024489, 21.270282],
        ),
        lobe(
            [-0.733381, -0.793320, -0.848206],
            [0.676108, 0.679314, 0.726031],
            [8.219745, 9.055139, 11.261951],
        ),
        lobe(
            [-1.010548, -1.012378, -1.011263],
            [0.910783, 0.885239, 0.892451],
            [152.912795, 141.937171, 201.046802],
        ),
    ],
};

/// pbrt-v1 `felt.cpp`.
pub static FELT: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.025865, 0.025865, 0.025865]),
    lobes: [
        lobe(
            [-0.304075, -0.304075, -0.304075],
            [-0.065992, -0.065992, -0.065992],
            [3.047892, 3.047892, 3.047892],
        ),
        lobe(
            [-0.749561, -0.749561, -0.749561],
            [-1.167929, -1.167929, -1.167929],
            [6.931827, 6.931827, 6.931827],
        ),
        lobe(
            [1.004921, 1.004921, 1.004921],
            [-0.205529, -0.205529, -0.205529],
            [94.117332, 94.117332, 94.117332],
        ),
    ],
};

/// pbrt-v1 `primer.cpp`.
pub static PRIMER: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.118230, 0.121218, 0.133209]),
    lobes: [
        lobe(
            [-0.399286, -1.033473, -1.058104],
            [0.167504, 0.009545, -0.068002],
            [2.466633, 7.637253, 8.117645],
        ),
        lobe(
            [-1.041861, -1.100108, -1.087779],
            [0.014375, -0.198147, -0.053605],
            [7.993722, 29.446268, 41.988990],
        ),
        lobe(
            [-1.098605, -0.379883, -0.449038],
            [-0.145110, 0.159127, 0.173224],
            [31.899719, 2.372852, 2.636161],
        ),
    ],
};

/// pbrt-v1 `skin.cpp`.
pub static SKIN: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.428425, 0.301341, 0.331054]),
    lobes: [
        lobe(
            [-1.131747, -1.016939, -0.966018],
            [-1.209182, -1.462488, -1.222419],
            [6.421658, 3.699932, 3.524889],
        ),
        lobe(
            [-0.546570, -0.643533, -0.638934],
            [0.380123, 0.410559, 0.437367],
            [3.685044, 4.266495, 4.539742],
        ),
        lobe(
            [-0.998888, -1.020153, -1.027479],
            [0.857998, 0.703913, 0.573625],
            [64.208486, 63.919687, 43.809866],
        ),
    ],
};

/// pbrt-v1 `brushedmetal.cpp` (no diffuse term).
pub static BRUSHEDMETAL: LafortuneFit = LafortuneFit {
    diffuse: rgb([0.0, 0.0, 0.0]),
    lobes: [
        lobe(
            [-1.11854, -1.11845, -1.11999],
            [1.01272, 1.01469, 1.01942],
            [15.8708, 15.6489, 15.4571],
        ),
        lobe(
            [-1.05334, -1.06409, -1.08378],
            [0.69541, 0.662178, 0.626672],
            [111.267, 88.9222, 65.2179],
        ),
        lobe(
            [-1.01684, -1.01635, -1.01529],
            [1.00132, 1.00112, 1.00108],
            [180.181, 184.152, 195.773],
        ),
    ],
};

/// The fit of a measured material's name, and whether pbrt-v1 flags it glossy.
pub fn measured_fit(name: &str) -> Option<(&'static LafortuneFit, bool)> {
    Some(match name {
        "bluepaint" => (&BLUEPAINT, false),
        "clay" => (&CLAY, false),
        "felt" => (&FELT, false),
        "primer" => (&PRIMER, false),
        "skin" => (&SKIN, false),
        "brushedmetal" => (&BRUSHEDMETAL, true),
        _ => return None,
    })
}

/// A measured material: one [`Lafortune`] lobe of a fixed fit.
#[derive(Debug)]
pub struct Measured {
    lobe: Lafortune,
}

impl Measured {
    /// The material `name` (one of [`measured_fit`]'s); it takes no
    /// parameters but `bumpmap`.
    pub fn new(name: &str) -> Option<Self> {
        let (fit, glossy) = measured_fit(name)?;
        Some(Measured {
            lobe: Lafortune { fit, glossy },
        })
    }
}

impl Material for Measured {
    fn uses_differentials(&self) -> bool {
        false
    }
    fn bsdf(&self, si: &SurfaceInteraction, _ctx: &TextureEvalContext) -> Option<Bsdf> {
        let mut b = frame(si);
        b.add(Bxdf::Lafortune(self.lobe));
        Some(b)
    }
}
