// The record the reductions read in hover/axial mode (`reduce.wgsl` over `hover.wgsl`'s
// results): the schema's shared record (generated in the prelude).

alias Record = SharedRecord;

fn record_status(r: Record) -> u32 {
    return r.status;
}

// Whether the driver cut the kernel's loops short: never for the hover kernel.
fn record_loops_cut(r: Record) -> bool {
    return false;
}

// Value of output column `c` (`COL_*`, the order of `schema::COLUMNS`).
fn record_column(r: Record, c: u32) -> Value {
    return shared_column(r, c);
}
