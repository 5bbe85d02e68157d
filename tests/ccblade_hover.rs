//! CCBlade.jl's hover regression test, rebuilt as `sweeps/ccblade_hover_regression.toml`:
//! rotorsweep's CT and CQ against the published values.
//!
//! Source of the numbers: byuflowlab/CCBlade.jl, `test/runtests.jl`, testset "qualitative
//! check", section "hover verification" (`CTcomp`, `CQcomp`: 40 pitch values
//! `range(1e-4, 20*pi/180, length=40)` rad; "not directly from the experimental data, but
//! compared to it ... a regression test on the Vx=0 case"). CCBlade normalises with
//! `nondim(..., "helicopter")`: CT = T/(rho A (Omega R)^2), CQ = Q/(rho A (Omega R)^2 R),
//! A = pi R^2, the same as rotorsweep's CT and CP (= CQ). Its test geometry: 3 blades,
//! R = 0.656 m, chord 0.060 m, untwisted, 800 rpm, rho = 1.225, naca0012v2.txt with
//! cd + 0.014, hub radius 0.19 * 0.0762 m (see the sweep file), 30 sections on
//! `range(Rhub + 0.01 R, R - 0.01 R)`.
//!
//! Measured (CPU path, 100 stations): CT within +1.4..+1.7 % of the published values
//! (worst 1.67 %; at pitch 1e-4 rad, where CT is 1e-8, +2.1 %, 2e-10 absolute), CQ within
//! +1.8..+2.1 % (worst 2.12 %). The offset is CCBlade's quadrature: its `thrusttorque`
//! integrates the 30 sections by the trapezoidal rule with loads forced to zero at the hub
//! and tip radii, which under-integrates a smooth load (profile torque ~ r^3: by 1.93 %,
//! computed below); rotorsweep's 100-station midpoint rule is converged to < 0.1 %. The
//! 2 % target thus holds for CT and is missed by CQ by up to 0.12 points; the assertions
//! below are what holds: CT <= 2 %, CQ <= 2.2 %, and CQ within 0.5 % once the reference's
//! own quadrature error at zero thrust is taken out.

use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::Evaluator;
use std::path::Path;

const CT_PUBLISHED: [f64; 40] = [
    9.452864991304056e-9,
    6.569947366946672e-5,
    0.00022338783939012262,
    0.0004420355541809959,
    0.0007048495858030926,
    0.0010022162314665929,
    0.0013268531109981317,
    0.0016736995380106938,
    0.0020399354072946035,
    0.0024223576277264307,
    0.0028189858460418893,
    0.0032281290309981213,
    0.003649357660426685,
    0.004081628946214875,
    0.004526034348853718,
    0.004982651929181267,
    0.0054553705714941,
    0.005942700094508395,
    0.006447634897014323,
    0.006963626871239654,
    0.007492654931894796,
    0.00803866268066438,
    0.008597914974368199,
    0.009163315934297088,
    0.00973817187875574,
    0.010309276997090536,
    0.010827599471613264,
    0.011322361524464346,
    0.01180210507896255,
    0.012276543435307877,
    0.012749323136224754,
    0.013223371028562213,
    0.013697833731701945,
    0.01417556699620018,
    0.014646124777465859,
    0.015112116772851365,
    0.015576452747370885,
    0.01602507607909594,
    0.016461827164870473,
    0.016880126012974343,
];
const CQ_PUBLISHED: [f64; 40] = [
    0.000226663607327854,
    0.0002270862930229147,
    0.0002292742856722754,
    0.00023412703235791698,
    0.00024192624628054639,
    0.0002525855612031453,
    0.00026638347417704255,
    0.00028314784456601373,
    0.00030299181501156373,
    0.0003259970210015136,
    0.00035194661281707764,
    0.00038102864688744595,
    0.0004132249034847219,
    0.00044859355432807347,
    0.0004873204055790553,
    0.0005293656187218555,
    0.0005753409000182888,
    0.0006250099998058788,
    0.0006788861946930185,
    0.0007361096750412038,
    0.0007970800153713466,
    0.0008624036743669367,
    0.0009315051772818803,
    0.0010035766105979213,
    0.0010791941808362153,
    0.0011566643573792704,
    0.001229236439467123,
    0.0013007334425769355,
    0.001372124993921022,
    0.0014449961686871802,
    0.0015197156782734364,
    0.0015967388663224156,
    0.0016761210460920718,
    0.0017578748614666766,
    0.0018409716992061841,
    0.0019248522013432586,
    0.0020103360819251357,
    0.002096387027559033,
    0.002182833604491109,
    0.0022686470790128036,
];

