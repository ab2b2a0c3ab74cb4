//! The BVH returns exactly what a brute-force loop over all primitives
//! returns, on random scenes and on the bunny and Buddha scans.

use std::sync::Arc;

use crate::common::{Pcg, scenes};
use glam::Vec3;
use nyquist_scene::mesh::{MeshData, obj::read_obj, ply::read_ply};
use nyquist_scene::shapes::{
    BuiltShape, Disk, Shape, Sphere, TriRay, TriangleMesh, intersect_triangle,
};
use nyquist_scene::{Bvh, HitDetail, Ray, SurfaceInteraction, Transform};

/// Nearest hit over every part of every shape.
fn brute(shapes: &[BuiltShape], ray: &Ray) -> Option<SurfaceInteraction> {
    let mut best: Option<SurfaceInteraction> = None;
    let mut r = *ray;
    let tr = TriRay::new(ray);
    for (si, s) in shapes.iter().enumerate() {
        match s {
            BuiltShape::Mesh(m) => {
                let mut tri = None;
                for k in 0..m.triangle_count() as u32 {
                    if let Some((t, b)) = intersect_triangle(&tr, r.t_max, &m.triangle_vertices(k))
                    {
                        r.t_max = t;
                        tri = Some((k, t, b));
                    }
                }
                if let Some((k, t, b)) = tri {
                    let mut h = m.interaction(k, ray, t, b);
                    h.shape_id = si as u32;
                    best = Some(h);
                }
            }
            BuiltShape::Single(sh) => {
                if let Some(mut h) = sh.intersect(&r) {
                    h.shape_id = si as u32;
                    r.t_max = h.t;
                    best = Some(h);
                }
            }
        }
    }
    best
}

fn check_against_brute(shapes: &[BuiltShape], rays: &[Ray]) -> usize {
    let bvh = Bvh::build(shapes);
    assert_eq!(
        bvh.primitive_count(),
        shapes.iter().map(|s| s.part_count()).sum::<usize>()
    );
    let mut hits = 0;
    for ray in rays {
        let a = bvh.intersect(ray);
        // The 8-wide traversal finds exactly the binary one's hit.
        assert_eq!(a, bvh.intersect_binary(ray), "8-wide vs binary for {ray:?}");
        // Without the normal derivatives or the quadrics' (u, v): those
        // zero (meshes and whole shapes alike leave out the derivatives;
        // meshes keep their (u, v)), the same interaction otherwise.
        assert_eq!(bvh.intersect_with(ray, HitDetail::ALL), a);
        for (normal_derivatives, uv, dpdv) in (0..8).map(|i| (i & 1 != 0, i & 2 != 0, i & 4 != 0)) {
            let detail = HitDetail {
                normal_derivatives,
                uv,
                dpdv,
            };
            let lean = bvh.intersect_with(ray, detail);
            // A sphere's dpdv is left out (zero) unless asked for or
            // needed by the normal derivatives (the shapes' own test
            // checks which shape); every other shape's is kept.
            if let (Some(l), Some(h)) = (&lean, &a) {
                let kept = dpdv || normal_derivatives;
                assert!(
                    l.dpdv == h.dpdv || (!kept && l.dpdv == Vec3::ZERO),
                    "{detail:?} for {ray:?}"
                );
            }
            let want = a.map(|h| {
                let whole_shape = matches!(shapes[h.shape_id as usize], BuiltShape::Single(_));
                SurfaceInteraction {
                    dndu: if normal_derivatives {
                        h.dndu
                    } else {
                        Vec3::ZERO
                    },
                    dndv: if normal_derivatives {
                        h.dndv
                    } else {
                        Vec3::ZERO
                    },
                    uv: if uv || !whole_shape { h.uv } else { [0.0; 2] },
                    dpdv: lean.as_ref().map_or(h.dpdv, |l| l.dpdv),
                    ..h
                }
            });
            assert_eq!(lean, want, "{detail:?} for {ray:?}");
        }
        // The hit without its interaction is the same hit.
        let h = bvh.intersect_hit(ray);
        assert_eq!(
            h.map(|h| (h.t, h.shape, h.sub)),
            a.as_ref().map(|a| (a.t, a.shape_id, a.sub_index)),
            "intersect_hit vs intersect for {ray:?}"
        );
        let b = brute(shapes, ray);
        assert_eq!(bvh.intersect_p(ray), b.is_some());
        match (a, b) {
            (None, None) => {}
            (Some(a), Some(b)) => {
                hits += 1;
                assert_eq!(a.t, b.t, "nearest t differs for {ray:?}");
                if a.shape_id != b.shape_id || a.sub_index != b.sub_index {
                    // A tie on a shared edge: same t, same point.
                    assert!((a.p - b.p).length() <= 1e-5 * (1.0 + a.p.length()));
                } else {
                    assert_eq!(a.p, b.p);
                    assert_eq!(a.n, b.n);
                }
            }
            (a, b) => panic!(
                "bvh {:?} vs brute {:?} for {ray:?}",
                a.map(|h| h.t),
                b.map(|h| h.t)
            ),
        }
        // A shadow ray stopping before the nearest hit sees nothing.
        if let Some(h) = a {
            let short = Ray {
                t_max: h.t * 0.999,
                ..*ray
            };
            assert!(!bvh.intersect_p(&short));
        }
    }
    hits
}

