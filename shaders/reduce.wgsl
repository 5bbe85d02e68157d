// The reductions of one chunk on the device, over the results an evaluation kernel has
// just written (composed with `common/record_hover.wgsl` or `common/record_forward.wgsl`,
// which define `Record`). Twins: `reduce::counts::Counts::add`,
// `reduce::heatmap::HeatmapAccumulator::add`, `reduce::topk::TopK::add` (host side of
// the chunk protocol: `src/gpu/reduce.rs`).
//
// Passes, in one submission after the evaluation kernel:
//   reduce_main          counts per status, range of every column, heatmap cells
//                        (count, best value key, mean sum), designs eligible for the top-k
//                        and their keys (`keys`, read by the selection passes)
//   reduce_cells_index   the lowest design index achieving each max/min cell
//   select_begin         the top-k selection: take every eligible design, or
//   8 x (select_histogram, select_digit)
//                        a radix select, 8 bits per round, of the k-th best 64-bit key
//                        (objective key, then the complement of the local index: unique,
//                        ties to the lower index), stopping once a bin is taken whole
//   select_compact       copies the (at most k) selected records to `candidates`
//
// Keys: `order_key` maps finite f32 to u32 in the same order (-0 as +0), never 0, so a
// zero-cleared word means "no value"; a minimum is kept as the maximum of the complement.

struct ConstraintDesc {
    value: u32,
    is_max: u32,
    bound: f32,
    pad: u32,
}

struct MapDesc {
    value: u32,
    reduce: u32,
    x_axis: u32,
    y_axis: u32,
    nx: u32,
    cells: u32,
    pad0: u32,
    pad1: u32,
}

struct ReduceHeader {
    first_lo: u32,
    first_hi: u32,
    top_k: u32,
    maximize: u32,
    objective: u32,
    has_threshold: u32,
    threshold_key: u32,
    threshold_lo: u32,
    threshold_hi: u32,
    n_constraints: u32,
    n_maps: u32,
    row_len: u32,
    constraints: array<ConstraintDesc, MAX_CONSTRAINTS>,
    maps: array<MapDesc, MAX_MAPS>,
}

struct ReduceTotals {
    eligible: atomic<u32>,
    written: atomic<u32>,
    ok: atomic<u32>,
    failed: atomic<u32>,
    round: u32,
    done: u32,
    need: u32,
    prefix_hi: u32,
    prefix_lo: u32,
    loops_cut: atomic<u32>,
    pad1: u32,
    pad2: u32,
    flags: array<atomic<u32>, MAX_FLAGS>,
    hist: array<atomic<u32>, 256>,
    ranges: array<atomic<u32>, RANGE_WORDS>,
    cells: array<atomic<u32>>,
}

struct Candidate {
    local: u32,
    key: u32,
    record: Record,
}

@group(0) @binding(BIND_RESULTS) var<storage, read> results: array<Record>;
@group(0) @binding(BIND_REDUCE_HEADER) var<uniform> reduce_header: ReduceHeader;
@group(0) @binding(BIND_TOTALS) var<storage, read_write> totals: ReduceTotals;
@group(0) @binding(BIND_CANDIDATES) var<storage, read_write> candidates: array<Candidate>;
// Each design's objective key when it is eligible for the top-k, else 0 (no key is 0):
// written once by `reduce_main`, read by the selection passes.
@group(0) @binding(BIND_KEYS) var<storage, read_write> keys: array<u32>;

fn is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// A usable value: present and finite (twin of `ValueSource::value`'s filter).
fn usable(v: Value) -> bool {
    return v.ok && is_finite(v.v);
}

// Order-preserving key of a finite f32 (twin of `gpu::reduce::order_key`).
fn order_key(x: f32) -> u32 {
    var b = bitcast<u32>(x);
    if (b & 0x7fffffffu) == 0u {
        b = 0u;
    }
    if (b & 0x80000000u) != 0u {
        return ~b;
    }
    return b | 0x80000000u;
}

// A named value of design `local` (`VALUE_INPUT + P_*`: an input parameter; else a column).
fn value_of(code: u32, r: Record, local: u32) -> Value {
    if code >= VALUE_INPUT {
        let p = design_params(local);
        return Value(p[min(code - VALUE_INPUT, N_PARAMS - 1u)], true);
    }
    return record_column(r, code);
}

