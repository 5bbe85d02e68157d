//! A measured rotor at low Reynolds number: the APC 16x8E propeller in static thrust
//! (`sweeps/apc_16x8e_static.toml`: APC's blade geometry, the NACA 4412 XFLR5 polars at
//! eight Reynolds numbers) against the UIUC Propeller Data Site's static test
//! `apce_16x8_static_2150od.txt` (Brandt, Deters, Ananda, Selig; as redistributed in
//! pavanandrea/qprop.c, `validation/apc_16x8e/uiuc_data/`). The error is reported
//! (docs/physics.md, "Against measurement"), not tuned: this test holds the band it was
//! measured in and the trend, so that a change of the model that moves it is seen.

mod common;
use common::evaluate;
use rotorsweep::model::status;
use std::path::Path;

/// The UIUC static test: rpm, CT = T / (rho n^2 D^4), CP = P / (rho n^3 D^5).
const UIUC: [(f64, f64, f64); 13] = [
    (980.0, 0.0771, 0.0294),
    (1520.0, 0.0853, 0.0282),
    (1960.0, 0.0882, 0.0277),
    (2467.0, 0.0904, 0.0273),
    (2980.0, 0.0914, 0.0272),
    (3460.0, 0.0932, 0.0275),
    (3967.0, 0.0922, 0.0276),
    (4473.0, 0.0941, 0.0281),
    (4993.0, 0.0956, 0.0285),
    (5460.0, 0.0972, 0.0290),
    (5947.0, 0.0982, 0.0294),
    (6453.0, 0.1002, 0.0301),
    (6953.0, 0.1018, 0.0308),
];

#[test]
fn apc_16x8e_static_thrust_and_power_against_the_uiuc_test() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/apc_16x8e_static.toml");
    let sweep = rotorsweep::sweep::parse::load(&path).unwrap();
    let results = evaluate(&sweep);
    assert_eq!(results.len(), UIUC.len());
    let mut ct_prop = Vec::new();
    for (r, &(rpm, ct_meas, cp_meas)) in results.iter().zip(&UIUC) {
        assert_eq!(r.status & status::FAILED, 0, "{r:?}");
        assert!((r.rpm - rpm).abs() < 1.0, "rpm {} vs {rpm}", r.rpm);
        // Rotor to propeller convention: CT pi^3 / 4, CP pi^4 / 4.
        let pi = std::f64::consts::PI;
        let (ct, cp) = (r.ct * pi.powi(3) / 4.0, r.cp * pi.powi(4) / 4.0);
        let (e_ct, e_cp) = (ct / ct_meas - 1.0, cp / cp_meas - 1.0);
        eprintln!("{rpm:6.0} rpm  Re75 {:8.0}  CT {ct:.4} vs {ct_meas} ({:+.1} %)  CP {cp:.4} vs {cp_meas} ({:+.1} %)", r.re_75, 100.0 * e_ct, 100.0 * e_cp);
        assert!(e_ct.abs() < 0.12 && e_cp.abs() < 0.12, "{rpm} rpm: CT {e_ct:+.3}, CP {e_cp:+.3}");
        ct_prop.push(ct);
    }
    // Thrust rises with the Reynolds number from 1520 rpm on, as measured (below, every
    // station is under the lowest polar's Re 4e4 and the table is clamped).
    assert!(ct_prop[1..].windows(2).all(|w| w[1] >= w[0]), "{ct_prop:?}");
    assert!(ct_prop[12] > 1.1 * ct_prop[1]);
}
