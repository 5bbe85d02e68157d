// Host-shared layout of every kernel (twins in `src/gpu/layout.rs`; a unit test checks
// sizes and offsets; the records `SharedRecord`, `ForwardRecord` are generated from the
// output schema, `model::schema`, into the prelude), the inputs (bindings `BIND_*`, numbered in `src/gpu/bindings.rs`) and
// the decoding of a design's digits and parameter values from its index (twins of
// `Sweep::digits`, `Sweep::design_params`). Each kernel declares its own `results`.

struct ChunkHeader {
    count: u32,
    row_len: u32,
    n_axes: u32,
    flags: u32,
    control: u32,
    radial_stations: u32,
    azimuth_stations: u32,
    inflow: u32,
    base_digits: array<u32, MAX_AXES>,
}

struct AxisDesc {
    param: u32,
    len: u32,
    offset: u32,
}

@group(0) @binding(BIND_HEADER) var<storage, read> header: ChunkHeader;
@group(0) @binding(BIND_BASE_VALUES) var<storage, read> base_values: array<f32>;
@group(0) @binding(BIND_AXES) var<storage, read> axes: array<AxisDesc>;
@group(0) @binding(BIND_AXIS_VALUES) var<storage, read> axis_values: array<f32>;

// The mixed-radix digits of the chunk's design `local`: the chunk's base digits plus the
// local index with carry, last axis fastest. The local index is below 2^31 and every
// digit below 2^24, so the sums never overflow u32.
fn design_digits(local: u32) -> array<u32, MAX_AXES> {
    var digits: array<u32, MAX_AXES>;
    var carry = local;
    let n_axes = min(header.n_axes, MAX_AXES);
    for (var k = n_axes; k > 0u; k--) {
        let sum = header.base_digits[k - 1u] + carry;
        let len = max(axes[k - 1u].len, 1u);
        digits[k - 1u] = sum % len;
        carry = sum / len;
    }
    return digits;
}

// The parameter values of the chunk's design `local` (its digits' axis values over the
// base values).
fn design_params(local: u32) -> array<f32, N_PARAMS> {
    var p: array<f32, N_PARAMS>;
    for (var i = 0u; i < N_PARAMS; i++) {
        p[i] = base_values[i];
    }
    let digits = design_digits(local);
    let n_axes = min(header.n_axes, MAX_AXES);
    for (var k = 0u; k < n_axes; k++) {
        let ax = axes[k];
        p[min(ax.param, N_PARAMS - 1u)] = axis_values[ax.offset + digits[k]];
    }
    return p;
}
