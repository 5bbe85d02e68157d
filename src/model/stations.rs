//! The spanwise loads of a solved design: one [`StationRow`] per radial station
//! (`stations.csv`), and the blade elements of a forward-flight disk ([`DiskMap`], the
//! `disk_<value>` figures). The columns of `stations.csv` are declared once, here
//! ([`STATION_COLUMNS`]): the row struct, the CSV header and `columns.csv` all come from
//! that declaration.
//!
//! Hover (and a mission's hover point): each row is the annulus' element at the trimmed
//! collective. Forward flight: each row holds the means over the `azimuth_stations`
//! equally spaced azimuths of the annulus (the trapezoid rule the disk integrals use), so
//! that `dct_dr` and `dcp_dr` integrate to CT and CP exactly as in hover; the azimuth
//! picture is the [`DiskMap`].

/// Declares [`StationRow`] and [`STATION_COLUMNS`] from one list of `field, unit, doc`.
macro_rules! station_columns {
    ($($field:ident, $unit:literal, $doc:literal;)*) => {
        /// One row of `stations.csv`: a radial station of a chosen design.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct StationRow {
            /// The design's index in the grid.
            pub design_index: u64,
            $(#[doc = $doc] pub $field: f64,)*
        }

        /// The columns of `stations.csv` after `design_index`, in order: name, unit,
        /// description.
        pub const STATION_COLUMNS: &[[&str; 3]] = &[$([stringify!($field), $unit, $doc],)*];

        impl StationRow {
            /// The values of [`STATION_COLUMNS`], in order.
            pub fn values(&self) -> Vec<f64> {
                vec![$(self.$field),*]
            }
        }
    };
}

station_columns! {
    r, "-", "Radius of the station r = y/R (the midpoint of its annulus)";
    dr, "-", "Width of the station's annulus dr (the midpoint rule's weight: sum dct_dr dr = CT)";
    r_m, "m", "Radius of the station y = r R";
    chord_m, "m", "Blade chord c(r) = sigma(r) pi R / N";
    twist_deg, "deg", "Blade pitch theta(r) at the design's collective: collective plus built-in twist (forward: azimuth mean, the cyclic averages out), so alpha = twist - phi";
    phi_deg, "deg", "Inflow angle phi = atan2(UP, UT) (forward: azimuth mean; near +-180 in reverse flow)";
    alpha_deg, "deg", "Angle of attack theta - phi (forward: azimuth mean of theta - phi)";
    cl, "-", "Section lift coefficient (forward: azimuth mean)";
    cd, "-", "Section drag coefficient (forward: azimuth mean)";
    loss_factor, "-", "Prandtl tip and hub loss factor F (forward: F of the annulus momentum balance of inflow = bemt at the annulus' mean inflow angle; 1 for the glauert and uniform inflow models)";
    inflow_ratio, "-", "Inflow ratio lambda = (V_c + v_i) / (Omega R) through the disk (forward: azimuth mean, through the tip-path plane)";
    swirl_ratio, "-", "Swirl (tangential induced velocity) over the tip speed a' r, with a' the tangential induction factor (0 without swirl; forward: 0)";
    dct_dr, "-", "Thrust gradient dCT/dr = 1/2 sigma u^2 cn (forward: azimuth mean)";
    dcp_dr, "-", "Power gradient dCP/dr = 1/2 sigma u^2 cq r, plus the swirl loss 4 F |lambda| a'^2 r^3 where swirl is on (forward: azimuth mean)";
    mach, "-", "Section Mach number of the resultant velocity, M_tip u (forward: azimuth mean)";
    re, "-", "Section Reynolds number rho W c / mu, W the resultant velocity and mu from Sutherland's law at the air's temperature (forward: azimuth mean)";
}

/// The elements of a forward-flight disk, for the disk figures: azimuth `k` of
/// `azimuths` (`psi_k = 360 k / azimuths` deg, 0 downstream, 90 on the advancing side)
/// and station `j` of `r` at `[k * r.len() + j]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DiskMap {
    /// The design's index in the grid.
    pub design_index: u64,
    /// Advance ratio mu.
    pub mu: f64,
    /// Root cut-out r0.
    pub root_cutout: f64,
    /// Station radii (midpoints).
    pub r: Vec<f64>,
    /// Number of azimuth stations.
    pub azimuths: usize,
    /// Angle of attack [deg], wrapped to (-180, 180].
    pub alpha_deg: Vec<f64>,
    /// Lift coefficient.
    pub cl: Vec<f64>,
    /// Tangential velocity UT = r + mu sin psi: reverse flow where negative.
    pub ut: Vec<f64>,
    /// `UT >= |UP|`: the flow is mostly chordwise (where `max_alpha_deg` looks).
    pub chordwise: Vec<bool>,
}

impl DiskMap {
    /// Azimuth `k` [rad].
    pub fn psi(&self, k: usize) -> f64 {
        2.0 * std::f64::consts::PI * k as f64 / self.azimuths as f64
    }

    /// Whether element `(k, j)` lies inside the reverse-flow circle `r < -mu sin psi`.
    pub fn in_reverse_circle(&self, k: usize, j: usize) -> bool {
        self.r[j] < -self.mu * self.psi(k).sin()
    }
}

/// The spanwise loads of the chosen designs: `stations.csv`'s rows, and the best
/// forward design's disk.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Spanwise {
    /// Every station of every design of `optimum.csv`, in its order, root to tip.
    pub rows: Vec<StationRow>,
    /// The disk of the best design (forward flight).
    pub disk: Option<DiskMap>,
}
