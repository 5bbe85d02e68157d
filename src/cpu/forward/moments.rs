//! One annulus' share of a disk pass (`disk::Disk::pass`): its element sums (outputs
//! and `Sum`s) and its element sensitivities summed against the azimuth functions of
//! [`KindCoefficients`], from which every kind's derivative rows follow once per annulus.
//! Twin of the annulus part of `shaders/forward/disk.wgsl`.

// Index loops keep this module comparable, line by line, to its WGSL twin.
#![allow(clippy::needless_range_loop)]

use super::disk::{DiskLoads, Element};
use super::unknowns::{KindCoefficients, Layout, Unknown, N_SUMS};
use crate::cpu::polar::wrap_angle;

/// The constant weights of one annulus' elements: `w = dr / N_psi`, the radius and the
/// flap moments' `sigma_e a`.
pub(super) struct AnnulusWeights {
    pub(super) w: f64,
    pub(super) r: f64,
    pub(super) a_ref: f64,
}

/// One annulus' element sums (outputs and `Sum`s) before its constant weights.
#[derive(Default)]
pub(super) struct AnnulusValues {
    pub(super) fz: f64,
    pub(super) fz_cos: f64,
    pub(super) fz_sin: f64,
    pub(super) fq: f64,
    pub(super) ch: f64,
    pub(super) lambda_thrust: f64,
    pub(super) thrust: f64,
    pub(super) lambda: f64,
    pub(super) induced_thrust: f64,
    pub(super) induced: f64,
    pub(super) reverse: f64,
    pub(super) stalled_q: f64,
    pub(super) q: f64,
    pub(super) max_alpha: f64,
}

impl AnnulusValues {
    /// Adds element `el` at azimuth `(sin, cos)` with flapping `beta`, inflow ratio
    /// `lambda` and induced part `induced`.
    pub(super) fn add(&mut self, el: &Element, (sp, cp): (f64, f64), beta: f64, lambda: f64, induced: f64) {
        self.fz += el.fz;
        self.fz_cos += el.fz * cp;
        self.fz_sin += el.fz * sp;
        self.fq += el.fq;
        self.ch += el.fq * sp - el.fz * beta * cp;
        self.lambda_thrust += lambda * el.fz.abs();
        self.thrust += el.fz.abs();
        self.lambda += lambda;
        self.induced_thrust += induced * el.fz;
        self.induced += induced;
        self.q += el.u2;
        if el.ut < 0.0 {
            self.reverse += 1.0;
        } else if el.chordwise {
            if el.stalled {
                self.stalled_q += el.u2;
            }
            self.max_alpha = self.max_alpha.max(wrap_angle(el.alpha));
        }
    }

    /// Adds the annulus' weighted values to the disk's sums and loads.
    pub(super) fn accumulate(&self, g: &AnnulusWeights, sums: &mut [f64; N_SUMS], loads: &mut DiskLoads) {
        let (w, rw) = (g.w, g.r * g.w);
        let flap = rw / g.a_ref;
        let values = [
            w * self.fz,
            flap * self.fz,
            2.0 * flap * self.fz_cos,
            2.0 * flap * self.fz_sin,
            w * self.ch,
            w * self.lambda_thrust,
            w * self.thrust,
            rw * self.lambda,
        ];
        for (sum, v) in sums.iter_mut().zip(values) {
            *sum += v;
        }
        loads.cq += rw * self.fq;
        loads.cp_induced += w * self.induced_thrust;
        loads.lambda_i_mean += rw * self.induced;
        loads.reverse_fraction += rw * self.reverse;
        loads.stall_fraction += rw * self.stalled_q;
        loads.max_alpha = loads.max_alpha.max(self.max_alpha);
    }
}

/// Rows of an annulus' derivative sums (before its constant weights): `dFz`, `dFz cos`,
/// `dFz sin`, the H-force's `dFq sin - dFz beta cos`, `lambda |dFz|`, `|dFz|`, `lambda`.
pub(super) const N_ROWS: usize = 7;
/// The rows an element's force sensitivities feed (all but `lambda`).
pub(super) const N_FORCE_ROWS: usize = 6;

