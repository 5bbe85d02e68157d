// Section loads of a tabulated polar: the `Some(table)` arm of `cpu::polar::section`
// (twin of `table_polar`), composed instead of `section_parametric.wgsl`.
//
// The buffer (built by `gpu::table::table_buffer`) holds a header, then the Mach numbers
// [n_mach], the angles [n_alpha] (-pi..pi), cl [n_foils * n_re * n_mach * n_alpha]
// (airfoil-major, then Re, then Mach), cd (same), the stall angles lo and hi
// [n_foils * n_re * n_mach] each,
// ln Re per Re row [n_re], and the bin index [n_bins]: for each of
// n_bins equal bins over -pi..pi, the interval holding the bin's start. Every bin is no
// wider than the closest two angles, so a bin holds at most one angle: the lookup is the
// bin plus at most two steps up and one down (f32 rounding of the bin), with no loop.

// Counts of the table buffer (twin of `gpu::layout::TableHeader`).
struct TableHeader {
    n_alpha: u32,
    n_mach: u32,
    n_bins: u32,
    // n_bins / (2 pi) [1/rad].
    bin_scale: f32,
    // Re rows (1: no interpolation in Re).
    n_re: u32,
    // 1: the drag is scaled by (re_ref / Re)^re_exponent.
    re_scaled: u32,
    ln_re_ref: f32,
    re_exponent: f32,
    // Airfoils (1: one polar), outermost in the layout: row `foil * n_re + q`.
    n_foils: u32,
}

struct PolarTableData {
    head: TableHeader,
    values: array<f32>,
}

@group(0) @binding(BIND_POLAR_TABLE) var<storage, read> polar_table: PolarTableData;

// Element `i` of the table's values, the index clamped into the buffer.
fn tab(i: u32) -> f32 {
    let n = arrayLength(&polar_table.values);
    return polar_table.values[min(i, max(n, 1u) - 1u)];
}

// Interval and fraction along it.
struct Interval {
    i: u32,
    f: f32,
}

// Interval `i` of the angles holding `a` (twin of `alpha_interval`, which binary-searches
// for the same interval) and the fraction along it.
fn alpha_interval(a_in: f32) -> Interval {
    let h = polar_table.head;
    let o = h.n_mach;
    let last = h.n_alpha - 2u;
    let a = clamp(a_in, tab(o), tab(o + h.n_alpha - 1u));
    let b = u32(clamp(floor((a - tab(o)) * h.bin_scale), 0.0, f32(h.n_bins - 1u)));
    let rows = h.n_foils * h.n_re * h.n_mach;
    let o_bins = o + h.n_alpha + 2u * rows * h.n_alpha + 2u * rows + h.n_re;
    var i = min(u32(tab(o_bins + b)), last);
    if i < last && tab(o + i + 1u) <= a {
        i += 1u;
    }
    if i < last && tab(o + i + 1u) <= a {
        i += 1u;
    }
    if i > 0u && tab(o + i) > a {
        i -= 1u;
    }
    let width = tab(o + i + 1u) - tab(o + i);
    var f = 0.0;
    if width > 0.0 {
        f = clamp((a - tab(o + i)) / width, 0.0, 1.0);
    }
    return Interval(i, f);
}

// One halving of the search `lo..hi` over the buffer's values (`tab(lo) <= x < tab(hi)`):
// the Mach numbers, or ln Re.
fn halving(s: vec2<u32>, x: f32) -> vec2<u32> {
    if s.y - s.x <= 1u {
        return s;
    }
    let mid = (s.x + s.y) / 2u;
    if tab(mid) <= x {
        return vec2<u32>(mid, s.y);
    }
    return vec2<u32>(s.x, mid);
}

// Mach interval `j` (the row below) and fraction, clamped at the table's ends (twin of
// `mach_interval`): a binary search of six unrolled halvings, enough for the 64 rows of
// `model::table::MAX_TABLE_MACHS` (`gpu::table::MACH_HALVINGS` asserts it).
fn mach_interval(mach: f32) -> Interval {
    let nm = polar_table.head.n_mach;
    if nm <= 1u || mach <= tab(0u) {
        return Interval(0u, 0.0);
    }
    if mach >= tab(nm - 1u) {
        return Interval(nm - 2u, 1.0);
    }
    var s = vec2<u32>(0u, nm - 1u);
    s = halving(s, mach);
    s = halving(s, mach);
    s = halving(s, mach);
    s = halving(s, mach);
    s = halving(s, mach);
    s = halving(s, mach);
    let j = s.x;
    let w = tab(j + 1u) - tab(j);
    var u = 0.0;
    if w > 0.0 {
        u = clamp((mach - tab(j)) / w, 0.0, 1.0);
    }
    return Interval(j, u);
}

