//! Collecting the samples a sampler produces, and writing them out exactly.
//!
//! A sampler is driven as a renderer drives it ([`nyquist_sampling::sampler`]):
//! for every pixel of a block, `start_pixel`, then for every sample index
//! `start_sample`, the camera sample (dimensions 0–1 film, 2 time, 3–4 lens),
//! then a [`RequestPattern`] of `get_1d` / `get_2d` calls. Which calls are
//! made matters: many samplers draw a `get_2d` pair from a 2D pattern and a
//! `get_1d` value from a separate 1D pattern, so "dimensions 8 and 9" are a
//! different point set when reached by `2,2,1,1` than by `2,2,2`.
//! Every value is stored under the dimension number the sampler reports
//! ([`Sampler::current_dimension`] before the call), so the table's columns
//! are exactly the documented dimension numbers.
//!
//! Values are kept as the sampler's `f32`; [`PointTable::to_csv`] and
//! [`PointTable::to_json`] print them with Rust's shortest round-trip
//! formatting, so parsing a written value gives back the identical `f32`.

use std::fmt::Write as _;

use nyquist_sampling::{
    ParamValue, Sampler, SamplerContext, SamplerParams, create_sampler, dims, sampler_infos,
};

use crate::error::{Result, invalid};
use crate::pointset::PointSet;

/// One call made after the camera sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `get_1d`: one dimension.
    Get1d,
    /// `get_2d`: two consecutive dimensions.
    Get2d,
}

/// The sequence of `get_1d`/`get_2d` calls made after the camera sample;
/// once it is exhausted, `get_2d` calls continue until every requested
/// dimension is covered (a final `get_1d` when one dimension is left).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RequestPattern {
    /// The calls, in order.
    pub calls: Vec<Call>,
}

impl RequestPattern {
    /// Only `get_2d` pairs after the camera sample (the default).
    pub fn pairs() -> Self {
        RequestPattern::default()
    }

    /// Parses a comma-separated list of call widths, `1` for `get_1d` and `2`
    /// for `get_2d` (also accepted: `1d`, `2d`). The empty string is
    /// [`RequestPattern::pairs`]. Example: `"1,2,2"`.
    pub fn parse(text: &str) -> Result<Self> {
        let mut calls = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            calls.push(match item.to_ascii_lowercase().as_str() {
                "1" | "1d" => Call::Get1d,
                "2" | "2d" => Call::Get2d,
                other => {
                    return Err(invalid(format!(
                        "request pattern: \"{other}\" is not 1 (get_1d) or 2 (get_2d)"
                    )));
                }
            });
        }
        Ok(RequestPattern { calls })
    }

    /// The calls needed to cover dimensions `CAMERA..end`: the pattern,
    /// then `get_2d` pairs (the pattern is cut short if `end` is reached).
    fn calls_until(&self, end: u32) -> Vec<Call> {
        let mut out = Vec::new();
        let mut d = dims::CAMERA;
        let mut it = self.calls.iter();
        while d < end {
            let c = it.next().copied().unwrap_or(if end - d == 1 {
                Call::Get1d
            } else {
                Call::Get2d
            });
            d += match c {
                Call::Get1d => 1,
                Call::Get2d => 2,
            };
            out.push(c);
        }
        out
    }
}

impl std::fmt::Display for RequestPattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s: Vec<&str> = self
            .calls
            .iter()
            .map(|c| match c {
                Call::Get1d => "1",
                Call::Get2d => "2",
            })
            .collect();
        f.write_str(&s.join(","))
    }
}

/// A rectangle of pixels: `size[0]` × `size[1]` pixels from `origin`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelBlock {
    /// Lower-left (smallest) pixel coordinates.
    pub origin: [i32; 2],
    /// Width and height in pixels (each at least 1).
    pub size: [u32; 2],
}

impl PixelBlock {
    /// The single pixel `p`.
    pub fn pixel(p: [i32; 2]) -> Self {
        PixelBlock {
            origin: p,
            size: [1, 1],
        }
    }

    /// The block of `w` × `h` pixels starting at (0, 0).
    pub fn block(w: u32, h: u32) -> Self {
        PixelBlock {
            origin: [0, 0],
            size: [w, h],
        }
    }

