// A blade table (twin of `model::blade::BladeTable`), read from the base-values buffer
// after the parameters (`gpu::blade::blade_values`): at `N_PARAMS` its row count n (0:
// the linear blade), then r/R [n], c/R [n], twist [rad] [n] and airfoil index [n].

// The airfoils a section blends: `(1 - w)` of `a`, `w` of `b` (twin of `FoilBlend`).
struct Foil {
    a: u32,
    b: u32,
    w: f32,
}

// Row below and fraction to the next row.
struct BladeInterval {
    i: u32,
    f: f32,
}

// Rows of the sweep's blade table (0 without one).
fn blade_rows() -> u32 {
    return u32(base_values[N_PARAMS]);
}

// Column `c` (0 r, 1 chord, 2 twist, 3 airfoil) of row `i`.
fn blade_cell(c: u32, i: u32) -> f32 {
    let n = blade_rows();
    let k = N_PARAMS + 1u + c * n + min(i, n - 1u);
    return base_values[min(k, arrayLength(&base_values) - 1u)];
}

// One halving of the row search: the half of `s` holding `r`.
fn blade_halving(s: vec2<u32>, r: f32) -> vec2<u32> {
    if s.y - s.x <= 1u {
        return s;
    }
    let mid = (s.x + s.y) / 2u;
    if blade_cell(0u, mid) <= r {
        return vec2<u32>(mid, s.y);
    }
    return vec2<u32>(s.x, mid);
}

// Row below `r` and the fraction to the next, clamped at the table's ends (twin of
// `BladeTable::interval`): a binary search of eight unrolled halvings, enough for the 256
// rows of `model::blade::MAX_BLADE_ROWS` (`gpu::blade::BLADE_HALVINGS` asserts it).
fn blade_interval(r: f32) -> BladeInterval {
    let n = blade_rows();
    if r <= blade_cell(0u, 0u) {
        return BladeInterval(0u, 0.0);
    }
    if r >= blade_cell(0u, n - 1u) {
        return BladeInterval(n - 2u, 1.0);
    }
    var s = vec2<u32>(0u, n - 1u);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    s = blade_halving(s, r);
    let lo = blade_cell(0u, s.x);
    let hi = blade_cell(0u, s.x + 1u);
    return BladeInterval(s.x, clamp((r - lo) / max(hi - lo, 1e-30), 0.0, 1.0));
}

// Column `c` of the table at `r`, interpolated linearly.
fn blade_at(c: u32, r: f32) -> f32 {
    let t = blade_interval(r);
    let lo = blade_cell(c, t.i);
    return lo + t.f * (blade_cell(c, t.i + 1u) - lo);
}

// The table's twist at `r` relative to 0.75 R (twin of `BladeTable::twist_from_75`).
fn blade_twist_from_75(r: f32) -> f32 {
    return blade_at(2u, r) - blade_at(2u, 0.75);
}

// The airfoils of the section at `r` (twin of `Design::foil_at`): the one polar without a
// blade table.
fn foil_at(r: f32) -> Foil {
    if blade_rows() == 0u {
        return Foil(0u, 0u, 0.0);
    }
    let t = blade_interval(r);
    let a = u32(blade_cell(3u, t.i));
    let b = u32(blade_cell(3u, t.i + 1u));
    if a == b || t.f == 0.0 {
        return Foil(a, a, 0.0);
    }
    return Foil(a, b, t.f);
}
