// pbrcheck's G-buffer pass: each object is rasterized (a plane as a full-screen triangle, every
// other object as the cube that bounds its bounding sphere) and ray cast in the fragment stage,
// so that a sphere is exact, not a tessellation; the depth test keeps the nearest hit. A glTF
// mesh's triangles are rasterized as themselves, and each fragment's ray cast against its
// triangle's plane, so that its depth is the same ray distance. Per pixel: the hit point, the
// normal and the material, and the view vector.

struct Camera {
    eye: vec4<f32>,
    // unit vectors; right.w and up.w are tan(fov/2)·aspect and tan(fov/2)
    right: vec4<f32>,
    up: vec4<f32>,
    forward: vec4<f32>,
    // width, height in pixels
    size: vec4<f32>,
}

// a: (centre, bounding radius), or (point, 0) of a plane; b: (normal, kind), kind 0 a sphere,
// 1 a plane, 2 a disk, 3 a rectangle, 4 a box; c: (material's index, half sizes: a disk's
// radius, a rectangle's half width and height, a box's half extents along right, up, normal);
// d, e: (right, 0), (up, 0) of a rectangle or a box
struct Object {
    a: vec4<f32>,
    b: vec4<f32>,
    c: vec4<f32>,
    d: vec4<f32>,
    e: vec4<f32>,
}

// a glTF triangle in world space: its corners (the material's index in p0.w) and the normal
// at each
struct Triangle {
    p0: vec4<f32>,
    p1: vec4<f32>,
    p2: vec4<f32>,
    n0: vec4<f32>,
    n1: vec4<f32>,
    n2: vec4<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<storage, read> objects: array<Object>;
@group(0) @binding(2) var<storage, read> triangles: array<Triangle>;

struct Varying {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) object: u32,
}

fn corner(i: u32) -> vec3<f32> {
    return vec3<f32>(f32(i & 1u), f32((i >> 1u) & 1u), f32((i >> 2u) & 1u)) * 2.0 - 1.0;
}

// the 12 triangles of a cube over its 8 corners
const CUBE = array<u32, 36>(
    0u, 1u, 3u, 0u, 3u, 2u, 4u, 6u, 7u, 4u, 7u, 5u,
    0u, 4u, 5u, 0u, 5u, 1u, 2u, 3u, 7u, 2u, 7u, 6u,
    0u, 2u, 6u, 0u, 6u, 4u, 1u, 5u, 7u, 1u, 7u, 3u,
);

@vertex
fn vs(@builtin(vertex_index) k: u32, @builtin(instance_index) o: u32) -> Varying {
    let object = objects[o];
    var out: Varying;
    out.object = o;
    if (object.b.w == 1.0) {
        // a full-screen triangle; its other 33 vertices collapse onto one point
        let i = min(k, 3u);
        let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
        out.position = select(vec4<f32>(xy, 0.5, 1.0), vec4<f32>(0.0, 0.0, 0.5, 1.0), k >= 3u);
        return out;
    }
    // a little larger than the bounding sphere's cube, so that no edge pixel is lost
    out.position = clip(object.a.xyz + corner(CUBE[k]) * object.a.w * 1.01);
    return out;
}

// a world-space point in clip space: the pinhole's projection, depth left to the fragment stage
fn clip(q: vec3<f32>) -> vec4<f32> {
    let rel = q - camera.eye.xyz;
    let z = dot(rel, camera.forward.xyz);
    let x = dot(rel, camera.right.xyz) / camera.right.w;
    let y = dot(rel, camera.up.xyz) / camera.up.w;
    return vec4<f32>(x, y, 0.0, z);
}

// the unit direction of the camera ray through a fragment
fn ray(position: vec4<f32>) -> vec3<f32> {
    let ndc = vec2<f32>(2.0 * position.x / camera.size.x - 1.0, 1.0 - 2.0 * position.y / camera.size.y);
    return normalize(camera.forward.xyz + ndc.x * camera.right.w * camera.right.xyz + ndc.y * camera.up.w * camera.up.xyz);
}

@vertex
fn vs_triangle(@builtin(vertex_index) k: u32, @builtin(instance_index) o: u32) -> Varying {
    let t = triangles[o];
    var out: Varying;
    out.object = o;
    out.position = clip(select(select(t.p2.xyz, t.p1.xyz, k == 1u), t.p0.xyz, k == 0u));
    return out;
}