/// Rays from a sphere around the bounds towards random points inside them.
fn rays_at(b: nyquist_scene::Bounds3, n: usize, seed: u64) -> Vec<Ray> {
    let mut rng = Pcg::new(seed);
    let (c, r) = b.bounding_sphere();
    (0..n)
        .map(|_| {
            let o = c + rng.dir() * r * 1.5;
            let target = rng.in_box(b.min, b.max);
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

fn mesh(data: MeshData, xf: Transform) -> BuiltShape {
    BuiltShape::Mesh(Arc::new(TriangleMesh::new(data, &xf, false).unwrap()))
}

/// An `n` x `n` grid of unit quads (two triangles each) in the plane z = 0,
/// from the origin to (n, n).
fn unit_grid(n: u32) -> Vec<BuiltShape> {
    let mut positions = Vec::new();
    for y in 0..=n {
        for x in 0..=n {
            positions.push(Vec3::new(x as f32, y as f32, 0.0));
        }
    }
    let mut indices = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let v = y * (n + 1) + x;
            indices.extend_from_slice(&[v, v + 1, v + n + 2, v, v + n + 2, v + n + 1]);
        }
    }
    vec![triangles(positions, indices)]
}

/// A mesh of `positions` and triangle `indices`, in world space.
fn triangles(positions: Vec<Vec3>, indices: Vec<u32>) -> BuiltShape {
    mesh(
        MeshData {
            positions,
            indices,
            ..Default::default()
        },
        Transform::IDENTITY,
    )
}

#[test]
fn random_scene_matches_brute_force() {
    let mut rng = Pcg::new(11);
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for t in 0..3000u32 {
        let c = rng.in_box(Vec3::splat(-10.0), Vec3::splat(10.0));
        let s = rng.range(0.05, 2.0);
        for _ in 0..3 {
            positions.push(c + rng.dir() * s);
        }
        indices.extend_from_slice(&[3 * t, 3 * t + 1, 3 * t + 2]);
    }
    let mut shapes = vec![mesh(
        MeshData {
            positions,
            indices,
            ..Default::default()
        },
        Transform::IDENTITY,
    )];
    for _ in 0..40 {
        let c = rng.in_box(Vec3::splat(-10.0), Vec3::splat(10.0));
        let xf = Transform::translate(c);
        let s: Arc<dyn Shape> = if rng.f32() < 0.5 {
            Arc::new(Sphere::new(
                &xf,
                false,
                rng.range(0.2, 1.5),
                -2.0,
                2.0,
                360.0,
            ))
        } else {
            Arc::new(Disk::new(&xf, false, 0.0, rng.range(0.2, 1.5), 0.0, 360.0))
        };
        shapes.push(BuiltShape::Single(s));
    }
    let b = shapes
        .iter()
        .fold(nyquist_scene::Bounds3::EMPTY, |b, s| b.union(s.bounds()));
    let rays = rays_at(b, 3000, 12);
    let hits = check_against_brute(&shapes, &rays);
    assert!(hits > 1000, "only {hits} hits");
    let bvh = Bvh::build(&shapes);
    assert!(bvh.bounds().min.cmple(b.min).all() && bvh.bounds().max.cmpge(b.max).all());
}

/// A scene as small as the shipped open scenes (a ground quad, a light
/// quad, a sphere): the 8-wide root's children are all leaves, so a ray
/// that enters one of them is answered by that leaf's test alone, without
/// the traversal stack; nearest and any-hit queries still match brute force.
#[test]
fn small_scene_with_only_leaves_below_the_root_matches_brute_force() {
    let quad = |y: f32, half: f32, up: bool| {
        let mut positions = vec![
            Vec3::new(-half, y, -half),
            Vec3::new(half, y, -half),
            Vec3::new(half, y, half),
            Vec3::new(-half, y, half),
        ];
        if !up {
            positions.reverse();
        }
        mesh(
            MeshData {
                positions,
                indices: vec![0, 1, 2, 0, 2, 3],
                ..Default::default()
            },
            Transform::IDENTITY,
        )
    };
    let sphere: Arc<dyn Shape> = Arc::new(Sphere::new(
        &Transform::translate(Vec3::new(0.0, 1.0, 0.0)),
        false,
        1.0,
        -1.0,
        1.0,
        360.0,
    ));
    let shapes = vec![
        quad(0.0, 10.0, true),
        quad(4.0, 0.8, false),
        BuiltShape::Single(sphere),
    ];
    let bvh = Bvh::build(&shapes);
    let b = bvh.bounds();
    let mut rays = rays_at(b, 2000, 31);
    // Rays from points on the ground, up and towards the light (shadow-ray
    // like), and from the sphere's top outwards.
    let mut rng = Pcg::new(32);
    for _ in 0..2000 {
        let o = Vec3::new(rng.range(-9.0, 9.0), 1e-3, rng.range(-9.0, 9.0));
        let target = rng.in_box(Vec3::new(-0.8, 4.0, -0.8), Vec3::new(0.8, 4.0, 0.8));
        rays.push(Ray::new(o, (target - o).normalize()));
        rays.push(Ray::new(Vec3::new(0.0, 2.001, 0.0), rng.dir()));
    }
    let mut one_leaf = 0;
    for ray in &rays {
        let (nodes, leaves) = bvh.nearest_work(ray, false);
        assert!(
            nodes <= 1,
            "{nodes} nodes tested: the root is not the only inner node"
        );
        one_leaf += (leaves == 1) as usize;
    }
    assert!(
        one_leaf > 500,
        "only {one_leaf} rays enter exactly one leaf"
    );
    let hits = check_against_brute(&shapes, &rays);
    assert!(hits > 2000, "only {hits} hits");
}

#[test]
fn empty_and_degenerate_scenes() {
    let bvh = Bvh::build(&[]);
    assert!(bvh.intersect(&Ray::new(Vec3::ZERO, Vec3::Z)).is_none());
    assert!(!bvh.intersect_p(&Ray::new(Vec3::ZERO, Vec3::Z)));
    assert_eq!(bvh.primitive_count(), 0);
    // Many coincident triangles (identical centroids) still build and hit.
    let data = MeshData {
        positions: vec![
            Vec3::new(-1.0, -1.0, 5.0),
            Vec3::new(1.0, -1.0, 5.0),
            Vec3::new(0.0, 1.0, 5.0),
        ],
        indices: [0u32, 1, 2].repeat(100),
        ..Default::default()
    };
    let bvh = Bvh::build(&[mesh(data, Transform::IDENTITY)]);
    let h = bvh.intersect(&Ray::new(Vec3::ZERO, Vec3::Z)).unwrap();
    assert_eq!(h.t, 5.0);
    // Of the 100 equal-t candidates both traversals pick the same one.
    assert_eq!(
        Some(h),
        bvh.intersect_binary(&Ray::new(Vec3::ZERO, Vec3::Z))
    );
}

/// Nearest hits through the 8-wide tree are bit-identical to the binary
/// tree's (same primitive on equal-t ties) for rays from inside the Buddha's
/// bounds in every octant, axis-aligned rays (zero direction components)
/// and rays grazing a grid of coplanar quads that share edges.
#[test]
fn wide_traversal_matches_binary_exactly() {
    let data = read_obj(&scenes().join("meshes/buddha.obj")).unwrap();
    let buddha = vec![mesh(data, Transform::rotate(30.0, Vec3::Y).unwrap())];
    let bvh = Bvh::build(&buddha);
    let b = bvh.bounds();
    let mut rng = Pcg::new(41);
    let mut hits = 0;
    for k in 0..20_000 {
        let o = rng.in_box(b.min, b.max);
        let d = if k % 4 == 0 {
            // Axis-aligned, either sign.
            let mut d = Vec3::ZERO;
            d[k / 4 % 3] = if k % 8 == 0 { 1.0 } else { -1.0 };
            d
        } else {
            rng.dir()
        };
        let ray = Ray::new(o, d);
        let a = bvh.intersect(&ray);
        hits += a.is_some() as usize;
        assert_eq!(a, bvh.intersect_binary(&ray), "{ray:?}");
    }
    assert!(hits > 10_000, "only {hits} hits");
    // A 40 x 40 grid of unit quads in z = 0: rays through vertices and
    // edges hit two to six triangles at the same t.
    let n = 40u32;
    let bvh = Bvh::build(&unit_grid(n));
    let mut hits = 0;
    for _ in 0..20_000 {
        let target = Vec3::new(
            (rng.range(0.0, n as f32) * 2.0).round() / 2.0,
            (rng.range(0.0, n as f32) * 2.0).round() / 2.0,
            0.0,
        );
        let o = target + rng.dir() * 7.0;
        let ray = Ray::new(o, target - o);
        let a = bvh.intersect(&ray);
        hits += a.is_some() as usize;
        assert_eq!(a, bvh.intersect_binary(&ray), "{ray:?}");
    }
    assert!(hits > 15_000, "only {hits} hits");
}

#[test]
fn bunny_matches_brute_force() {
    let data = read_ply(&scenes().join("meshes/bunny.ply")).unwrap();
    assert_eq!(data.positions.len(), 35_947);
    assert_eq!(data.triangle_count(), 69_451);
    let shapes = vec![mesh(data, Transform::IDENTITY)];
    let rays = rays_at(shapes[0].bounds(), 1500, 21);
    let hits = check_against_brute(&shapes, &rays);
    assert!(hits > 500, "only {hits} hits");
}

#[test]
fn buddha_matches_brute_force() {
    let data = read_obj(&scenes().join("meshes/buddha.obj")).unwrap();
    assert_eq!(data.triangle_count(), 100_000);
    let xf = Transform::rotate(30.0, Vec3::Y).unwrap();
    let shapes = vec![mesh(data, xf)];
    let rays = rays_at(shapes[0].bounds(), 1000, 31);
    let hits = check_against_brute(&shapes, &rays);
    assert!(hits > 300, "only {hits} hits");
}

#[test]
fn no_self_intersection_on_the_buddha() {
    // Rays spawned from hits in random directions never report a hit at
    // t ≈ 0 on the triangle they left.
    let data = read_obj(&scenes().join("meshes/buddha.obj")).unwrap();
    let shapes = vec![mesh(data, Transform::scale(Vec3::splat(0.1)).unwrap())];
    let bvh = Bvh::build(&shapes);
    let mut rng = Pcg::new(41);
    let rays = rays_at(bvh.bounds(), 4000, 42);
    let mut checked = 0;
    for ray in &rays {
        let Some(h) = bvh.intersect(ray) else {
            continue;
        };
        let mut d = rng.dir();
        if d.dot(h.n) * h.wo.dot(h.n) < 0.0 {
            d = -d; // leave on the side the ray came from (reflection)
        }
        let r = h.spawn_ray(d);
        if let Some(h2) = bvh.intersect(&r) {
            assert!(
                !(h2.sub_index == h.sub_index && h2.shape_id == h.shape_id),
                "re-hit its own triangle at t = {}",
                h2.t
            );
        }
        checked += 1;
    }
    assert!(checked > 1000);
}

/// A ground quad (the Killeroo scene's, ±1000 units), spheres resting on it
/// and a small disk light: shadow rays from every camera hit to points on
/// the light are blocked only by the spheres, never by the surface they
/// leave (no shadow acne), even at grazing angles.
#[test]
fn no_shadow_acne_on_a_study_like_scene() {
    use nyquist_scene::ParamSet;
    use nyquist_scene::params::ParamData;
    use nyquist_scene::scene_desc::{NamedDesc, ShapeDesc};
    use nyquist_scene::shapes::create_shape;
    let desc = |kind: &str, ps: ParamSet, xf: Transform| ShapeDesc {
        desc: NamedDesc::new(kind).with_params(ps),
        object_to_world: xf,
        reverse_orientation: false,
        material: 0,
        area_light: None,
        medium_interface: None,
    };
    let mut w = Vec::new();
    let ground = create_shape(
        &desc(
            "trianglemesh",
            ParamSet::new()
                .with(
                    "P",
                    ParamData::Point3(vec![
                        [-1000.0, -1000.0, 0.0],
                        [1000.0, -1000.0, 0.0],
                        [1000.0, 1000.0, 0.0],
                        [-1000.0, 1000.0, 0.0],
                    ]),
                )
                .with("indices", ParamData::Int(vec![0, 1, 2, 2, 3, 0]))
                .with(
                    "uv",
                    ParamData::Float(vec![0.0, 0.0, 5.0, 0.0, 5.0, 5.0, 0.0, 5.0]),
                ),
            Transform::IDENTITY,
        ),
        &mut w,
    )
    .unwrap();
    let mut shapes = vec![ground];
    for (x, y, r) in [(0.0, 0.0, 30.0), (80.0, -40.0, 12.0), (-60.0, 50.0, 20.0)] {
        shapes.push(
            create_shape(
                &desc(
                    "sphere",
                    ParamSet::new().with("radius", ParamData::Float(vec![r])),
                    Transform::translate(Vec3::new(x as f32, y as f32, r as f32)),
                ),
                &mut w,
            )
            .unwrap(),
        );
    }
    let light = create_shape(
        &desc(
            "disk",
            ParamSet::new().with("radius", ParamData::Float(vec![3.0])),
            Transform::translate(Vec3::new(20.0, 10.0, 150.0))
                .then_after(&Transform::rotate(180.0, Vec3::X).unwrap()),
        ),
        &mut w,
    )
    .unwrap();
    let bvh = Bvh::build(&shapes);
    let BuiltShape::Single(light) = light else {
        panic!()
    };
    let mut rng = Pcg::new(99);
    let eye = Vec3::new(400.0, 20.0, 30.0);
    let mut ground_hits = 0;
    for _ in 0..20000 {
        // Directions from the eye towards the ground, many near grazing.
        let target = Vec3::new(rng.range(-900.0, 900.0), rng.range(-900.0, 900.0), 0.0);
        let Some(h) = bvh.intersect(&Ray::new(eye, (target - eye).normalize())) else {
            continue;
        };
        let l = light.sample_area(rng.u2());
        let shadow = h.spawn_ray_to_surface(l.p, l.p_error, l.n);
        let blocked = bvh.intersect(&shadow);
        if let Some(b) = blocked {
            // A sphere may shadow itself only where it faces away from the
            // light (an attached shadow), never by re-hitting at its start.
            if b.shape_id == h.shape_id {
                assert!(
                    h.n.dot(l.p - h.p) < 0.0,
                    "shadow ray from shape {} re-hit it at t = {} facing the light",
                    h.shape_id,
                    b.t
                );
            }
            assert_ne!(b.shape_id, 0, "the ground cannot shadow itself");
        }
        assert_eq!(bvh.intersect_p(&shadow), blocked.is_some());
        if h.shape_id == 0 {
            ground_hits += 1;
        }
    }
    assert!(ground_hits > 5000, "{ground_hits}");
}

#[test]
fn memory_per_triangle_is_exact_for_the_mesh_and_linear_for_the_bvh() {
    // A grid of n × n quads (2 n² triangles, (n + 1)² vertices, positions only).
    let grid = |n: u32| {
        let positions: Vec<Vec3> = (0..=n)
            .flat_map(|y| (0..=n).map(move |x| Vec3::new(x as f32, y as f32, 0.0)))
            .collect();
        let mut indices = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let v = y * (n + 1) + x;
                indices.extend_from_slice(&[v, v + 1, v + n + 2, v, v + n + 2, v + n + 1]);
            }
        }
        Arc::new(
            TriangleMesh::new(
                MeshData {
                    positions,
                    indices,
                    ..Default::default()
                },
                &Transform::IDENTITY,
                false,
            )
            .unwrap(),
        )
    };
    let per_triangle = |n: u32| {
        let m = grid(n);
        let vertices = ((n + 1) * (n + 1)) as usize;
        let triangles = (2 * n * n) as usize;
        assert_eq!(
            m.memory_bytes(),
            std::mem::size_of::<TriangleMesh>() + 12 * vertices + 12 * triangles,
            "positions (3 floats) and indices (3 u32) per triangle, n = {n}"
        );
        let bvh = Bvh::build(&[BuiltShape::Mesh(m)]);
        assert_eq!(bvh.primitive_count(), triangles);
        // at least the packed copy of each triangle's three vertices
        assert!(bvh.memory_bytes() > 36 * triangles);
        bvh.memory_bytes() as f64 / triangles as f64
    };
    // The BVH's bytes per triangle do not grow with the mesh: within 5 %
    // from 512 to 131,072 triangles (73.1–73.7 bytes). (The greedy collapse
    // that the SAH-optimal one replaced swung by 1.38× with the binary
    // depth modulo 3.)
    let sizes: Vec<f64> = [16, 32, 64, 128, 256].map(per_triangle).to_vec();
    let (lo, hi) = sizes
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &b| (lo.min(b), hi.max(b)));
    assert!(hi / lo < 1.05, "bytes per triangle {sizes:?}");
}