// Offset of ln Re in the buffer.
fn re_offset() -> u32 {
    let h = polar_table.head;
    let rows = h.n_foils * h.n_re * h.n_mach;
    return h.n_mach + h.n_alpha + 2u * rows * h.n_alpha + 2u * rows;
}

// Re row `q` (the row below), fraction `v` along ln Re, `dv / dRe`, and the distance in Re
// to the nearest row (twin of `re_interval` and `re_node_distance`): clamped at the
// table's Reynolds numbers; five unrolled halvings for the 32 rows of
// `model::table::MAX_TABLE_RES` (`gpu::table::RE_HALVINGS` asserts it).
struct ReInterval {
    q: u32,
    v: f32,
    dv: f32,
    node_distance: f32,
}

fn re_interval(re: f32) -> ReInterval {
    let n = polar_table.head.n_re;
    if n < 2u {
        return ReInterval(0u, 0.0, 0.0, FAR);
    }
    let o = re_offset();
    let x = log(max(re, 1e-30));
    if x <= tab(o) {
        return ReInterval(0u, 0.0, 0.0, abs(re - exp(tab(o))));
    }
    if x >= tab(o + n - 1u) {
        return ReInterval(n - 2u, 1.0, 0.0, abs(re - exp(tab(o + n - 1u))));
    }
    var s = vec2<u32>(o, o + n - 1u);
    s = halving(s, x);
    s = halving(s, x);
    s = halving(s, x);
    s = halving(s, x);
    s = halving(s, x);
    let lo = tab(s.x);
    let hi = tab(s.x + 1u);
    var inv = 0.0;
    if hi > lo {
        inv = 1.0 / (hi - lo);
    }
    let node_distance = min(abs(re - exp(lo)), abs(exp(hi) - re));
    return ReInterval(s.x - o, clamp((x - lo) * inv, 0.0, 1.0), inv / max(re, 1e-30), node_distance);
}

// The loads of row `q` (airfoil times Re rows plus Re row) at angle interval `ai` and
// Mach row `j`, fraction `u`, slope `du` (twin of `RowLoads`).
struct RowLoads {
    cl: f32,
    cd: f32,
    dcl: f32,
    dcd: f32,
    dcl_dmach: f32,
    dcd_dmach: f32,
    dcl_dre: f32,
    dcd_dre: f32,
    lo: f32,
    hi: f32,
}

// `a + w (b - a)`, every value and slope (twin of `RowLoads::mix`).
fn mix_rows(a: RowLoads, b: RowLoads, w: f32) -> RowLoads {
    return RowLoads(
        a.cl + w * (b.cl - a.cl),
        a.cd + w * (b.cd - a.cd),
        a.dcl + w * (b.dcl - a.dcl),
        a.dcd + w * (b.dcd - a.dcd),
        a.dcl_dmach + w * (b.dcl_dmach - a.dcl_dmach),
        a.dcd_dmach + w * (b.dcd_dmach - a.dcd_dmach),
        a.dcl_dre + w * (b.dcl_dre - a.dcl_dre),
        a.dcd_dre + w * (b.dcd_dre - a.dcd_dre),
        a.lo + w * (b.lo - a.lo),
        a.hi + w * (b.hi - a.hi),
    );
}

fn row_loads(q: u32, ai: Interval, mj: u32, u: f32, du: f32) -> RowLoads {
    let h = polar_table.head;
    let na = h.n_alpha;
    let nm = h.n_mach;
    let rows = h.n_foils * h.n_re * nm;
    let j = q * nm + mj;
    let k = q * nm + min(mj + 1u, nm - 1u);
    let o_cl = nm + na;
    let o_cd = o_cl + rows * na;
    let o_lo = o_cd + rows * na;
    let o_hi = o_lo + rows;
    let i = ai.i;
    let f = ai.f;
    let cl_j = tab(o_cl + j * na + i) + f * (tab(o_cl + j * na + i + 1u) - tab(o_cl + j * na + i));
    let cl_k = tab(o_cl + k * na + i) + f * (tab(o_cl + k * na + i + 1u) - tab(o_cl + k * na + i));
    let cd_j = tab(o_cd + j * na + i) + f * (tab(o_cd + j * na + i + 1u) - tab(o_cd + j * na + i));
    let cd_k = tab(o_cd + k * na + i) + f * (tab(o_cd + k * na + i + 1u) - tab(o_cd + k * na + i));
    // The slope of the interval (piecewise linear in alpha), interpolated in Mach.
    let width = tab(nm + i + 1u) - tab(nm + i);
    var inv_width = 0.0;
    if width > 0.0 {
        inv_width = 1.0 / width;
    }
    let dcl_j = (tab(o_cl + j * na + i + 1u) - tab(o_cl + j * na + i)) * inv_width;
    let dcl_k = (tab(o_cl + k * na + i + 1u) - tab(o_cl + k * na + i)) * inv_width;
    let dcd_j = (tab(o_cd + j * na + i + 1u) - tab(o_cd + j * na + i)) * inv_width;
    let dcd_k = (tab(o_cd + k * na + i + 1u) - tab(o_cd + k * na + i)) * inv_width;
    return RowLoads(
        cl_j + u * (cl_k - cl_j),
        cd_j + u * (cd_k - cd_j),
        dcl_j + u * (dcl_k - dcl_j),
        dcd_j + u * (dcd_k - dcd_j),
        du * (cl_k - cl_j),
        du * (cd_k - cd_j),
        0.0,
        0.0,
        tab(o_lo + j) + u * (tab(o_lo + k) - tab(o_lo + j)),
        tab(o_hi + j) + u * (tab(o_hi + k) - tab(o_hi + j)),
    );
}

