// DRAFT, not composed into any kernel (see shaders/README.md, "Tabulated polars").
// The WGSL twin of cpu::polar::table_polar as written for issue 6. Composed into
// hover.wgsl (called from element via section_polar, the table in a storage buffer at
// binding 5, its counts in ChunkHeader) it made llvmpipe (lavapipe, LLVM 15) take over
// 5 minutes to compile the pipeline (against ~1 minute without it), so the GPU path
// refuses tabulated sweeps for now.
// Section loads of design `d`: its table when it has one, else the parametric polar
// (twin of `section`).
fn section_polar(d: Design, alpha: f32, mach: f32) -> SectionLoads {
    if d.table_alpha >= 2u && d.table_mach >= 1u {
        return table_polar(d.table_alpha, d.table_mach, alpha, mach);
    }
    return polar(d.polar, alpha, mach);
}

// Element `i` of the table buffer, the index clamped into the buffer.
fn tab(i: u32) -> f32 {
    let n = arrayLength(&polar_table);
    return polar_table[min(i, max(n, 1u) - 1u)];
}

// Tabulated section loads (twin of `table_polar`): `na` angles and `nm` Mach numbers;
// the buffer holds Mach numbers, angles, cl (Mach-major), cd, stall_lo, stall_hi.
fn table_polar(na: u32, nm: u32, alpha_in: f32, mach: f32) -> SectionLoads {
    let alpha = wrap_angle(alpha_in);
    let o_alpha = nm;
    let o_cl = nm + na;
    let o_cd = o_cl + nm * na;
    let o_lo = o_cd + nm * na;
    let o_hi = o_lo + nm;
    // alpha_interval: binary search. Bounded by `na` (more than enough halvings), a
    // runtime bound: a constant one let llvmpipe unroll the loop at every inlined call
    // of `element`, and the pipeline took minutes to compile.
    let a = clamp(alpha, tab(o_alpha), tab(o_alpha + na - 1u));
    var lo = 0u;
    var hi = na - 1u;
    for (var it = 0u; it < na && hi - lo > 1u; it++) {
        let mid = (lo + hi) / 2u;
        if tab(o_alpha + mid) <= a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let width = tab(o_alpha + hi) - tab(o_alpha + lo);
    var f = 0.0;
    if width > 0.0 {
        f = clamp((a - tab(o_alpha + lo)) / width, 0.0, 1.0);
    }
    // mach_interval: clamped at the ends; the walk is bounded by `nm`.
    var j = 0u;
    var u = 0.0;
    if nm > 1u {
        if mach >= tab(nm - 1u) {
            j = nm - 2u;
            u = 1.0;
        } else if mach > tab(0u) {
            for (var it = 0u; it < nm && j + 2u < nm && tab(j + 1u) <= mach; it++) {
                j += 1u;
            }
            let w = tab(j + 1u) - tab(j);
            if w > 0.0 {
                u = clamp((mach - tab(j)) / w, 0.0, 1.0);
            }
        }
    }
    let k = min(j + 1u, nm - 1u);
    let cl_j = tab(o_cl + j * na + lo) + f * (tab(o_cl + j * na + lo + 1u) - tab(o_cl + j * na + lo));
    let cl_k = tab(o_cl + k * na + lo) + f * (tab(o_cl + k * na + lo + 1u) - tab(o_cl + k * na + lo));
    let cd_j = tab(o_cd + j * na + lo) + f * (tab(o_cd + j * na + lo + 1u) - tab(o_cd + j * na + lo));
    let cd_k = tab(o_cd + k * na + lo) + f * (tab(o_cd + k * na + lo + 1u) - tab(o_cd + k * na + lo));
    let stall_lo = tab(o_lo + j) + u * (tab(o_lo + k) - tab(o_lo + j));
    let stall_hi = tab(o_hi + j) + u * (tab(o_hi + k) - tab(o_hi + j));
    return SectionLoads(cl_j + u * (cl_k - cl_j), cd_j + u * (cd_k - cd_j), alpha > stall_hi || alpha < stall_lo);
}