#[test]
fn traversal_work_counts_nodes_and_leaves() {
    // 800 triangles: several levels.
    let bvh = Bvh::build(&unit_grid(20));
    // Leaving the grid's plane: the root's test only, in either order.
    let away = Ray::new(Vec3::new(5.5, 5.5, 1.0), Vec3::Z);
    assert_eq!(bvh.nearest_work(&away, false), (1, 0));
    assert_eq!(bvh.nearest_work(&away, true), (1, 0));
    // Straight down onto one quad: a node below the root and a leaf, in
    // either order (a ray that enters one child of each node has no choice
    // of order); the hit is the query's.
    let down = Ray::new(Vec3::new(7.25, 3.75, 1.0), -Vec3::Z);
    assert!(
        bvh.intersect(&down)
            .is_some_and(|h| (h.t - 1.0).abs() < 1e-6)
    );
    let (nodes, leaves) = bvh.nearest_work(&down, false);
    assert!(nodes >= 2 && leaves >= 1, "{nodes} nodes {leaves} leaves");
    assert_eq!(bvh.nearest_work(&down, true), (nodes, leaves));
}

/// Quads (two triangles each) as one mesh: the corners of each quad in order.
fn quads(corners: &[[Vec3; 4]]) -> BuiltShape {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for q in corners {
        let v = positions.len() as u32;
        positions.extend_from_slice(q);
        indices.extend_from_slice(&[v, v + 1, v + 2, v, v + 2, v + 3]);
    }
    triangles(positions, indices)
}

