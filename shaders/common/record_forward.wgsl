// The record the reductions read in forward flight (`reduce.wgsl` over `forward.wgsl`'s
// results): the hover columns, then the forward ones (twins of `columns::FORWARD_COLUMNS`).

alias Record = ForwardRecord;

fn record_hover(r: Record) -> HoverRecord {
    return r.hover;
}

// Value of output column `c` (`COL_*`, the order of `columns::all_columns`).
fn record_column(r: Record, c: u32) -> Value {
    switch c {
        case COL_CP_PARASITE: { return Value(r.cp_parasite, true); }
        case COL_CP_CLIMB: { return Value(r.cp_climb, true); }
        case COL_L_OVER_DE: { return Value(r.l_over_de, (r.hover.present & PRESENT_L_OVER_DE) != 0u); }
        case COL_THETA_1C_DEG: { return Value(r.theta_1c_deg, true); }
        case COL_THETA_1S_DEG: { return Value(r.theta_1s_deg, true); }
        case COL_BETA0_DEG: { return Value(r.beta0_deg, true); }
        case COL_BETA1C_DEG: { return Value(r.beta1c_deg, true); }
        case COL_BETA1S_DEG: { return Value(r.beta1s_deg, true); }
        case COL_DISK_ANGLE_DEG: { return Value(r.disk_angle_deg, true); }
        case COL_CH: { return Value(r.ch, true); }
        case COL_INFLOW_RATIO: { return Value(r.inflow_ratio, true); }
        case COL_ADVANCING_TIP_MACH: { return Value(r.advancing_tip_mach, true); }
        case COL_REVERSE_FLOW_FRACTION: { return Value(r.reverse_flow_fraction, true); }
        case COL_TRIM_ITERATIONS: { return Value(f32(r.trim_iterations), true); }
        default: { return hover_column(r.hover, c); }
    }
}
