//! `stations.csv` (the spanwise loads of the designs of `optimum.csv`) and the best
//! forward design's `disk_<value>.png` and `.svg`, from what the post-reduction stage
//! re-evaluated ([`crate::post`]): the CPU reference twin's f64 element values, whatever
//! the run's backend. The columns are declared once, in [`crate::model::stations`].

use crate::eval::Precision;
use crate::model::stations::{DiskMap, Spanwise, STATION_COLUMNS};
use crate::output::png::disk::{render_disk, DiskPicture};
use crate::output::rows::format_number;
use crate::sweep::Sweep;
use anyhow::Context;
use std::path::Path;

/// The file name.
pub const STATIONS_FILE: &str = "stations.csv";

/// A value the disk figures show: file stem value, colour bar title, the value of element
/// `i` of a [`DiskMap`].
pub type DiskValue = (&'static str, &'static str, fn(&DiskMap, usize) -> f64);

/// The values the disk figures show.
pub const DISK_VALUES: [DiskValue; 2] = [
    ("alpha_deg", "Angle of attack, deg", |m, i| m.alpha_deg[i]),
    ("cl", "Lift coefficient", |m, i| m.cl[i]),
];

/// Writes `stations.csv` of `spanwise` into `dir` and, with a disk, its figures;
/// returns the files written.
pub fn write_stations(dir: &Path, sweep: &Sweep, spanwise: &Spanwise) -> anyhow::Result<Vec<String>> {
    let path = dir.join(STATIONS_FILE);
    let write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        let header = std::iter::once("design_index").chain(STATION_COLUMNS.iter().map(|c| c[0]));
        w.write_record(header)?;
        for row in &spanwise.rows {
            let values = row.values().into_iter().map(|v| format_number(v, Precision::F64));
            w.write_record(std::iter::once(row.design_index.to_string()).chain(values))?;
        }
        Ok(w.flush()?)
    };
    write().with_context(|| format!("writing {}", path.display()))?;
    let mut files = vec![STATIONS_FILE.to_string()];
    if let Some(map) = &spanwise.disk {
        for (value, label, get) in DISK_VALUES {
            write_disk(dir, sweep, map, (value, label, get))?;
            files.extend([format!("disk_{value}.png"), format!("disk_{value}.svg")]);
        }
    }
    Ok(files)
}

/// Draws `disk_<value>.png` and `.svg` of `map`.
fn write_disk(
    dir: &Path,
    sweep: &Sweep,
    map: &DiskMap,
    (value, label, get): DiskValue,
) -> anyhow::Result<()> {
    let cells: Vec<Option<f64>> =
        (0..map.ut.len()).map(|i| (map.ut[i] >= 0.0).then(|| get(map, i))).collect();
    let what = if value == "cl" { "Lift coefficient" } else { "Angle of attack" };
    let title =
        format!("{what} over the disk of the optimum design (design {}, μ = {})", map.design_index, map.mu);
    let pic = DiskPicture {
        title: &title,
        subtitle: &sweep.name,
        value_label: label,
        mu: map.mu,
        root_cutout: map.root_cutout,
        stations: map.r.len(),
        azimuths: map.azimuths,
        cells: &cells,
        in_scale: &map.chordwise,
    };
    render_disk(&pic)?.save(&dir.join(format!("disk_{value}")))
}