    /// The pixels, row by row (y outer, x inner).
    pub fn pixels(&self) -> impl Iterator<Item = [i32; 2]> + '_ {
        (0..self.size[1] as i32).flat_map(move |y| {
            (0..self.size[0] as i32).map(move |x| [self.origin[0] + x, self.origin[1] + y])
        })
    }

    /// Number of pixels.
    pub fn count(&self) -> usize {
        self.size[0] as usize * self.size[1] as usize
    }
}

/// What to collect: which pixels, how many dimensions, with which calls.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CollectSpec {
    /// The pixels visited.
    pub pixels: PixelBlock,
    /// Dimensions `0..dims` are recorded (at least 1; the camera sample
    /// always takes dimensions 0–4 even when fewer are recorded).
    pub dims: u32,
    /// The calls after the camera sample.
    pub pattern: RequestPattern,
}

/// How to map a table's values to plot or metric coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coords {
    /// The raw values, each in `[0, 1)`.
    Unit,
    /// Film dimensions (0 and 1) offset by the pixel position (raster
    /// coordinates); other dimensions raw.
    Raster,
    /// Raster coordinates of the film dimensions rescaled so that the whole
    /// block is `[0, 1)²`; other dimensions raw. Use for metrics of a block.
    Block,
}

/// The samples of one sampler over a block of pixels: one row per
/// (pixel, sample index), one column per dimension `0..dims`.
#[derive(Clone, Debug, PartialEq)]
pub struct PointTable {
    /// The sampler's name.
    pub sampler: String,
    /// Samples per pixel the sampler actually takes.
    pub spp: u32,
    /// The pixels visited.
    pub block: PixelBlock,
    /// The calls made after the camera sample.
    pub pattern: RequestPattern,
    /// Number of recorded dimensions (columns).
    pub dims: u32,
    /// Pixel of each row.
    pub pixel: Vec<[i32; 2]>,
    /// Sample index of each row.
    pub index: Vec<u32>,
    /// Values, row after row, `dims` per row.
    pub values: Vec<f32>,
}

/// Creates a sampler by registry name with a requested sample count.
///
/// The count goes to the sampler's own parameters: a sampler with strata
/// parameters (`xsamples` and `ysamples`, e.g. `stratified`) gets
/// `xsamples = ysamples = s` with `s = round(√spp)` (at least 1), i.e. the
/// nearest square `s²` — a square grid stratifies both axes equally, which
/// pbrt's factoring of `pixelsamples` (32 → 8 × 4) does not; any other
/// sampler gets `pixelsamples = spp`. Counts the user set explicitly in
/// `params` win. The sampler may round further (e.g. up to a power of two):
/// read [`Sampler::samples_per_pixel`] for the count it really takes.
pub fn create_with_spp(
    name: &str,
    params: &SamplerParams,
    spp: u32,
    ctx: SamplerContext,
) -> Result<Box<dyn Sampler>> {
    if spp == 0 {
        return Err(invalid("the sample count must be at least 1"));
    }
    let mut params = params.clone();
    let has = |p: &str| {
        sampler_infos()
            .iter()
            .find(|i| i.name == name || i.aliases.contains(&name))
            .is_some_and(|i| i.params.iter().any(|q| q.name == p))
    };
    let user_set = |params: &SamplerParams, p: &str| params.iter().any(|(n, _)| n == p);
    let count_given = ["pixelsamples", "xsamples", "ysamples"]
        .iter()
        .any(|p| user_set(&params, p));
    if !count_given {
        if has("xsamples") && has("ysamples") {
            let s = nearest_square_root(spp);
            params.set("xsamples", ParamValue::Int(s as i64));
            params.set("ysamples", ParamValue::Int(s as i64));
        } else if has("pixelsamples") {
            params.set("pixelsamples", ParamValue::Int(spp as i64));
        }
    }
    Ok(create_sampler(name, &params, ctx)?)
}

/// `round(√n)`, at least 1: the side of the square nearest to `n`.
pub fn nearest_square_root(n: u32) -> u32 {
    ((n as f64).sqrt().round() as u32).max(1)
}

