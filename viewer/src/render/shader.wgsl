// Instanced cuboids and the ground grid (docs/ARCHITECTURE.md, "The viewer").

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // xyz: direction towards the key light; w unused.
    light: vec4<f32>,
    // xy: ground centre, z: ground height, w: half extent of the ground square.
    ground: vec4<f32>,
    // x: 1 to draw block edges; y: grid spacing [m].
    options: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct BlockOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    // Position in the unit cube, -1..1 per axis.
    @location(1) local: vec3<f32>,
    @location(2) half_extents: vec3<f32>,
    @location(3) colour: vec4<f32>,
    @location(4) world: vec3<f32>,
};

fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

@vertex
fn vs_block(
    @location(0) corner: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) centre: vec3<f32>,
    @location(3) half_extents: vec3<f32>,
    @location(4) orientation: vec4<f32>,
    @location(5) colour: vec4<f32>,
) -> BlockOut {
    var out: BlockOut;
    let world = centre + rotate(orientation, corner * half_extents);
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.normal = rotate(orientation, normal);
    out.local = corner;
    out.half_extents = half_extents;
    out.colour = colour;
    out.world = world;
    return out;
}

// Key light, a sky/ground hemisphere and a weak fill from the eye: the three visible
// faces of a box get three clearly different shades.
fn shade(albedo: vec3<f32>, n: vec3<f32>, world: vec3<f32>) -> vec3<f32> {
    let l = normalize(globals.light.xyz);
    let key = max(dot(n, l), 0.0);
    let hemi = mix(0.45, 1.0, n.z * 0.5 + 0.5);
    let v = normalize(globals.eye.xyz - world);
    let fill = max(dot(n, v), 0.0);
    return albedo * (0.30 * hemi + 0.62 * key + 0.12 * fill);
}

@fragment
fn fs_block(in: BlockOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    var c = shade(in.colour.rgb, n, in.world);
    if (in.colour.a > 0.5) {
        // Selected: lift towards a cyan highlight.
        c = mix(c, vec3<f32>(0.1, 0.8, 1.0), 0.55);
    }
    if (globals.options.x > 0.5) {
        // Distance to the face's border in metres along the two in-plane axes.
        let a = abs(in.local);
        let d = (vec3<f32>(1.0) - a) * in.half_extents;
        // The axis along the face normal has d ≈ 0: ignore it.
        var m = 1.0e9;
        if (a.x < 0.999) { m = min(m, d.x / max(fwidth(d.x), 1.0e-6)); }
        if (a.y < 0.999) { m = min(m, d.y / max(fwidth(d.y), 1.0e-6)); }
        if (a.z < 0.999) { m = min(m, d.z / max(fwidth(d.z), 1.0e-6)); }
        let edge = 1.0 - smoothstep(0.5, 1.5, m);
        c = mix(c, c * 0.35, edge);
    }
    return vec4<f32>(c, 1.0);
}

struct GroundOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_ground(@builtin(vertex_index) i: u32) -> GroundOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let xy = globals.ground.xy + corners[i] * globals.ground.w;
    let world = vec3<f32>(xy, globals.ground.z);
    var out: GroundOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

// Distance to the nearest grid line in pixels, for line width independent of zoom.
fn grid_lines(p: vec2<f32>, spacing: f32) -> f32 {
    let g = p / spacing;
    let w = fwidth(g);
    let f = abs(fract(g - 0.5) - 0.5) / max(w, vec2<f32>(1.0e-6));
    return 1.0 - clamp(min(f.x, f.y), 0.0, 1.0);
}

@fragment
fn fs_ground(in: GroundOut) -> @location(0) vec4<f32> {
    let spacing = globals.options.y;
    let minor = grid_lines(in.world.xy, spacing);
    let major = grid_lines(in.world.xy, spacing * 5.0);
    var c = vec3<f32>(0.28, 0.30, 0.27);
    c = mix(c, vec3<f32>(0.16, 0.17, 0.16), minor * 0.7);
    c = mix(c, vec3<f32>(0.06, 0.06, 0.06), major * 0.9);
    // Fade the square's border into the background.
    let r = length(in.world.xy - globals.ground.xy) / globals.ground.w;
    let fade = smoothstep(0.75, 1.0, r);
    c = mix(c, vec3<f32>(0.62, 0.68, 0.75), fade);
    return vec4<f32>(c, 1.0);
}