/// Four triangles fit one leaf, but a room's floor and ceiling (whose box
/// is the room) get a leaf each, so that a ray between them tests neither;
/// four neighbouring triangles of a strip stay one leaf.
#[test]
fn far_apart_parts_get_leaves_of_their_own() {
    let plane = |y: f32| {
        [
            Vec3::new(-1.0, y, -1.0),
            Vec3::new(1.0, y, -1.0),
            Vec3::new(1.0, y, 3.0),
            Vec3::new(-1.0, y, 3.0),
        ]
    };
    let room = Bvh::build(&[quads(&[plane(0.0), plane(2.0)])]);
    assert_eq!(room.node_count(), 3);
    let mut up = Ray::new(Vec3::new(0.3, 0.01, 0.4), Vec3::Y);
    up.t_max = 1.5;
    assert_eq!(room.nearest_work(&up, false), (1, 0));
    up.t_max = f32::INFINITY;
    assert!(
        room.intersect(&up)
            .is_some_and(|h| (h.t - 1.99).abs() < 1e-5)
    );
    let square = |x: f32| {
        [
            Vec3::new(x, 0.0, 0.0),
            Vec3::new(x + 1.0, 0.0, 0.0),
            Vec3::new(x + 1.0, 1.0, 0.0),
            Vec3::new(x, 1.0, 0.0),
        ]
    };
    assert_eq!(
        Bvh::build(&[quads(&[square(0.0), square(1.0)])]).node_count(),
        1
    );
}