/// Runs `sampler` over the pixels of `spec` and records dimensions
/// `0..spec.dims` of every sample.
///
/// Errors when `spec.dims` is 0 or the sampler skips a dimension (so that a
/// column would have no value).
pub fn collect_points(sampler: &mut dyn Sampler, spec: &CollectSpec) -> Result<PointTable> {
    if spec.dims == 0 {
        return Err(invalid("collect at least one dimension"));
    }
    if spec.pixels.size[0] == 0 || spec.pixels.size[1] == 0 {
        return Err(invalid("the pixel block is empty"));
    }
    let d = spec.dims as usize;
    let spp = sampler.samples_per_pixel();
    let calls = spec.pattern.calls_until(spec.dims);
    let rows = spec.pixels.count() * spp as usize;
    let mut table = PointTable {
        sampler: sampler.name().to_string(),
        spp,
        block: spec.pixels,
        pattern: spec.pattern.clone(),
        dims: spec.dims,
        pixel: Vec::with_capacity(rows),
        index: Vec::with_capacity(rows),
        values: Vec::with_capacity(rows * d),
    };
    let mut row = vec![f32::NAN; d];
    for p in spec.pixels.pixels() {
        sampler.start_pixel(p);
        for i in 0..spp {
            sampler.start_sample(i);
            row.iter_mut().for_each(|v| *v = f32::NAN);
            let cs = sampler.camera_sample();
            let camera = [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]];
            for (k, v) in camera.iter().enumerate().take(d) {
                row[k] = *v;
            }
            for c in &calls {
                let at = sampler.current_dimension() as usize;
                let vals: &[f32] = match c {
                    Call::Get1d => &[sampler.get_1d()],
                    Call::Get2d => &sampler.get_2d(),
                };
                for (k, v) in vals.iter().enumerate() {
                    if at + k < d {
                        row[at + k] = *v;
                    }
                }
            }
            if let Some(k) = row.iter().position(|v| v.is_nan()) {
                return Err(invalid(format!(
                    "sampler \"{}\" skipped dimension {k} with request pattern \"{}\"",
                    table.sampler, spec.pattern
                )));
            }
            table.pixel.push(p);
            table.index.push(i);
            table.values.extend_from_slice(&row);
        }
    }
    Ok(table)
}

impl PointTable {
    /// Number of rows (samples).
    pub fn len(&self) -> usize {
        self.index.len()
    }

    /// True when the table has no samples.
    pub fn is_empty(&self) -> bool {
        self.index.is_empty()
    }

    /// The values of row `r`.
    pub fn row(&self, r: usize) -> &[f32] {
        let d = self.dims as usize;
        &self.values[r * d..(r + 1) * d]
    }

    fn check_dim(&self, k: u32) -> Result<()> {
        if k >= self.dims {
            return Err(invalid(format!(
                "dimension {k} was not collected (dimensions 0..{} were)",
                self.dims
            )));
        }
        Ok(())
    }

    /// Value of dimension `k` in row `r`, mapped to `coords`.
    fn coord(&self, r: usize, k: u32, coords: Coords) -> f64 {
        let v = self.row(r)[k as usize] as f64;
        if k > 1 || coords == Coords::Unit {
            return v;
        }
        let k = k as usize;
        let raster = v + self.pixel[r][k] as f64;
        match coords {
            Coords::Raster => raster,
            _ => (raster - self.block.origin[k] as f64) / self.block.size[k] as f64,
        }
    }

    /// The 2D projection onto dimensions `i` and `j` (one point per row).
    pub fn projection(&self, i: u32, j: u32, coords: Coords) -> Result<Vec<[f64; 2]>> {
        self.check_dim(i)?;
        self.check_dim(j)?;
        Ok((0..self.len())
            .map(|r| [self.coord(r, i, coords), self.coord(r, j, coords)])
            .collect())
    }

