//! Collecting the samples a sampler produces, and writing them out exactly.
//!
//! A sampler is driven as a renderer drives it ([`nyquist_sampling::sampler`]):
//! arrays are requested first, then for every pixel of a block
//! `start_pixel`, and for each of its `pixel_sample_count()` samples
//! `start_sample`, the camera sample (dimensions 0–1 film, 2 time, 3–4
//! lens), the arrays, then the `get_1d` / `get_2d` calls of a
//! [`RequestPattern`]. Which calls are made matters: many samplers draw a
//! `get_2d` pair from a 2D pattern and a `get_1d` value from a separate 1D
//! pattern, and arrays from yet another, so "dimensions 8 and 9" are a
//! different point set when reached by `2,2,1,1` than by `2,2,2`.
//! Every value is stored under the dimension number the sampler reports
//! ([`Sampler::current_dimension`] before a call,
//! [`Sampler::array_dimensions`] for arrays), so the table's columns are
//! exactly the documented dimension numbers.
//!
//! Arrays come in two layouts. When each element has its own dimensions
//! (the n-dimensional Hammersley sampler: element `e` of a 2D array at
//! `first + 2e`, `first + 2e + 1`) the values are ordinary columns. When all
//! `n` elements share the array's one or two dimensions (the default
//! layout), those dimensions are *multi-valued*: each sample holds `n`
//! values there ([`ArrayColumn`]), the plain column holds element 0, and a
//! projection onto them yields `n` points per sample.
//!
//! Values are kept as the sampler's `f32`; [`PointTable::to_csv`] and
//! [`PointTable::to_json`] print them with Rust's shortest round-trip
//! formatting, so parsing a written value gives back the identical `f32`.

use std::fmt::Write as _;
use std::ops::Range;

use nyquist_sampling::{ArrayId, Sampler, SamplerContext, SamplerParams, create_sampler, set_spp};

use crate::error::{Result, invalid};
use crate::pointset::PointSet;

/// One request of the pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `get_1d`: one dimension.
    Get1d,
    /// `get_2d`: two consecutive dimensions.
    Get2d,
    /// `request_1d_array(n)` before rendering, read after the camera sample.
    Array1d(u32),
    /// `request_2d_array(n)` before rendering, read after the camera sample.
    Array2d(u32),
}

/// The requests made after the camera sample: arrays (requested before
/// the first pixel, in pattern order, and occupying the dimensions right
/// after the camera sample whatever their position in the pattern), then
/// the `get_1d`/`get_2d` calls in pattern order. Once the calls are
/// exhausted, `get_2d` calls continue until every requested dimension is
/// covered (a final `get_1d` when one dimension is left).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RequestPattern {
    /// The requests, in order.
    pub calls: Vec<Call>,
}

impl RequestPattern {
    /// Only `get_2d` pairs after the camera sample (the default).
    pub fn pairs() -> Self {
        RequestPattern::default()
    }

    /// Parses a comma-separated list: `1` (or `1d`) for `get_1d`, `2` (or
    /// `2d`) for `get_2d`, `a1xN` / `a2xN` for a 1D / 2D array of `N`
    /// values. The empty string is [`RequestPattern::pairs`].
    /// Example: `"a2x16,1,2"`.
    pub fn parse(text: &str) -> Result<Self> {
        let mut calls = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let lower = item.to_ascii_lowercase();
            let call = match lower.as_str() {
                "1" | "1d" => Call::Get1d,
                "2" | "2d" => Call::Get2d,
                a if a.starts_with("a1x") || a.starts_with("a2x") => {
                    let n: u32 = a[3..].parse().ok().filter(|n| *n > 0).ok_or_else(|| {
                        invalid(format!(
                            "request pattern: \"{item}\" needs a positive array length, e.g. a2x16"
                        ))
                    })?;
                    if a.starts_with("a1x") {
                        Call::Array1d(n)
                    } else {
                        Call::Array2d(n)
                    }
                }
                _ => {
                    return Err(invalid(format!(
                        "request pattern: \"{item}\" is not 1 (get_1d), 2 (get_2d), a1xN or a2xN (arrays)"
                    )));
                }
            };
            calls.push(call);
        }
        Ok(RequestPattern { calls })
    }
}

