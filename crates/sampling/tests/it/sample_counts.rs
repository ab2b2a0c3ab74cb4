//! The one rule for samples per pixel (registry): what count a sampler's
//! parameters give, how an outside count N becomes its parameters, and that
//! the registry's account agrees with the samplers it creates.

use nyquist_sampling::registry::{COUNT_PARAMS, DEFAULT_SPP, MAX_GRID_SIDE};
use nyquist_sampling::{
    ParamValue, SampleCountRule, SamplerContext, SamplerParams, create_sampler, find_sampler,
    most_square_grid, sampler_infos, set_spp,
};

fn int(name: &str, v: i64) -> SamplerParams {
    SamplerParams::new().with(name, ParamValue::Int(v))
}

#[test]
fn most_square_grid_is_pbrt_v4s_factoring() {
    // pbrt-v4 (StratifiedSampler::Create with --spp): y = the largest divisor ≤ √N, x = N / y.
    let cases = [
        (1, [1, 1]),
        (2, [2, 1]),
        (3, [3, 1]),
        (4, [2, 2]),
        (6, [3, 2]),
        (7, [7, 1]),
        (8, [4, 2]),
        (12, [4, 3]),
        (16, [4, 4]),
        (18, [6, 3]),
        (32, [8, 4]),
        (36, [6, 6]),
        (128, [16, 8]),
        (1024, [32, 32]),
    ];
    for (n, g) in cases {
        assert_eq!(most_square_grid(n), g, "N = {n}");
    }
    for n in 1..=2000u32 {
        let [x, y] = most_square_grid(n);
        assert_eq!(x * y, n);
        assert!(x >= y);
        // No divisor of n lies strictly between y and √n.
        assert!(((y + 1)..=n.isqrt()).all(|d| n % d != 0), "N = {n}");
    }
}

#[test]
fn an_outside_count_replaces_the_parameters_count() {
    // The scene's 4 × 4 grid and --spp 4: a 2 × 2 grid, no "disagrees" error.
    let mut p = int("xsamples", 4).with("ysamples", ParamValue::Int(4));
    let l = set_spp("stratified", &mut p, 4).unwrap();
    assert_eq!(l.grid, Some([2, 2]));
    assert_eq!(l.note(), None);
    let s = create_sampler("stratified", &p, SamplerContext::default()).unwrap();
    assert_eq!(s.samples_per_pixel(), 4);
    // A non-square N: the grid chosen is said.
    let mut p = int("pixelsamples", 9);
    let l = set_spp("jittered", &mut p, 8).unwrap();
    assert_eq!((l.sampler, l.spp, l.grid), ("stratified", 8, Some([4, 2])));
    assert_eq!(
        l.note().unwrap(),
        "sampler \"stratified\": 8 samples per pixel as a 4 × 2 grid (xsamples × ysamples; 8 is not a square)"
    );
    assert_eq!(p.get("pixelsamples"), None);
    // pbrt-v1/v2's random sampler with xsamples × ysamples gets pixelsamples instead.
    let mut p = int("xsamples", 2).with("ysamples", ParamValue::Int(2));
    let l = set_spp("random", &mut p, 8).unwrap();
    assert_eq!((l.spp, l.grid), (8, None));
    assert_eq!(
        p.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        ["pixelsamples"]
    );
    // A power-of-two sampler says how it rounds.
    let mut p = SamplerParams::new();
    let l = set_spp("zsobol", &mut p, 6).unwrap();
    assert_eq!(l.spp, 8);
    assert_eq!(
        l.note().unwrap(),
        "sampler \"zsobol\": 6 samples per pixel rounded up to 8 (a power of two)"
    );
    // Counts no grid can hold, and unknown samplers, are errors.
    let big_prime = 65_521;
    let e = set_spp("stratified", &mut SamplerParams::new(), big_prime).unwrap_err();
    assert!(e.to_string().contains("65521 × 1 grid"), "{e}");
    assert!(big_prime > MAX_GRID_SIDE);
    assert!(set_spp("random", &mut SamplerParams::new(), 0).is_err());
    let e = set_spp("hamersley", &mut SamplerParams::new(), 4).unwrap_err();
    assert!(
        e.to_string().contains("did you mean \"hammersley\"?"),
        "{e}"
    );
}