// Whether design `local` (global index first + local) ranks before the threshold design.
fn index_before_threshold(local: u32) -> bool {
    let lo = reduce_header.first_lo + local;
    let hi = reduce_header.first_hi + select(0u, 1u, lo < local);
    return hi < reduce_header.threshold_hi || (hi == reduce_header.threshold_hi && lo < reduce_header.threshold_lo);
}

// The objective key of a design that is feasible and ranks before the threshold.
struct Eligible {
    yes: bool,
    key: u32,
}

// Twin of `TopK::objective_if_feasible`, plus the threshold of the ranking so far.
fn eligible(r: Record, local: u32) -> Eligible {
    let no = Eligible(false, 0u);
    if (record_status(r) & STATUS_FAILED) != 0u {
        return no;
    }
    for (var i = 0u; i < reduce_header.n_constraints; i++) {
        let c = reduce_header.constraints[i];
        let v = value_of(c.value, r, local);
        if !usable(v) {
            return no;
        }
        if (c.is_max != 0u && v.v > c.bound) || (c.is_max == 0u && v.v < c.bound) {
            return no;
        }
    }
    let v = value_of(reduce_header.objective, r, local);
    if !usable(v) {
        return no;
    }
    var key = order_key(v.v);
    if reduce_header.maximize == 0u {
        key = ~key;
    }
    if reduce_header.has_threshold != 0u {
        let t = reduce_header.threshold_key;
        if key < t || (key == t && !index_before_threshold(local)) {
            return no;
        }
    }
    return Eligible(true, key);
}

// round(v 2^MEAN_SCALE_BITS) as a two's-complement 128-bit integer, least significant
// word first (twin of the host's `(v * MEAN_SCALE).round() as i128`, halves away from
// zero; exact for |v| < 2^47).
fn mean_fixed_point(v: f32) -> array<u32, 4> {
    var w = array<u32, 4>(0u, 0u, 0u, 0u);
    let bits = bitcast<u32>(v);
    let exp_field = (bits >> 23u) & 0xffu;
    var m = bits & 0x7fffffu;
    // v = m 2^e
    var e = -149;
    if exp_field != 0u {
        m = m | 0x800000u;
        e = i32(exp_field) - 150;
    }
    let s = min(e + i32(MEAN_SCALE_BITS), 103);
    if s >= 0 {
        let word = u32(s) / 32u;
        let bit = u32(s) % 32u;
        w[word] = m << bit;
        if bit > 0u && word < 3u {
            w[word + 1u] = m >> (32u - bit);
        }
    } else if s >= -24 {
        let r = u32(-s);
        var q = m >> r;
        if (m & ((1u << r) - 1u)) >= (1u << (r - 1u)) {
            q += 1u;
        }
        w[0] = q;
    }
    if (bits & 0x80000000u) != 0u {
        var carry = 1u;
        for (var j = 0u; j < 4u; j++) {
            let n = ~w[j] + carry;
            carry = select(0u, 1u, carry == 1u && n == 0u);
            w[j] = n;
        }
    }
    return w;
}

// Adds a 128-bit integer to the four cell words at `at` (carries as separate atomic adds:
// the total is exact whatever the order).
fn add_fixed_point(at: u32, value: array<u32, 4>) {
    var w = value;
    var carry = 0u;
    for (var j = 0u; j < 4u; j++) {
        let add = w[j] + carry;
        carry = select(0u, 1u, add < w[j]);
        if add != 0u {
            let old = atomicAdd(&totals.cells[at + j], add);
            carry += select(0u, 1u, old + add < old);
        }
    }
}

// Word of the first cell word of map `m`'s cell of design `local` with digits `digits`.
fn cell_word(map: MapDesc, digits: array<u32, MAX_AXES>) -> u32 {
    return map.cells + CELL_WORDS * (digits[map.y_axis] * map.nx + digits[map.x_axis]);
}

// The design of an invocation of a whole-chunk pass (these passes have their own
// dispatch grid: their workgroup size is `WORKGROUP_SIZE` on every adapter).
fn local_index(gid: vec3<u32>) -> u32 {
    return gid.x + gid.y * reduce_header.row_len;
}