impl std::fmt::Display for RequestPattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s: Vec<String> = self
            .calls
            .iter()
            .map(|c| match c {
                Call::Get1d => "1".to_string(),
                Call::Get2d => "2".to_string(),
                Call::Array1d(n) => format!("a1x{n}"),
                Call::Array2d(n) => format!("a2x{n}"),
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

    /// A sampler context whose film resolution covers the block (from pixel
    /// (0, 0) to the block's far corner). Samplers that index the whole image
    /// (`hammersley` with `decorrelate = offset`, `sobol`, `zsobol`, `halton`)
    /// number pixels by `y · width + x`; with a smaller resolution distinct
    /// pixels of the block would share indices.
    pub fn context(&self, seed: u64) -> SamplerContext {
        let far = |k: usize| {
            (self.origin[k].max(0) as i64 + self.size[k] as i64).clamp(1, u32::MAX as i64) as u32
        };
        SamplerContext {
            resolution: [far(0), far(1)],
            seed,
        }
    }
}

impl std::str::FromStr for PixelBlock {
    type Err = crate::LabError;

    /// `"x,y"` is one pixel; `"WxH"` the block of W × H pixels from (0, 0);
    /// `"WxH+X+Y"` the block from (X, Y) (negative origins as `+-3`).
    fn from_str(text: &str) -> Result<Self> {
        let t = text.trim();
        let bad = || {
            invalid(format!(
                "pixels \"{text}\": expected x,y (one pixel), WxH or WxH+X+Y (a block)"
            ))
        };
        if let Some((x, y)) = t.split_once(',') {
            let x: i32 = x.trim().parse().map_err(|_| bad())?;
            let y: i32 = y.trim().parse().map_err(|_| bad())?;
            return Ok(PixelBlock::pixel([x, y]));
        }
        let mut parts = t.split('+');
        let size = parts.next().ok_or_else(bad)?;
        let (w, h) = size.split_once(['x', 'X']).ok_or_else(bad)?;
        let w: u32 = w.parse().map_err(|_| bad())?;
        let h: u32 = h.parse().map_err(|_| bad())?;
        if w == 0 || h == 0 {
            return Err(invalid(format!("pixels \"{text}\": the block is empty")));
        }
        let origin = match (parts.next(), parts.next(), parts.next()) {
            (None, None, None) => [0, 0],
            (Some(x), Some(y), None) => {
                [x.parse().map_err(|_| bad())?, y.parse().map_err(|_| bad())?]
            }
            _ => return Err(bad()),
        };
        Ok(PixelBlock {
            origin,
            size: [w, h],
        })
    }
}

/// Parses a pair of dimension numbers `"i,j"`.
pub fn parse_dims(text: &str) -> Result<(u32, u32)> {
    let bad = || {
        invalid(format!(
            "dims \"{text}\": expected two dimension numbers i,j"
        ))
    };
    let (i, j) = text.split_once(',').ok_or_else(bad)?;
    Ok((
        i.trim().parse().map_err(|_| bad())?,
        j.trim().parse().map_err(|_| bad())?,
    ))
}

/// What to collect: which pixels, how many dimensions, with which calls.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CollectSpec {
    /// The pixels visited.
    pub pixels: PixelBlock,
    /// Dimensions `0..dims` are recorded (at least 1; the camera sample
    /// always takes dimensions 0–4 even when fewer are recorded).
    pub dims: u32,
    /// The requests after the camera sample.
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

/// The values of an array whose elements share its dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayColumn {
    /// `true` for a 2D array.
    pub two_d: bool,
    /// Elements per sample.
    pub len: u32,
    /// The one or two dimensions all elements occupy.
    pub dims: Range<u32>,
    /// Values, row after row, `len × width` per row (element-major).
    pub values: Vec<f32>,
}

impl ArrayColumn {
    fn width(&self) -> usize {
        if self.two_d { 2 } else { 1 }
    }

    /// The `len` values of dimension `dim` in row `r`.
    fn dim_values(&self, r: usize, dim: u32) -> impl Iterator<Item = f32> + '_ {
        let w = self.width();
        let c = (dim - self.dims.start) as usize;
        let row = &self.values[r * self.len as usize * w..(r + 1) * self.len as usize * w];
        row.chunks_exact(w).map(move |e| e[c])
    }
}