// The loads of airfoil `foil`, interpolated in ln Re, with its stall angles (twin of
// `foil_loads`).
fn foil_loads(foil: u32, ai: Interval, j: u32, u: f32, du: f32, ri: ReInterval) -> RowLoads {
    let h = polar_table.head;
    let row0 = foil * h.n_re;
    let a = row_loads(row0 + ri.q, ai, j, u, du);
    if h.n_re < 2u {
        return a;
    }
    let b = row_loads(row0 + ri.q + 1u, ai, j, u, du);
    var m = mix_rows(a, b, ri.v);
    m.dcl_dre = ri.dv * (b.cl - a.cl);
    m.dcd_dre = ri.dv * (b.cd - a.cd);
    return m;
}

// Tabulated section loads: linear in alpha (wrapped to (-pi, pi]), in Mach (clamped at
// the table's Mach ends) and in ln Re between the Re rows (clamped to the nearest row),
// blended linearly between the airfoils `foil`, the drag scaled by `re_scaling`; stalled
// beyond the stall angles interpolated the same way (twin of `table_polar_blend`).
fn section_polar(d: Design, foil: Foil, alpha_in: f32, mach: f32, re: f32) -> SectionLoads {
    let h = polar_table.head;
    let na = h.n_alpha;
    let nm = h.n_mach;
    let alpha = wrap_angle(alpha_in);
    let ai = alpha_interval(alpha);
    let mi = mach_interval(mach);
    let j = mi.i;
    let i = ai.i;
    // Along the Mach number: the slope of the row interval, where the fraction is not
    // clamped (the CPU's `mach_interval_slope`).
    var du = 0.0;
    var smooth_mach = FAR;
    if nm > 1u {
        let mj = tab(j);
        let mk = tab(j + 1u);
        if mach > tab(0u) && mach < tab(nm - 1u) && mk > mj {
            du = 1.0 / (mk - mj);
        }
        smooth_mach = min(abs(mach - mj), abs(mk - mach));
    }
    // Piecewise linear: the slopes jump at every node.
    let smooth_alpha = min(abs(alpha - tab(nm + i)), abs(tab(nm + i + 1u) - alpha));
    let ri = re_interval(re);
    var rows = foil_loads(min(foil.a, h.n_foils - 1u), ai, j, mi.f, du, ri);
    if foil.w != 0.0 {
        rows = mix_rows(rows, foil_loads(min(foil.b, h.n_foils - 1u), ai, j, mi.f, du, ri), foil.w);
    }
    var smooth_re = FAR;
    if h.n_re > 1u {
        smooth_re = ri.node_distance;
    }
    var l = SectionLoads(rows.cl, rows.cd, rows.dcl, rows.dcd, rows.dcl_dmach, rows.dcd_dmach, smooth_alpha,
        smooth_mach, rows.dcl_dre, rows.dcd_dre, smooth_re, alpha > rows.hi || alpha < rows.lo);
    if h.re_scaled != 0u {
        // (re_ref / Re)^exponent, held below RE_SCALING_FLOOR (twin of `ReScaling::factor`).
        let r = max(re, RE_SCALING_FLOOR);
        let k = exp(h.re_exponent * (h.ln_re_ref - log(r)));
        var dk = 0.0;
        if re > RE_SCALING_FLOOR {
            dk = -h.re_exponent * k / r;
        }
        l.dcd_dre = dk * l.cd;
        l.cd *= k;
        l.dcd *= k;
        l.dcd_dmach *= k;
        l.smooth_re = abs(re - RE_SCALING_FLOOR);
    }
    return l;
}

// A tabulated polar: zero induction is always evaluated (twin of
// `cpu::annulus::at_rest`, which knows only the parametric polar).
fn attached_at_rest(d: Design, st: Station, theta: f32) -> f32 {
    return 0.0;
}