/// One annulus' element sensitivities summed against the azimuth functions of
/// [`KindCoefficients`]: any kind's derivative rows follow from them once per annulus, so
/// each element costs the same whatever the number of unknowns.
#[derive(Default)]
pub(super) struct AnnulusMoments {
    /// The rows of `(dFz/dtheta, dFq/dtheta)` times `f_b`.
    pub(super) theta: [[f64; N_FORCE_ROWS]; 3],
    /// The rows of `(dFz/dUP, dFq/dUP)` times `g_b`.
    pub(super) up: [[f64; N_FORCE_ROWS]; 5],
    /// `-dFz cos psi f_b` (the H-force's direct flapping).
    pub(super) beta: [f64; 3],
    /// `|dFz| f_b` (the mean inflow's direct lambda).
    pub(super) lambda_thrust: [f64; 3],
    /// `f_b` (the area-weighted mean inflow).
    pub(super) lambda: [f64; 3],
}

impl AnnulusMoments {
    /// Adds element `el` at azimuth `(sin, cos)` with flapping `beta`, inflow ratio `lambda`,
    /// against the azimuth functions `basis` needs.
    pub(super) fn add(&mut self, el: &Element, (sp, cp): (f64, f64), beta: f64, lambda: f64, basis: Basis) {
        let sign = el.fz.signum();
        // The rows of a sensitivity pair (dFz, dFq).
        let rows = |z: f64, q: f64| [z, cp * z, sp * z, sp * q - beta * cp * z, lambda * sign * z, sign * z];
        let f = [1.0, cp, sp];
        if basis.theta {
            let th = rows(el.fz_theta, el.fq_theta);
            for (acc, fb) in self.theta.iter_mut().zip(f) {
                for (a, v) in acc.iter_mut().zip(th) {
                    *a += fb * v;
                }
            }
        }
        let up = rows(el.fz_up, el.fq_up);
        let g = [1.0, cp, sp, cp * cp, cp * sp];
        let n_up = if basis.second_harmonic { 5 } else { 3 };
        for (acc, gb) in self.up.iter_mut().zip(g).take(n_up) {
            for (a, v) in acc.iter_mut().zip(up) {
                *a += gb * v;
            }
        }
        for b in 0..3 {
            self.beta[b] -= el.fz * cp * f[b];
            self.lambda_thrust[b] += el.fz.abs() * f[b];
            self.lambda[b] += f[b];
        }
    }

    /// The derivative rows of a kind with coefficients `c`.
    pub(super) fn rows(&self, c: &KindCoefficients) -> [f64; N_ROWS] {
        let mut out = [0.0; N_ROWS];
        for (b, &k) in c.theta.iter().enumerate().filter(|(_, k)| **k != 0.0) {
            for (o, v) in out.iter_mut().zip(self.theta[b]) {
                *o += k * v;
            }
        }
        for (b, &k) in c.up.iter().enumerate().filter(|(_, k)| **k != 0.0) {
            for (o, v) in out.iter_mut().zip(self.up[b]) {
                *o += k * v;
            }
        }
        for b in 0..3 {
            out[3] += c.beta[b] * self.beta[b];
            out[4] += c.lambda[b] * self.lambda_thrust[b];
            out[6] += c.lambda[b] * self.lambda[b];
        }
        out
    }
}

/// Which azimuth functions a layout's unknowns need ([`KindCoefficients`]): the pitch's
/// (controls: not at fixed collective) and the second harmonics of `UP` (`beta1c`,
/// `beta1s`: fixed collective only).
#[derive(Clone, Copy, Debug)]
pub(super) struct Basis {
    /// `d theta` moments (`theta_75`, cyclic).
    pub theta: bool,
    /// `cos^2`, `cos sin` moments of `d UP`.
    pub second_harmonic: bool,
}

impl Basis {
    /// What the unknowns of `layout` (and the per-annulus inflows) need.
    pub fn of(layout: &Layout) -> Basis {
        let has = |u: Unknown| layout.unknowns[..layout.len].contains(&u);
        Basis {
            theta: has(Unknown::Theta75) || has(Unknown::Theta1c) || has(Unknown::Theta1s),
            second_harmonic: has(Unknown::Beta1c) || has(Unknown::Beta1s),
        }
    }
}

/// The derivatives of the disk's `Sum`s from an annulus' derivative rows `rows`.
pub(super) fn weighted(g: &AnnulusWeights, rows: &[f64; N_ROWS]) -> [f64; N_SUMS] {
    let (w, rw) = (g.w, g.r * g.w);
    let flap = rw / g.a_ref;
    [
        w * rows[0],
        flap * rows[0],
        2.0 * flap * rows[1],
        2.0 * flap * rows[2],
        w * rows[3],
        w * rows[4],
        w * rows[5],
        rw * rows[6],
    ]
}