/// The samples of one sampler over a block of pixels: one row per
/// (pixel, sample index), one column per dimension `0..dims`, plus the
/// multi-valued dimensions of shared-layout arrays.
#[derive(Clone, Debug, PartialEq)]
pub struct PointTable {
    /// The sampler's name.
    pub sampler: String,
    /// Nominal samples per pixel ([`Sampler::samples_per_pixel`]; a pixel
    /// may receive a different count, see [`Sampler::pixel_sample_count`]).
    pub spp: u32,
    /// The pixels visited.
    pub block: PixelBlock,
    /// The requests after the camera sample.
    pub pattern: RequestPattern,
    /// Number of recorded dimensions (columns).
    pub dims: u32,
    /// Pixel of each row.
    pub pixel: Vec<[i32; 2]>,
    /// Sample index of each row.
    pub index: Vec<u32>,
    /// Values, row after row, `dims` per row (element 0 in multi-valued
    /// dimensions).
    pub values: Vec<f32>,
    /// Arrays whose elements share their dimensions.
    pub arrays: Vec<ArrayColumn>,
}

/// Creates a sampler by registry name with `spp` samples per pixel.
///
/// The count replaces any count in `params` by the sampling registry's one
/// rule ([`nyquist_sampling::set_spp`], the same as `nyquist render --spp`):
/// a grid sampler (`stratified`, `uniform`) gets the most nearly square
/// `xsamples × ysamples = spp` (8 → 4 × 2), every other sampler
/// `pixelsamples = spp`, which the power-of-two samplers round up: read
/// [`Sampler::samples_per_pixel`] for the count it really takes.
pub fn create_with_spp(
    name: &str,
    params: &SamplerParams,
    spp: u32,
    ctx: SamplerContext,
) -> Result<Box<dyn Sampler>> {
    let mut params = params.clone();
    set_spp(name, &mut params, spp)?;
    Ok(create_sampler(name, &params, ctx)?)
}

/// The most dimensions [`collect_points`] records.
pub const MAX_DIMS: u32 = 1 << 16;

/// How the values of one requested array are stored.
enum ArrayLayout {
    /// Element `e`, component `c` at dimension `first + e·w + c`.
    PerElement { first: u32 },
    /// All elements in `arrays[k]`.
    Shared(usize),
}