/// A ray leaving a ground quad at y = 0 starts exactly on the plane (the
/// hit point's error bound along the normal is zero, so the offset is
/// zero): the leaf holding the quad, whose box it leaves at distance 0, is
/// not tested, by nearest-hit or shadow queries — and the hits are those of
/// the binary tree, which still tests it.
#[test]
fn rays_leaving_a_plane_at_zero_do_not_test_its_leaf() {
    let plane = |y: f32, size: f32| {
        [
            Vec3::new(-size, y, -size),
            Vec3::new(size, y, -size),
            Vec3::new(size, y, size),
            Vec3::new(-size, y, size),
        ]
    };
    // The ground and a small quad far above it: a root and two leaves.
    let scene = Bvh::build(&[quads(&[plane(0.0, 10.0), plane(4.0, 0.8)])]);
    let down = Ray::new(Vec3::new(0.3, 2.0, 0.7), Vec3::new(0.1, -1.0, 0.2));
    let ground = scene.intersect(&down).expect("the ground is hit");
    assert_eq!((ground.p.y, ground.p_error.y), (0.0, 0.0));
    for d in [Vec3::new(0.2, 1.0, -0.1), Vec3::new(0.0, 1.0, 0.0)] {
        let up = ground.spawn_ray(d);
        assert_eq!(up.o.y, 0.0, "the offset along the normal is zero");
        assert_eq!(scene.nearest_work(&up, false), (1, 0));
        assert!(scene.intersect(&up).is_none());
        assert!(scene.intersect_binary(&up).is_none());
        assert!(!scene.intersect_p(&up));
    }
    // Towards the small quad: only its leaf, and its hit.
    let to_light = ground.spawn_ray(Vec3::new(-0.3, 4.0, -0.7) - ground.p);
    assert_eq!(scene.nearest_work(&to_light, false), (1, 1));
    let hit = scene.intersect(&to_light).expect("the small quad is hit");
    assert_eq!(hit.sub_index / 2, 1);
    assert_eq!(
        scene
            .intersect_binary(&to_light)
            .map(|h| (h.t, h.sub_index)),
        Some((hit.t, hit.sub_index))
    );
    let mut shadow = ground.spawn_ray_to(Vec3::new(-0.3, 4.0, -0.7));
    assert!(!scene.intersect_p(&shadow));
    shadow.t_max = 1.5;
    assert!(scene.intersect_p(&shadow));
}
