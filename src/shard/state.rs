//! `state.json`: the state of a shard's reducers ([`ReducersState`]: counts and ranges,
//! the ranking with each design's result, every heatmap's cells that hold a design, the
//! Pareto front with its results), as one line of JSON with its own layout version.
//! Numbers round-trip exactly (serde_json's shortest float text, read back with
//! `float_roundtrip`; a result's non-finite values as `"NaN"`, `"inf"`, `"-inf"`,
//! `model::exact`), so a merge writes what a single run writes.

use crate::reduce::ReducersState;
use crate::shard::manifest::LayoutVersion;
use crate::shard::verify::ShardIn;
use anyhow::bail;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The state file's name.
pub const STATE: &str = "state.json";

/// Version of the state file's layout.
pub const STATE_FORMAT: u32 = 1;

/// The state file: its layout version and the reducers' state.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile<T> {
    format: u32,
    reducers: T,
}

/// Writes `state` to `path`.
pub fn write_state(path: &Path, state: &ReducersState) -> anyhow::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    serde_json::to_writer(&mut w, &StateFile { format: STATE_FORMAT, reducers: state })?;
    w.write_all(b"\n")?;
    w.flush()?;
    Ok(())
}

/// Reads shard `s`'s state (its checksum already checked).
pub fn read_state(s: &ShardIn) -> anyhow::Result<ReducersState> {
    let bytes = std::fs::read(s.file(STATE)).map_err(|e| s.fault(STATE, e))?;
    let v: LayoutVersion =
        serde_json::from_slice(&bytes).map_err(|e| s.fault(STATE, format!("unreadable state: {e}")))?;
    if v.format != STATE_FORMAT {
        bail!(s.fault(
            STATE,
            format!("state layout version {} (this rotorsweep reads {STATE_FORMAT})", v.format)
        ));
    }
    let file: StateFile<ReducersState> =
        serde_json::from_slice(&bytes).map_err(|e| s.fault(STATE, format!("unreadable state: {e}")))?;
    Ok(file.reducers)
}