/// Runs `sampler` (freshly created: arrays are requested here) over the
/// pixels of `spec` and records dimensions `0..spec.dims` of every sample.
/// Create the sampler with [`PixelBlock::context`] so that its film
/// resolution covers the block.
///
/// Errors when `spec.dims` is 0, the block is empty, an array layout is not
/// one of the two documented ones, or the sampler skips a dimension (so
/// that a column would have no value).
pub fn collect_points(sampler: &mut dyn Sampler, spec: &CollectSpec) -> Result<PointTable> {
    if spec.dims == 0 || spec.dims > MAX_DIMS {
        return Err(invalid(format!(
            "collect between 1 and {MAX_DIMS} dimensions (asked for {})",
            spec.dims
        )));
    }
    if spec.pixels.size[0] == 0 || spec.pixels.size[1] == 0 {
        return Err(invalid("the pixel block is empty"));
    }
    let d = spec.dims as usize;
    let name = sampler.name().to_string();
    // Requests before the first pixel.
    let mut requests: Vec<(ArrayId, bool, u32)> = Vec::new();
    for c in &spec.pattern.calls {
        match *c {
            Call::Array1d(n) => requests.push((sampler.request_1d_array(n), false, n)),
            Call::Array2d(n) => requests.push((sampler.request_2d_array(n), true, n)),
            _ => {}
        }
    }
    let mut arrays = Vec::new();
    let mut layouts = Vec::new();
    for &(id, two_d, n) in &requests {
        let r = sampler.array_dimensions(id);
        let w = if two_d { 2 } else { 1 };
        let len = r.end.saturating_sub(r.start);
        if len == w * n && n > 1 {
            layouts.push(ArrayLayout::PerElement { first: r.start });
        } else if len == w {
            layouts.push(ArrayLayout::Shared(arrays.len()));
            arrays.push(ArrayColumn {
                two_d,
                len: n,
                dims: r,
                values: Vec::new(),
            });
        } else {
            return Err(invalid(format!(
                "sampler \"{name}\" places an array of {n} {}D values on dimensions {}..{}: neither one set of dimensions per element nor one shared set",
                w, r.start, r.end
            )));
        }
    }
    let gets: Vec<Call> = spec
        .pattern
        .calls
        .iter()
        .copied()
        .filter(|c| matches!(c, Call::Get1d | Call::Get2d))
        .collect();
    let spp = sampler.samples_per_pixel();
    let mut table = PointTable {
        sampler: name,
        spp,
        block: spec.pixels,
        pattern: spec.pattern.clone(),
        dims: spec.dims,
        pixel: Vec::new(),
        index: Vec::new(),
        values: Vec::new(),
        arrays,
    };
    let mut row = vec![f32::NAN; d];
    let mut vals: Vec<f32> = Vec::new();
    let put = |row: &mut Vec<f32>, at: u32, v: f32| {
        if (at as usize) < d {
            row[at as usize] = v;
        }
    };
    for p in spec.pixels.pixels() {
        sampler.start_pixel(p);
        for i in 0..sampler.pixel_sample_count() {
            sampler.start_sample(i);
            row.iter_mut().for_each(|v| *v = f32::NAN);
            let cs = sampler.camera_sample();
            for (k, v) in [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]]
                .into_iter()
                .enumerate()
            {
                put(&mut row, k as u32, v);
            }
            for (&(id, two_d, _), layout) in requests.iter().zip(&layouts) {
                vals.clear();
                if two_d {
                    vals.extend(sampler.array_2d(id).iter().flatten());
                } else {
                    vals.extend_from_slice(sampler.array_1d(id));
                }
                match layout {
                    ArrayLayout::PerElement { first } => {
                        for (k, v) in vals.iter().enumerate() {
                            put(&mut row, first + k as u32, *v);
                        }
                    }
                    ArrayLayout::Shared(a) => {
                        let col = &mut table.arrays[*a];
                        for (k, v) in vals.iter().take(col.width()).enumerate() {
                            put(&mut row, col.dims.start + k as u32, *v);
                        }
                        col.values.extend_from_slice(&vals);
                    }
                }
            }
            let mut calls = gets.iter();
            // Each call advances at least one dimension, so d + gets calls suffice.
            for _ in 0..d + gets.len() {
                let at = sampler.current_dimension();
                let c = match calls.next() {
                    Some(c) => *c,
                    None if (at as usize) >= d => break,
                    None if d - at as usize == 1 => Call::Get1d,
                    None => Call::Get2d,
                };
                match c {
                    Call::Get1d => {
                        let v = sampler.get_1d();
                        put(&mut row, at, v);
                    }
                    _ => {
                        let v = sampler.get_2d();
                        put(&mut row, at, v[0]);
                        put(&mut row, at + 1, v[1]);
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

    /// The values of row `r` (element 0 in multi-valued dimensions).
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

    /// The shared-layout array holding dimension `k`, if any.
    pub fn array_of(&self, k: u32) -> Option<&ArrayColumn> {
        self.arrays.iter().find(|a| a.dims.contains(&k))
    }

    /// Values per sample in dimension `k` (1, or the array length).
    pub fn multiplicity(&self, k: u32) -> u32 {
        self.array_of(k).map_or(1, |a| a.len)
    }

    /// Maps value `v` of dimension `k` in row `r` to `coords`.
    fn map(&self, r: usize, k: u32, v: f64, coords: Coords) -> f64 {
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

    /// Points of the projection onto `dims`: one per row, or one per array
    /// element when some of `dims` are multi-valued (all multi-valued
    /// dimensions must have the same length; single-valued ones repeat).
    fn gather(&self, dims: &[u32], coords: Coords) -> Result<Vec<f64>> {
        for &k in dims {
            self.check_dim(k)?;
        }
        let mult: Vec<u32> = dims.iter().map(|&k| self.multiplicity(k)).collect();
        let m = mult.iter().copied().max().unwrap_or(1);
        if mult.iter().any(|&x| x != 1 && x != m) {
            return Err(invalid(format!(
                "dimensions {dims:?} hold {mult:?} values per sample; multi-valued dimensions must come from arrays of one length"
            )));
        }
        let mut out = Vec::with_capacity(self.len() * m as usize * dims.len());
        let mut cols: Vec<Vec<f32>> = vec![Vec::new(); dims.len()];
        for r in 0..self.len() {
            for (c, &k) in dims.iter().enumerate() {
                cols[c].clear();
                match self.array_of(k) {
                    Some(a) => cols[c].extend(a.dim_values(r, k)),
                    None => cols[c].resize(m as usize, self.row(r)[k as usize]),
                }
            }
            for e in 0..m as usize {
                for (col, &k) in cols.iter().zip(dims) {
                    out.push(self.map(r, k, col[e] as f64, coords));
                }
            }
        }
        Ok(out)
    }

    /// The 2D projection onto dimensions `i` and `j` (one point per row, or
    /// per array element for multi-valued dimensions).
    pub fn projection(&self, i: u32, j: u32, coords: Coords) -> Result<Vec<[f64; 2]>> {
        Ok(self
            .gather(&[i, j], coords)?
            .chunks_exact(2)
            .map(|p| [p[0], p[1]])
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
        if dims.is_empty() {
            return Err(invalid("project onto at least one dimension"));
        }
        PointSet::new(dims.len(), self.gather(dims, coords)?)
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
            arrays: self
                .arrays
                .iter()
                .map(|a| {
                    let per = a.len as usize * a.width();
                    ArrayColumn {
                        values: keep
                            .iter()
                            .flat_map(|&r| a.values[r * per..(r + 1) * per].iter().copied())
                            .collect(),
                        ..a.clone()
                    }
                })
                .collect(),
        }
    }

    /// Column names: `d{k}` per dimension, `d{k}[e]` for each element of a
    /// multi-valued dimension.
    fn headers(&self) -> Vec<String> {
        let mut h = Vec::new();
        for k in 0..self.dims {
            match self.multiplicity(k) {
                1 => h.push(format!("d{k}")),
                n => h.extend((0..n).map(|e| format!("d{k}[{e}]"))),
            }
        }
        h
    }

    /// All values of row `r` in [`PointTable::headers`] order.
    fn full_row(&self, r: usize) -> Vec<f32> {
        let mut v = Vec::new();
        for k in 0..self.dims {
            match self.array_of(k) {
                Some(a) => v.extend(a.dim_values(r, k)),
                None => v.push(self.row(r)[k as usize]),
            }
        }
        v
    }

    /// CSV with a header `pixel_x,pixel_y,sample,d0,d1,…` (multi-valued
    /// dimensions as `d5[0],d5[1],…`); values printed with the shortest
    /// representation that parses back to the same `f32`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("pixel_x,pixel_y,sample");
        for h in self.headers() {
            let _ = write!(s, ",{h}");
        }
        s.push('\n');
        for r in 0..self.len() {
            let _ = write!(
                s,
                "{},{},{}",
                self.pixel[r][0], self.pixel[r][1], self.index[r]
            );
            for v in self.full_row(r) {
                let _ = write!(s, ",{v:?}");
            }
            s.push('\n');
        }
        s
    }

    /// JSON: `{"sampler", "spp", "block": {"origin", "size"}, "pattern",
    /// "dims", "columns": [names], "samples": [{"pixel": [x, y], "sample": i,
    /// "values": [...]}]}` with `values` in `columns` order (as in
    /// [`PointTable::to_csv`]) and printed the same way.
    pub fn to_json(&self) -> String {
        let mut s = String::new();
        let cols: Vec<String> = self.headers().iter().map(|h| format!("\"{h}\"")).collect();
        let _ = write!(
            s,
            "{{\n  \"sampler\": \"{}\",\n  \"spp\": {},\n  \"block\": {{\"origin\": [{}, {}], \"size\": [{}, {}]}},\n  \"pattern\": \"{}\",\n  \"dims\": {},\n  \"columns\": [{}],\n  \"samples\": [",
            json_escape(&self.sampler),
            self.spp,
            self.block.origin[0],
            self.block.origin[1],
            self.block.size[0],
            self.block.size[1],
            self.pattern,
            self.dims,
            cols.join(", ")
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
            for (k, v) in self.full_row(r).iter().enumerate() {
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
    use nyquist_sampling::ParamValue;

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
        let a = RequestPattern::parse("a2x16, 1, A1x4").unwrap();
        assert_eq!(
            a.calls,
            vec![Call::Array2d(16), Call::Get1d, Call::Array1d(4)]
        );
        assert_eq!(a.to_string(), "a2x16,1,a1x4");
        assert!(RequestPattern::parse("a2x0").is_err());
        assert!(RequestPattern::parse("a3x4").is_err());
        assert!(RequestPattern::parse("3").is_err());
        assert_eq!(RequestPattern::parse("").unwrap(), RequestPattern::pairs());
    }

    #[test]
    fn pixel_and_dims_parsing() {
        assert_eq!(
            "3,7".parse::<PixelBlock>().unwrap(),
            PixelBlock::pixel([3, 7])
        );
        assert_eq!(
            "4x2".parse::<PixelBlock>().unwrap(),
            PixelBlock::block(4, 2)
        );
        assert_eq!(
            "4x2+10+-3".parse::<PixelBlock>().unwrap(),
            PixelBlock {
                origin: [10, -3],
                size: [4, 2]
            }
        );
        assert!("0x2".parse::<PixelBlock>().is_err());
        assert!("4x".parse::<PixelBlock>().is_err());
        assert!("4x2+1".parse::<PixelBlock>().is_err());
        assert_eq!(parse_dims("7, 8").unwrap(), (7, 8));
        assert!(parse_dims("7").is_err());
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
    fn pattern_then_pairs_cover_the_requested_dimensions() {
        // 1 + 2 + 1 from the pattern (dims 5..9), then get_2d (9, 10) and a
        // final get_1d (11) for 12 dimensions: compare with a direct run.
        let t = random_table(PixelBlock::pixel([0, 0]), 2, 12, "1,2,1");
        let mut s = create_with_spp(
            "random",
            &SamplerParams::new(),
            2,
            SamplerContext::default(),
        )
        .unwrap();
        s.start_pixel([0, 0]);
        s.start_sample(1);
        let cs = s.camera_sample();
        let a = s.get_1d();
        let b = s.get_2d();
        let c = s.get_1d();
        let d = s.get_2d();
        let e = s.get_1d();
        assert_eq!(
            t.row(1),
            &[
                cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1], a, b[0], b[1], c, d[0],
                d[1], e
            ]
        );
    }

    #[test]
    fn shared_layout_arrays_are_multi_valued_dimensions() {
        // The random sampler's default layout: a 2D array of 4 on dims 5–6,
        // then a 1D array of 3 on dim 7, then get calls from dim 8.
        let t = random_table(PixelBlock::pixel([3, 1]), 2, 9, "a2x4,a1x3");
        assert_eq!(t.multiplicity(5), 4);
        assert_eq!(t.multiplicity(7), 3);
        assert_eq!(t.multiplicity(8), 1);
        let mut s = create_with_spp(
            "random",
            &SamplerParams::new(),
            2,
            SamplerContext::default(),
        )
        .unwrap();
        let a = s.request_2d_array(4);
        let b = s.request_1d_array(3);
        s.start_pixel([3, 1]);
        s.start_sample(0);
        s.camera_sample();
        let arr: Vec<[f32; 2]> = s.array_2d(a).to_vec();
        let arr1: Vec<f32> = s.array_1d(b).to_vec();
        assert_eq!(s.current_dimension(), 8);
        let g = s.get_1d();
        // Projection onto the array's dims: 4 points per sample.
        let proj = t.projection(5, 6, Coords::Unit).unwrap();
        assert_eq!(proj.len(), 8);
        for e in 0..4 {
            assert_eq!(proj[e], [arr[e][0] as f64, arr[e][1] as f64]);
        }
        // A single-valued dimension repeats alongside a multi-valued one.
        let mixed = t.projection(8, 7, Coords::Unit).unwrap();
        assert_eq!(mixed.len(), 6);
        assert_eq!(mixed[2], [g as f64, arr1[2] as f64]);
        // Arrays of different lengths cannot be paired.
        assert!(t.projection(5, 7, Coords::Unit).is_err());
        // CSV names every element.
        let header = t.to_csv().lines().next().unwrap().to_string();
        assert!(
            header
                .ends_with(",d5[0],d5[1],d5[2],d5[3],d6[0],d6[1],d6[2],d6[3],d7[0],d7[1],d7[2],d8")
        );
        let csv = t.to_csv();
        let line: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(line.len(), 3 + 5 + 8 + 3 + 1);
        assert_eq!(line[3 + 5 + 1].parse::<f32>().unwrap(), arr[1][0]);
        assert_eq!(
            t.pixel_rows([3, 1]).projection(5, 6, Coords::Unit).unwrap(),
            proj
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
        // The count asked for replaces one in the parameters.
        let p = SamplerParams::new().with("pixelsamples", ParamValue::Int(3));
        let s = create_with_spp("random", &p, 37, SamplerContext::default()).unwrap();
        assert_eq!(s.samples_per_pixel(), 37);
        assert!(
            create_with_spp(
                "nosuch",
                &SamplerParams::new(),
                4,
                SamplerContext::default()
            )
            .is_err()
        );
        // Grid samplers: the most square grid, as `nyquist render --spp` gives (8 → 4 × 2).
        let s = create_with_spp(
            "stratified",
            &SamplerParams::new(),
            8,
            SamplerContext::default(),
        )
        .unwrap();
        assert_eq!(s.samples_per_pixel(), 8);
    }
}