// Per-workgroup copies of the chunk's counters and ranges: each invocation updates these,
// and the workgroup adds them to `totals` once, so that the global words every design
// touches see one atomic per workgroup rather than one per design.
const WG_OK: u32 = 0u;
const WG_FAILED: u32 = 1u;
const WG_ELIGIBLE: u32 = 2u;
const WG_LOOPS_CUT: u32 = 3u;
const WG_FLAGS: u32 = 4u;
const WG_COUNT_WORDS: u32 = WG_FLAGS + MAX_FLAGS;
var<workgroup> wg_counts: array<atomic<u32>, WG_COUNT_WORDS>;
var<workgroup> wg_ranges: array<atomic<u32>, RANGE_WORDS>;

// The reductions of one design (`reduce_main`).
fn reduce_design(local: u32) {
    let r = results[local];
    if record_loops_cut(r) {
        atomicMax(&wg_counts[WG_LOOPS_CUT], ~local);
    }
    let status = record_status(r);
    if status == 0u {
        atomicAdd(&wg_counts[WG_OK], 1u);
    }
    var flag_bits = FLAG_BITS;
    for (var j = 0u; j < N_FLAGS; j++) {
        if (status & flag_bits[j]) != 0u {
            atomicAdd(&wg_counts[WG_FLAGS + j], 1u);
        }
    }
    if (status & STATUS_FAILED) != 0u {
        atomicAdd(&wg_counts[WG_FAILED], 1u);
        return;
    }
    for (var c = 0u; c < N_COLUMNS; c++) {
        let v = record_column(r, c);
        if usable(v) {
            let k = order_key(v.v);
            atomicMax(&wg_ranges[2u * c], k);
            atomicMax(&wg_ranges[2u * c + 1u], ~k);
        }
    }
    let digits = design_digits(local);
    for (var m = 0u; m < reduce_header.n_maps; m++) {
        let map = reduce_header.maps[m];
        let v = value_of(map.value, r, local);
        if !usable(v) {
            continue;
        }
        let cell = cell_word(map, digits);
        atomicAdd(&totals.cells[cell + 2u], 1u);
        switch map.reduce {
            case REDUCE_MAX: { atomicMax(&totals.cells[cell], order_key(v.v)); }
            case REDUCE_MIN: { atomicMax(&totals.cells[cell], ~order_key(v.v)); }
            default: {
                atomicMax(&totals.cells[cell + 1u], ~local);
                add_fixed_point(cell + 4u, mean_fixed_point(v.v));
            }
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn reduce_main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    for (var i = li; i < WG_COUNT_WORDS; i += WORKGROUP_SIZE) {
        atomicStore(&wg_counts[i], 0u);
    }
    for (var i = li; i < RANGE_WORDS; i += WORKGROUP_SIZE) {
        atomicStore(&wg_ranges[i], 0u);
    }
    workgroupBarrier();
    let local = local_index(gid);
    if local < header.count {
        reduce_design(local);
        let e = eligible(results[local], local);
        keys[local] = select(0u, e.key, e.yes);
        if e.yes {
            atomicAdd(&wg_counts[WG_ELIGIBLE], 1u);
        }
    }
    workgroupBarrier();
    for (var i = li; i < RANGE_WORDS; i += WORKGROUP_SIZE) {
        let k = atomicLoad(&wg_ranges[i]);
        if k != 0u {
            atomicMax(&totals.ranges[i], k);
        }
    }
    if li == 0u {
        atomicAdd(&totals.ok, atomicLoad(&wg_counts[WG_OK]));
        atomicAdd(&totals.failed, atomicLoad(&wg_counts[WG_FAILED]));
        atomicAdd(&totals.eligible, atomicLoad(&wg_counts[WG_ELIGIBLE]));
        atomicMax(&totals.loops_cut, atomicLoad(&wg_counts[WG_LOOPS_CUT]));
        for (var j = 0u; j < N_FLAGS; j++) {
            atomicAdd(&totals.flags[j], atomicLoad(&wg_counts[WG_FLAGS + j]));
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn reduce_cells_index(@builtin(global_invocation_id) gid: vec3<u32>) {
    let local = local_index(gid);
    if local >= header.count {
        return;
    }
    let r = results[local];
    if (record_status(r) & STATUS_FAILED) != 0u {
        return;
    }
    let digits = design_digits(local);
    for (var m = 0u; m < reduce_header.n_maps; m++) {
        let map = reduce_header.maps[m];
        if map.reduce != REDUCE_MAX && map.reduce != REDUCE_MIN {
            continue;
        }
        let v = value_of(map.value, r, local);
        if !usable(v) {
            continue;
        }
        var key = order_key(v.v);
        if map.reduce == REDUCE_MIN {
            key = ~key;
        }
        let cell = cell_word(map, digits);
        if atomicLoad(&totals.cells[cell]) == key {
            atomicMax(&totals.cells[cell + 1u], ~local);
        }
    }
}

@compute @workgroup_size(1)
fn select_begin() {
    let k = reduce_header.top_k;
    totals.need = k;
    totals.round = 0u;
    totals.prefix_hi = 0u;
    totals.prefix_lo = 0u;
    totals.done = select(0u, 1u, k == 0u || atomicLoad(&totals.eligible) <= k);
}

// Whether the 64-bit key (hi, lo) has the digits of the rounds before `round`.
fn prefix_matches(hi: u32, lo: u32, round: u32) -> bool {
    if round == 0u {
        return true;
    }
    if round <= 4u {
        return (hi & (0xffffffffu << (32u - 8u * round))) == totals.prefix_hi;
    }
    return hi == totals.prefix_hi && (lo & (0xffffffffu << (64u - 8u * round))) == totals.prefix_lo;
}

// Digit `round` (0: most significant) of the 64-bit key (hi, lo).
fn key_digit(hi: u32, lo: u32, round: u32) -> u32 {
    if round < 4u {
        return (hi >> (24u - 8u * round)) & 0xffu;
    }
    return (lo >> (56u - 8u * round)) & 0xffu;
}

// The workgroup's share of the round's histogram, and the round's `done` as a uniform value.
var<workgroup> wg_hist: array<atomic<u32>, 256>;
var<workgroup> wg_done: u32;

@compute @workgroup_size(WORKGROUP_SIZE)
fn select_histogram(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    if li == 0u {
        wg_done = totals.done;
    }
    for (var b = li; b < 256u; b += WORKGROUP_SIZE) {
        atomicStore(&wg_hist[b], 0u);
    }
    if workgroupUniformLoad(&wg_done) != 0u {
        return;
    }
    let local = local_index(gid);
    if local < header.count {
        let key = keys[local];
        let round = totals.round;
        if key != 0u && prefix_matches(key, ~local, round) {
            atomicAdd(&wg_hist[key_digit(key, ~local, round)], 1u);
        }
    }
    workgroupBarrier();
    for (var b = li; b < 256u; b += WORKGROUP_SIZE) {
        let n = atomicLoad(&wg_hist[b]);
        if n != 0u {
            atomicAdd(&totals.hist[b], n);
        }
    }
}

@compute @workgroup_size(1)
fn select_digit() {
    if totals.done != 0u {
        return;
    }
    let need = totals.need;
    var above = 0u;
    var chosen = 0u;
    var in_bin = 0u;
    for (var b = 256u; b > 0u; b--) {
        let n = atomicLoad(&totals.hist[b - 1u]);
        if above + n >= need {
            chosen = b - 1u;
            in_bin = n;
            break;
        }
        above += n;
    }
    for (var b = 0u; b < 256u; b++) {
        atomicStore(&totals.hist[b], 0u);
    }
    let round = totals.round;
    if round < 4u {
        totals.prefix_hi |= chosen << (24u - 8u * round);
    } else {
        totals.prefix_lo |= chosen << (56u - 8u * round);
    }
    totals.need = need - above;
    if in_bin == need - above || round == 7u {
        totals.done = 1u;
    }
    totals.round = round + 1u;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn select_compact(@builtin(global_invocation_id) gid: vec3<u32>) {
    let local = local_index(gid);
    if local >= header.count {
        return;
    }
    let key = keys[local];
    if key == 0u {
        return;
    }
    let lo = ~local;
    if key > totals.prefix_hi || (key == totals.prefix_hi && lo >= totals.prefix_lo) {
        let slot = atomicAdd(&totals.written, 1u);
        if slot < reduce_header.top_k {
            candidates[slot] = Candidate(local, key, results[local]);
        }
    }
}
