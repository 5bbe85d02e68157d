//! The spanwise loads of the designs of `optimum.csv` (`stations.csv`) and the best
//! forward design's disk (`disk_<value>` figures), re-evaluated on **the CPU reference
//! twin** whatever the run's backend: the station data are f64 element values of the
//! reference path (`cpu::stations`, `cpu::forward::spanwise`), the same after a CPU run,
//! a GPU run or a shard merge. After a GPU run they integrate to the CPU path's CT and CP
//! of the design, which lie within the f32 tolerance of the GPU's numbers in
//! `optimum.csv`.

use crate::cpu::forward::disk::FlightCase;
use crate::cpu::forward::spanwise::forward_stations;
use crate::cpu::stations::hover_stations;
use crate::model::mode::Mode;
use crate::model::stations::Spanwise;
use crate::reduce::Reducers;
use crate::sweep::Sweep;

/// The stations of every design `reducers` ranked (best first), and the disk of the best
/// one in forward flight. A mission's designs give their hover condition's stations.
pub fn spanwise(sweep: &Sweep, reducers: &Reducers) -> Spanwise {
    let mut out = Spanwise::default();
    for (rank, ranked) in reducers.topk.ranked().iter().enumerate() {
        let p = sweep.design_params(ranked.index);
        let d = sweep.design_of(&p);
        match &sweep.mode {
            Mode::Hover | Mode::Mission(_) => {
                hover_stations(&d, ranked.index, &mut out.rows);
            }
            Mode::Forward(settings) => {
                let case = FlightCase::new(&p, *settings);
                let (_, map) = forward_stations(&d, case, *settings, ranked.index, &mut out.rows);
                if rank == 0 {
                    out.disk = Some(map);
                }
            }
        }
    }
    out
}
