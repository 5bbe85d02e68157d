// The record the reductions read in hover/axial mode (`reduce.wgsl` over `hover.wgsl`'s
// results): only the hover columns hold values.

alias Record = HoverRecord;

fn record_hover(r: Record) -> HoverRecord {
    return r;
}

// Value of output column `c` (`COL_*`, the order of `columns::all_columns`).
fn record_column(r: Record, c: u32) -> Value {
    return hover_column(r, c);
}