    /// The projection onto the listed dimensions as a [`PointSet`] for the
    /// metrics; `coords` must be [`Coords::Unit`] or [`Coords::Block`].
    pub fn point_set(&self, dims: &[u32], coords: Coords) -> Result<PointSet> {
        if coords == Coords::Raster {
            return Err(invalid(
                "metrics need unit-cube coordinates (Unit or Block)",
            ));
        }
        for &k in dims {
            self.check_dim(k)?;
        }
        let mut c = Vec::with_capacity(self.len() * dims.len());
        for r in 0..self.len() {
            c.extend(dims.iter().map(|&k| self.coord(r, k, coords)));
        }
        PointSet::new(dims.len(), c)
    }

    /// The samples of one pixel as a new table.
    pub fn pixel_rows(&self, p: [i32; 2]) -> PointTable {
        let keep: Vec<usize> = (0..self.len()).filter(|&r| self.pixel[r] == p).collect();
        PointTable {
            sampler: self.sampler.clone(),
            spp: self.spp,
            block: PixelBlock::pixel(p),
            pattern: self.pattern.clone(),
            dims: self.dims,
            pixel: keep.iter().map(|&r| self.pixel[r]).collect(),
            index: keep.iter().map(|&r| self.index[r]).collect(),
            values: keep
                .iter()
                .flat_map(|&r| self.row(r).iter().copied())
                .collect(),
        }
    }

    /// CSV with a header `pixel_x,pixel_y,sample,d0,d1,…`; values printed
    /// with the shortest representation that parses back to the same `f32`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("pixel_x,pixel_y,sample");
        for k in 0..self.dims {
            let _ = write!(s, ",d{k}");
        }
        s.push('\n');
        for r in 0..self.len() {
            let _ = write!(
                s,
                "{},{},{}",
                self.pixel[r][0], self.pixel[r][1], self.index[r]
            );
            for v in self.row(r) {
                let _ = write!(s, ",{v:?}");
            }
            s.push('\n');
        }
        s
    }

    /// JSON: `{"sampler", "spp", "block": {"origin", "size"}, "pattern",
    /// "dims", "samples": [{"pixel": [x, y], "sample": i, "values": [...]}]}`;
    /// values printed as in [`PointTable::to_csv`].
    pub fn to_json(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "{{\n  \"sampler\": \"{}\",\n  \"spp\": {},\n  \"block\": {{\"origin\": [{}, {}], \"size\": [{}, {}]}},\n  \"pattern\": \"{}\",\n  \"dims\": {},\n  \"samples\": [",
            json_escape(&self.sampler),
            self.spp,
            self.block.origin[0],
            self.block.origin[1],
            self.block.size[0],
            self.block.size[1],
            self.pattern,
            self.dims
        );
        for r in 0..self.len() {
            let _ = write!(
                s,
                "{}\n    {{\"pixel\": [{}, {}], \"sample\": {}, \"values\": [",
                if r == 0 { "" } else { "," },
                self.pixel[r][0],
                self.pixel[r][1],
                self.index[r]
            );
            for (k, v) in self.row(r).iter().enumerate() {
                let _ = write!(s, "{}{v:?}", if k == 0 { "" } else { ", " });
            }
            s.push_str("]}");
        }
        s.push_str("\n  ]\n}\n");
        s
    }
}