// The ray's hit on the triangle's plane (Möller & Trumbore 1997), its barycentric coordinates
// clamped to the triangle (the rasterizer decided coverage), the normal interpolated there and
// turned toward the viewer, whichever side is seen.
@fragment
fn fs_triangle(in: Varying) -> GBuffer {
    let tri = triangles[in.object];
    let d = ray(in.position);
    let eye = camera.eye.xyz;
    let e1 = tri.p1.xyz - tri.p0.xyz;
    let e2 = tri.p2.xyz - tri.p0.xyz;
    let pv = cross(d, e2);
    let det = dot(e1, pv);
    if (abs(det) < 1e-30) {
        discard;
    }
    let tv = eye - tri.p0.xyz;
    let qv = cross(tv, e1);
    let t = dot(e2, qv) / det;
    if (!(t > 0.0) || t > 1e30) {
        discard;
    }
    let u = clamp(dot(tv, pv) / det, 0.0, 1.0);
    let v = clamp(dot(d, qv) / det, 0.0, 1.0 - u);
    var n = normalize((1.0 - u - v) * tri.n0.xyz + u * tri.n1.xyz + v * tri.n2.xyz);
    n = select(n, -n, dot(n, d) > 0.0);
    var out: GBuffer;
    out.position = vec4<f32>(eye + t * d, 1.0);
    out.normal = vec4<f32>(n, tri.p0.w);
    out.view = vec4<f32>(-d, 0.0);
    out.depth = t / (t + 1.0);
    return out;
}

struct GBuffer {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) view: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs(in: Varying) -> GBuffer {
    let object = objects[in.object];
    let d = ray(in.position);
    let eye = camera.eye.xyz;
    var t = -1.0;
    var n = vec3<f32>(0.0);
    let kind = object.b.w;
    if (kind == 1.0 || kind == 2.0 || kind == 3.0) {
        let denom = dot(d, object.b.xyz);
        t = dot(object.a.xyz - eye, object.b.xyz) / denom;
        n = object.b.xyz;
        let q = eye + t * d - object.a.xyz;
        if (kind == 2.0 && dot(q, q) > object.c.y * object.c.y) {
            discard;
        }
        if (kind == 3.0 && (abs(dot(q, object.d.xyz)) > object.c.y || abs(dot(q, object.e.xyz)) > object.c.z)) {
            discard;
        }
    } else if (kind == 4.0) {
        // the slabs of the box's three axes, in its own frame
        let axes = mat3x3<f32>(object.d.xyz, object.e.xyz, object.b.xyz);
        let o = (eye - object.a.xyz) * axes;
        let raw = d * axes;
        let dl = select(raw, vec3<f32>(1e-30), abs(raw) < vec3<f32>(1e-30));
        let t1 = (-object.c.yzw - o) / dl;
        let t2 = (object.c.yzw - o) / dl;
        let near = min(t1, t2);
        let far = max(t1, t2);
        let t_in = max(max(near.x, near.y), near.z);
        let t_out = min(min(far.x, far.y), far.z);
        if (t_out < max(t_in, 0.0)) {
            discard;
        }
        t = select(t_out, t_in, t_in > 0.0);
        // the face hit: the axis whose slab the ray entered (or left) last
        let at = select(far, near, vec3<bool>(t_in > 0.0));
        let face = vec3<f32>(select(0.0, 1.0, at.x == t), select(0.0, 1.0, at.y == t && at.x != t), select(0.0, 1.0, at.z == t && at.x != t && at.y != t));
        let s = select(vec3<f32>(1.0), vec3<f32>(-1.0), (d * axes) > vec3<f32>(0.0));
        n = axes * (face * select(s, -s, vec3<bool>(t_in <= 0.0)));
    } else {
        let oc = eye - object.a.xyz;
        let b = dot(oc, d);
        let c = dot(oc, oc) - object.a.w * object.a.w;
        let disc = b * b - c;
        if (disc < 0.0) {
            discard;
        }
        t = -b - sqrt(disc);
        if (t <= 0.0) {
            t = -b + sqrt(disc);
        }
        n = normalize(eye + t * d - object.a.xyz);
    }
    if (!(t > 0.0) || t > 1e30) {
        discard;
    }
    var out: GBuffer;
    out.position = vec4<f32>(eye + t * d, 1.0);
    out.normal = vec4<f32>(n, object.c.x);
    out.view = vec4<f32>(-d, 0.0);
    out.depth = t / (t + 1.0);
    return out;
}