/// CCBlade's trapezoidal integral of `r^3` over its stations (zero at hub and tip) over
/// the exact integral: the factor by which it under-integrates the profile torque.
fn ccblade_quadrature_factor() -> f64 {
    let (r_tip, r_hub) = (0.656, 0.19 * 0.0254 * 3.0);
    let (a, b) = (r_hub + 0.01 * r_tip, r_tip - 0.01 * r_tip);
    let mut r = vec![r_hub];
    r.extend((0..30).map(|i| a + (b - a) * f64::from(i) / 29.0));
    r.push(r_tip);
    let f: Vec<f64> =
        r.iter().enumerate().map(|(i, x)| if i == 0 || i == 31 { 0.0 } else { x * x * x }).collect();
    let trapz: f64 = (0..31).map(|i| 0.5 * (f[i] + f[i + 1]) * (r[i + 1] - r[i])).sum();
    trapz / ((r_tip.powi(4) - r_hub.powi(4)) / 4.0)
}

#[test]
fn ccblade_hover_regression_ct_and_cq() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/ccblade_hover_regression.toml");
    let sweep = rotorsweep::sweep::parse::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sweep.len(), 40);
    let mut results = Vec::new();
    CpuEvaluator::default()
        .evaluate(&sweep, 0..40, &mut |_, chunk| {
            results.extend_from_slice(chunk);
            Ok(())
        })
        .unwrap();
    let q = ccblade_quadrature_factor();
    assert!((q - 0.9811).abs() < 1e-3, "{q}");
    let (mut worst_ct, mut worst_cq, mut worst_cq_q) = (0f64, 0f64, 0f64);
    for (i, r) in results.iter().enumerate() {
        assert_eq!(r.status, 0, "pitch {}: status {}", r.collective_deg, r.status);
        let ct = (r.ct - CT_PUBLISHED[i]) / CT_PUBLISHED[i];
        let cq = (r.cp - CQ_PUBLISHED[i]) / CQ_PUBLISHED[i];
        eprintln!(
            "pitch {:6.3} deg: CT {:.6e} (CCBlade {:.6e}, {:+.2} %), CQ {:.6e} (CCBlade {:.6e}, {:+.2} %)",
            r.collective_deg,
            r.ct,
            CT_PUBLISHED[i],
            100.0 * ct,
            r.cp,
            CQ_PUBLISHED[i],
            100.0 * cq
        );
        if i == 0 {
            // Zero thrust (pitch 1e-4 rad): CT ~ 1e-8, compared absolutely.
            assert!((r.ct - CT_PUBLISHED[0]).abs() < 1e-9);
        } else {
            worst_ct = worst_ct.max(ct.abs());
        }
        worst_cq = worst_cq.max(cq.abs());
        worst_cq_q = worst_cq_q.max((r.cp * q / CQ_PUBLISHED[i] - 1.0).abs());
    }
    eprintln!(
        "worst CT {:.2} %, worst CQ {:.2} % ({:.2} % with CCBlade's quadrature factor {q:.4})",
        100.0 * worst_ct,
        100.0 * worst_cq,
        100.0 * worst_cq_q
    );
    assert!(worst_ct <= 0.02, "CT {worst_ct}");
    assert!(worst_cq <= 0.022, "CQ {worst_cq}");
    assert!(worst_cq_q <= 0.005, "CQ with the quadrature factor {worst_cq_q}");
}
