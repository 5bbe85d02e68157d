// The record the reductions read in forward flight (`reduce.wgsl` over `forward/`'s
// results): the schema's forward record (generated in the prelude).

alias Record = ForwardRecord;

fn record_status(r: Record) -> u32 {
    return r.head.status;
}

// Whether the driver cut the kernel's loops short (`RECORD_LOOPS_CUT`).
fn record_loops_cut(r: Record) -> bool {
    return (r.flags & RECORD_LOOPS_CUT) != 0u;
}

// Value of output column `c` (`COL_*`, the order of `schema::COLUMNS`).
fn record_column(r: Record, c: u32) -> Value {
    return forward_column(r, c);
}