fn json_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_table(block: PixelBlock, spp: u32, dims: u32, pattern: &str) -> PointTable {
        let mut s = create_with_spp(
            "random",
            &SamplerParams::new(),
            spp,
            SamplerContext::default(),
        )
        .unwrap();
        collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: block,
                dims,
                pattern: RequestPattern::parse(pattern).unwrap(),
            },
        )
        .unwrap()
    }

    #[test]
    fn pattern_parsing_and_fill() {
        let p = RequestPattern::parse("1, 2d,1").unwrap();
        assert_eq!(p.calls, vec![Call::Get1d, Call::Get2d, Call::Get1d]);
        assert_eq!(p.to_string(), "1,2,1");
        // Dimensions 5..12: 1 + 2 + 1 from the pattern, then 2 + 1.
        assert_eq!(
            p.calls_until(12),
            vec![
                Call::Get1d,
                Call::Get2d,
                Call::Get1d,
                Call::Get2d,
                Call::Get1d
            ]
        );
        assert!(RequestPattern::parse("3").is_err());
        assert_eq!(RequestPattern::parse("").unwrap(), RequestPattern::pairs());
    }

    #[test]
    fn table_has_one_row_per_pixel_sample() {
        let t = random_table(
            PixelBlock {
                origin: [4, 7],
                size: [3, 2],
            },
            5,
            10,
            "",
        );
        assert_eq!(t.len(), 30);
        assert_eq!(t.values.len(), 300);
        assert_eq!(t.pixel[0], [4, 7]);
        assert_eq!(t.pixel[29], [6, 8]);
        assert!(t.values.iter().all(|v| (0.0..1.0).contains(v)));
        // Film dimensions in raster coordinates stay inside their pixel.
        let raster = t.projection(0, 1, Coords::Raster).unwrap();
        for (r, p) in raster.iter().enumerate() {
            assert_eq!(p[0].floor() as i32, t.pixel[r][0]);
            assert_eq!(p[1].floor() as i32, t.pixel[r][1]);
        }
        // Block coordinates cover the block as the unit square.
        let block = t.point_set(&[0, 1], Coords::Block).unwrap();
        for (r, p) in block.iter().enumerate() {
            assert!((p[0] * 3.0 - (raster[r][0] - 4.0)).abs() < 1e-12);
        }
        assert!(t.projection(0, 10, Coords::Unit).is_err());
    }

    #[test]
    fn values_match_a_direct_run_of_the_sampler() {
        let t = random_table(PixelBlock::pixel([2, 3]), 4, 8, "1,1,1");
        let mut s = create_with_spp(
            "random",
            &SamplerParams::new(),
            4,
            SamplerContext::default(),
        )
        .unwrap();
        s.start_pixel([2, 3]);
        s.start_sample(2);
        let cs = s.camera_sample();
        let a = s.get_1d();
        let b = s.get_1d();
        let c = s.get_1d();
        assert_eq!(
            t.row(2),
            &[
                cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1], a, b, c
            ]
        );
    }

    #[test]
    fn csv_round_trips_every_bit() {
        let t = random_table(PixelBlock::block(2, 2), 8, 9, "");
        let csv = t.to_csv();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "pixel_x,pixel_y,sample,d0,d1,d2,d3,d4,d5,d6,d7,d8"
        );
        for (r, line) in lines.enumerate() {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), 12);
            for k in 0..9 {
                let v: f32 = f[3 + k].parse().unwrap();
                assert_eq!(v.to_bits(), t.row(r)[k].to_bits());
            }
        }
    }

    #[test]
    fn json_round_trips_every_bit() {
        let t = random_table(PixelBlock::pixel([1, 1]), 16, 7, "1");
        let j: serde_json::Value = serde_json::from_str(&t.to_json()).unwrap();
        assert_eq!(j["sampler"], "random");
        assert_eq!(j["spp"], 16);
        assert_eq!(j["pattern"], "1");
        let samples = j["samples"].as_array().unwrap();
        assert_eq!(samples.len(), 16);
        for (r, s) in samples.iter().enumerate() {
            assert_eq!(s["sample"], r as u64);
            for (k, v) in s["values"].as_array().unwrap().iter().enumerate() {
                // serde_json parses to f64; the f32 printed shortest converts back exactly.
                let v = v.as_f64().unwrap() as f32;
                assert_eq!(v.to_bits(), t.row(r)[k].to_bits());
            }
        }
    }

    #[test]
    fn sample_count_goes_to_the_samplers_parameter() {
        let s = create_with_spp(
            "random",
            &SamplerParams::new(),
            37,
            SamplerContext::default(),
        )
        .unwrap();
        assert_eq!(s.samples_per_pixel(), 37);
        // An explicit user value wins.
        let p = SamplerParams::new().with("pixelsamples", ParamValue::Int(3));
        let s = create_with_spp("random", &p, 37, SamplerContext::default()).unwrap();
        assert_eq!(s.samples_per_pixel(), 3);
        assert!(
            create_with_spp(
                "nosuch",
                &SamplerParams::new(),
                4,
                SamplerContext::default()
            )
            .is_err()
        );
        assert_eq!(nearest_square_root(32), 6);
        assert_eq!(nearest_square_root(2048), 45);
        assert_eq!(nearest_square_root(16), 4);
    }
}