#[test]
fn the_registry_knows_the_count_every_sampler_takes() {
    let ctx = SamplerContext {
        resolution: [8, 8],
        seed: 1,
    };
    for info in sampler_infos() {
        // Every sampler's count parameters are among COUNT_PARAMS, and it takes pixelsamples.
        assert!(info.takes("pixelsamples"), "{}", info.name);
        assert_eq!(
            info.takes("xsamples"),
            info.takes("ysamples"),
            "{}",
            info.name
        );
        assert_eq!(
            info.count == SampleCountRule::Grid,
            info.count_params().len() == 3 && info.name != "random"
        );
        // Silent parameters: DEFAULT_SPP.
        let silent = SamplerParams::new();
        assert_eq!(
            info.requested_spp(&silent).unwrap(),
            DEFAULT_SPP,
            "{}",
            info.name
        );
        for n in 1..=70u32 {
            let mut p = SamplerParams::new();
            let l = set_spp(info.name, &mut p, n).unwrap();
            assert!(p.iter().all(|(k, _)| COUNT_PARAMS.contains(&k)));
            let s = create_sampler(info.name, &p, ctx).unwrap();
            assert_eq!(s.samples_per_pixel(), l.spp, "{} N = {n}", info.name);
            assert_eq!(info.spp(&p).unwrap(), l.spp, "{} N = {n}", info.name);
            assert_eq!(info.requested_spp(&p).unwrap(), n, "{} N = {n}", info.name);
            // The parameters' own count, read back, gives the same sampler count.
            let p = int("pixelsamples", n as i64);
            let s = create_sampler(info.name, &p, ctx).unwrap();
            assert_eq!(
                info.spp(&p).unwrap(),
                s.samples_per_pixel(),
                "{} {n}",
                info.name
            );
        }
    }
    // pbrt-v1/v2 forms: xsamples × ysamples for random and stratified; a grid default of 4.
    let p = int("xsamples", 3).with("ysamples", ParamValue::Int(5));
    assert_eq!(
        find_sampler("random").unwrap().requested_spp(&p).unwrap(),
        15
    );
    assert_eq!(
        find_sampler("stratified")
            .unwrap()
            .requested_spp(&p)
            .unwrap(),
        15
    );
    assert_eq!(
        find_sampler("stratified")
            .unwrap()
            .requested_spp(&int("xsamples", 2))
            .unwrap(),
        8
    );
    // The parameter tables' text agrees with DEFAULT_SPP.
    let pixelsamples = find_sampler("halton")
        .unwrap()
        .params
        .iter()
        .find(|p| p.name == "pixelsamples");
    assert_eq!(pixelsamples.unwrap().default, DEFAULT_SPP.to_string());
}

#[test]
fn unknown_names_get_a_suggestion() {
    let e = find_sampler("stratifed").unwrap_err().to_string();
    assert!(
        e.starts_with(
            "unknown sampler \"stratifed\"; did you mean \"stratified\"? (known samplers: random,"
        ),
        "{e}"
    );
    let e = find_sampler("qwerty").unwrap_err().to_string();
    assert!(
        e.starts_with("unknown sampler \"qwerty\" (known samplers:"),
        "{e}"
    );
    let e = create_sampler("halton", &int("pixelsample", 4), SamplerContext::default())
        .err()
        .unwrap()
        .to_string();
    assert_eq!(
        e,
        "sampler \"halton\" has no parameter \"pixelsample\"; did you mean \"pixelsamples\"? (its parameters: pixelsamples, seed)"
    );
}
