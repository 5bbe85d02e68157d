//! The vocabulary of the coupled forward-flight solve shared by the disk pass
//! (`disk`) and the trim (`trim`): its dense unknowns, how each kind of unknown moves an
//! annulus' elements, the disk-wide sums a pass accumulates, and a solve's layout of
//! unknowns. Generated into the WGSL prelude as `KIND_*` and `SUM_*` (`gpu::constants`);
//! twin of the head of `shaders/forward/disk.wgsl`.

/// One dense unknown of the coupled Newton solve ([`super::trim`]); the per-annulus
/// induced inflows of `inflow = "bemt"` are the sparse ones. The discriminants are the
/// kind indices of [`KindCoefficients::of`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(usize)]
pub enum Unknown {
    /// Collective theta_75.
    Theta75,
    /// Lateral cyclic theta_1c.
    Theta1c,
    /// Longitudinal cyclic theta_1s.
    Theta1s,
    /// Coning beta0.
    Beta0,
    /// Flapping beta1c (fixed collective).
    Beta1c,
    /// Flapping beta1s (fixed collective).
    Beta1s,
    /// The disk angle alpha_tpp (propulsive trim).
    DiskAngle,
    /// Drees' longitudinal gradient kx (`bemt`, `glauert`).
    DreesKx,
    /// The one mean induced inflow of `glauert` and `uniform`.
    MeanInflow,
}

impl Unknown {
    /// Every dense unknown, in discriminant order.
    pub const ALL: &'static [Unknown] = &[
        Unknown::Theta75,
        Unknown::Theta1c,
        Unknown::Theta1s,
        Unknown::Beta0,
        Unknown::Beta1c,
        Unknown::Beta1s,
        Unknown::DiskAngle,
        Unknown::DreesKx,
        Unknown::MeanInflow,
    ];

    /// The name of its `KIND_*` constant in the WGSL prelude.
    pub fn wgsl_name(self) -> &'static str {
        match self {
            Unknown::Theta75 => "THETA75",
            Unknown::Theta1c => "THETA1C",
            Unknown::Theta1s => "THETA1S",
            Unknown::Beta0 => "BETA0",
            Unknown::Beta1c => "BETA1C",
            Unknown::Beta1s => "BETA1S",
            Unknown::DiskAngle => "DISK_ANGLE",
            Unknown::DreesKx => "DREES_KX",
            Unknown::MeanInflow => "MEAN_INFLOW",
        }
    }
}

/// Every kind of unknown: the dense ones ([`Unknown`], by discriminant) and, last, an
/// annulus' own induced inflow (`bemt`).
pub const N_KINDS: usize = 10;
/// The kind index of an annulus' own induced inflow.
pub const KIND_ANNULUS_INFLOW: usize = 9;

/// How a kind of unknown moves the elements of one annulus, as coefficients on azimuth
/// functions: `d theta = sum_b theta[b] f_b(psi)` with `f = (1, cos, sin)`, `d UP = sum_b
/// up[b] g_b(psi)` with `g = (1, cos, sin, cos^2, cos sin)`, and likewise `d beta` (the
/// flapping the H-force weights) and `d lambda` (the inflow ratio the mean inflow weights)
/// on `f`. `UP = lambda + r dbeta/dpsi + mu beta cos psi`, `dbeta/dpsi = -beta1c sin psi +
/// beta1s cos psi`, `lambda = lambda_0 + li (1 + kx r cos psi + ky r sin psi)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KindCoefficients {
    /// On `f` for `d theta`.
    pub theta: [f64; 3],
    /// On `g` for `d UP`.
    pub up: [f64; 5],
    /// On `f` for `d beta`.
    pub beta: [f64; 3],
    /// On `f` for `d lambda`.
    pub lambda: [f64; 3],
}

impl KindCoefficients {
    /// The coefficients of kind `kind` on an annulus at radius `r` whose pitch moves by
    /// `theta_slope` per unit theta_75, with induced inflow `li`, Drees' gradients `kx`, `ky`,
    /// advance ratio `mu`, and `dl0_dalpha = mu / cos^2 alpha` (`lambda_0` in the disk angle).
    pub fn of(
        kind: usize,
        r: f64,
        theta_slope: f64,
        li: f64,
        (kx, ky): (f64, f64),
        mu: f64,
        dl0_dalpha: f64,
    ) -> Self {
        let mut c = KindCoefficients::default();
        match kind {
            0 => c.theta[0] = theta_slope,
            1 => c.theta[1] = 1.0,
            2 => c.theta[2] = 1.0,
            3 => (c.up[1], c.beta[0]) = (mu, 1.0),
            4 => (c.up[2], c.up[3], c.beta[1]) = (-r, mu, 1.0),
            5 => (c.up[1], c.up[4], c.beta[2]) = (r, mu, 1.0),
            6 => (c.up[0], c.lambda[0]) = (dl0_dalpha, dl0_dalpha),
            7 => (c.up[1], c.lambda[1]) = (li * r, li * r),
            // The mean inflow (`glauert`, `uniform`) and an annulus' own inflow (`bemt`).
            _ => {
                c.lambda = [1.0, kx * r, ky * r];
                c.up[..3].copy_from_slice(&c.lambda);
            }
        }
        c
    }
}

/// Most dense unknowns: four controls or flapping angles, the disk angle, Drees' kx and a
/// mean inflow cannot all occur; seven bounds every layout.
pub const MAX_DENSE: usize = 7;

/// The disk-wide sums a pass accumulates (indices into [`PassSums::sums`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sum {
    /// `CT = sum dFz w`.
    Ct,
    /// `M0 = sum dFz r w / (sigma_e a)`.
    M0,
    /// `M1c = sum 2 dFz r w cos psi / (sigma_e a)`.
    M1c,
    /// `M1s = sum 2 dFz r w sin psi / (sigma_e a)`.
    M1s,
    /// `CH = sum (dFq sin psi - dFz beta cos psi) w`.
    Ch,
    /// `sum lambda |dFz| w` (the thrust-weighted mean inflow's numerator).
    LambdaThrust,
    /// `sum |dFz| w` (its denominator).
    Thrust,
    /// `sum lambda r w` (the area-weighted mean inflow's numerator, for an unloaded disk).
    LambdaArea,
}

/// Number of [`Sum`]s.
pub const N_SUMS: usize = 8;

impl Sum {
    /// Every sum, in index order.
    pub const ALL: &'static [Sum] =
        &[Sum::Ct, Sum::M0, Sum::M1c, Sum::M1s, Sum::Ch, Sum::LambdaThrust, Sum::Thrust, Sum::LambdaArea];

    /// The name of its `SUM_*` constant in the WGSL prelude.
    pub fn wgsl_name(self) -> &'static str {
        match self {
            Sum::Ct => "CT",
            Sum::M0 => "M0",
            Sum::M1c => "M1C",
            Sum::M1s => "M1S",
            Sum::Ch => "CH",
            Sum::LambdaThrust => "LAMBDA_THRUST",
            Sum::Thrust => "THRUST",
            Sum::LambdaArea => "LAMBDA_AREA",
        }
    }
}

/// The dense unknowns of a solve, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// The unknowns; the first `len` are used.
    pub unknowns: [Unknown; MAX_DENSE],
    /// Number of dense unknowns.
    pub len: usize,
    /// `inflow = "bemt"`: one sparse unknown per annulus.
    pub per_annulus: bool,
}
