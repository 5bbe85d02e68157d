//! The output schema, declared once: every output column of a design with its name,
//! kind, unit, meaning and the modes it holds a value in. From the one declaration in
//! this file come the result types both evaluation paths fill ([`DesignResult`],
//! [`ForwardOutputs`], [`MissionOutputs`]), the GPU records ([`SharedRecord`],
//! [`ForwardRecord`], `#[repr(C)]`) with their WGSL twins and column accessors (the
//! generated prelude, [`wgsl_records`]), the columns table ([`COLUMNS`]: `points.csv`,
//! objectives, constraints, heatmaps, `columns.csv`) and the layout test.
//!
//! Adding a column: one line below, and the code that computes it in the CPU kernel and
//! its WGSL twin (a GPU kernel writes `rec.values[COL_<NAME>]`); nothing else.
//!
//! Groups: the shared columns are written in every mode (and are the hover condition in
//! mission mode), the forward columns in forward mode, the mission columns in mission mode
//! (a cruise point's column only up to the mission's cruise points). The modes of a column
//! say where it can hold a value; elsewhere it is refused as an objective, constraint or
//! heatmap value.
//!
//! Kinds: `value` (an `f64`; on the GPU an `f32`), `optional` (`Option<f64>`: empty where
//! it does not apply; on the GPU an `f32` with its bit in the record's `present` mask),
//! `count` (a `u32`; on the GPU an `f32`, exact below 2^24).

use crate::model::mode::{ModeKind, Modes};
use bytemuck::{Pod, Zeroable};

/// How a column's value is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A number (`f64`).
    Value,
    /// A number where it applies (`Option<f64>`).
    Optional,
    /// A whole number (`u32`).
    Count,
}

/// Which part of a [`DesignResult`] holds a column, and so which modes write it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The outputs of every mode.
    Shared,
    /// Forward flight's outputs ([`ForwardOutputs`]).
    Forward,
    /// Mission mode's outputs ([`MissionOutputs`]).
    Mission,
}

/// One output column.
pub struct Column {
    /// Header name (units in the name's suffix or in `unit`).
    pub name: &'static str,
    /// Unit, `-` for non-dimensional.
    pub unit: &'static str,
    /// What it holds.
    pub doc: &'static str,
    /// How it is stored.
    pub kind: Kind,
    /// Which part of the result holds it.
    pub group: Group,
    /// The modes where it holds a value.
    pub modes: Modes,
    /// A mission column of one cruise point: its position in `cruise_advance_ratios`.
    pub cruise_point: Option<usize>,
    /// Reads the value; `None` is an empty cell.
    pub get: fn(&DesignResult) -> Option<f64>,
}

macro_rules! schema_type {
    (value) => { f64 };
    (optional) => { Option<f64> };
    (count) => { u32 };
}

macro_rules! schema_kind {
    (value) => {
        Kind::Value
    };
    (optional) => {
        Kind::Optional
    };
    (count) => {
        Kind::Count
    };
}

macro_rules! schema_get {
    (value, $v:expr) => {
        Some($v)
    };
    (optional, $v:expr) => {
        $v
    };
    (count, $v:expr) => {
        Some(f64::from($v))
    };
}

/// A GPU record's `f32` slot of a value (an absent optional one is 0).
#[cfg(test)]
macro_rules! schema_to_gpu {
    (value, $v:expr) => {
        $v as f32
    };
    (optional, $v:expr) => {
        $v.map_or(0.0, |v| v as f32)
    };
    (count, $v:expr) => {
        $v as f32
    };
}

/// A value from a GPU record's `f32` slot `$x` and its `present` bit.
macro_rules! schema_from_gpu {
    (value, $x:expr, $present:expr) => {
        f64::from($x)
    };
    (optional, $x:expr, $present:expr) => {
        $present.then(|| f64::from($x))
    };
    (count, $x:expr, $present:expr) => {
        $x as u32
    };
}

macro_rules! output_schema {
    (
        shared { $( $s:ident : $sk:ident, $su:literal, $sm:expr, $sd:literal; )* }
        forward { $( $f:ident : $fk:ident, $fu:literal, $fd:literal; )* }
        mission { $( $m:ident : $mk:ident, $mu:literal, $mc:expr, $md:literal; )* }
    ) => {
        /// The outputs of one evaluated design (the columns of `points.csv` after the
        /// inputs): the shared columns, the status, and the mode's own outputs. Its JSON
        /// (shard states) keeps every number exactly (`model::exact`).
        #[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct DesignResult {
            $( #[doc = $sd] #[serde(with = "crate::model::exact")] pub $s: schema_type!($sk), )*
            /// Status bits (`model::status`).
            pub status: u32,
            /// Forward-flight outputs (`mode = "forward"` only).
            pub forward: Option<ForwardOutputs>,
            /// Mission outputs (`mode = "mission"` only): the cruise points.
            pub mission: Option<MissionOutputs>,
        }

        /// The outputs only forward flight has.
        #[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct ForwardOutputs {
            $( #[doc = $fd] #[serde(with = "crate::model::exact")] pub $f: schema_type!($fk), )*
        }

        /// The outputs only mission mode has: the cruise powers and their weighted means.
        #[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct MissionOutputs {
            $( #[doc = $md] #[serde(with = "crate::model::exact")] pub $m: schema_type!($mk), )*
        }

        /// Positions of the shared columns (their slots in [`SharedRecord::values`]).
        #[allow(non_camel_case_types, dead_code)]
        #[repr(usize)]
        enum SharedSlot { $( $s, )* }

        /// Positions of the forward columns (their slots in [`ForwardRecord::values`]).
        #[allow(non_camel_case_types, dead_code)]
        #[repr(usize)]
        enum ForwardSlot { $( $f, )* }

        /// Number of shared columns.
        pub const N_SHARED: usize = [$( stringify!($s) ),*].len();
        /// Number of forward columns.
        pub const N_FORWARD: usize = [$( stringify!($f) ),*].len();

        /// Every output column, shared, then forward, then mission, in `points.csv` order.
        pub const COLUMNS: &[Column] = &[
            $( Column {
                name: stringify!($s), unit: $su, doc: $sd, kind: schema_kind!($sk),
                group: Group::Shared, modes: $sm, cruise_point: None,
                get: |r| schema_get!($sk, r.$s),
            }, )*
            $( Column {
                name: stringify!($f), unit: $fu, doc: $fd, kind: schema_kind!($fk),
                group: Group::Forward, modes: Modes::FORWARD, cruise_point: None,
                get: |r| r.forward.as_ref().and_then(|f| schema_get!($fk, f.$f)),
            }, )*
            $( Column {
                name: stringify!($m), unit: $mu, doc: $md, kind: schema_kind!($mk),
                group: Group::Mission, modes: Modes::MISSION, cruise_point: $mc,
                get: |r| r.mission.as_ref().and_then(|m| schema_get!($mk, m.$m)),
            }, )*
        ];

        impl SharedRecord {
            /// The record of a result's shared columns (what a GPU kernel writes).
            #[cfg(test)]
            pub fn of(r: &DesignResult) -> SharedRecord {
                let mut rec = SharedRecord { status: r.status, ..Default::default() };
                $( rec.set(SharedSlot::$s as usize, schema_to_gpu!($sk, r.$s), schema_present!($sk, r.$s)); )*
                rec
            }

            /// The result of this record's shared columns and status (f32 widened to
            /// f64; the mode's own outputs `None`).
            pub fn to_result(&self) -> DesignResult {
                DesignResult {
                    $( $s: schema_from_gpu!($sk, self.values[SharedSlot::$s as usize],
                        self.has(SharedSlot::$s as usize)), )*
                    status: self.status,
                    forward: None,
                    mission: None,
                }
            }
        }

        impl ForwardRecord {
            /// The result of this record: its shared and forward columns.
            pub fn to_result(&self) -> DesignResult {
                let mut r = self.head.to_result();
                r.forward = Some(ForwardOutputs {
                    $( $f: schema_from_gpu!($fk, self.values[ForwardSlot::$f as usize],
                        (self.present >> (ForwardSlot::$f as usize)) & 1 != 0), )*
                });
                r
            }

            /// The record of a forward-flight result (what the GPU kernel writes).
            #[cfg(test)]
            pub fn of(r: &DesignResult) -> ForwardRecord {
                let mut rec = ForwardRecord { head: SharedRecord::of(r), ..Default::default() };
                let f = r.forward.unwrap_or_default();
                $(
                    rec.values[ForwardSlot::$f as usize] = schema_to_gpu!($fk, f.$f);
                    if schema_present!($fk, f.$f) {
                        rec.present |= 1 << (ForwardSlot::$f as usize);
                    }
                )*
                rec
            }
        }
    };
}

/// Whether a value is present (an optional one may not be).
#[cfg(test)]
macro_rules! schema_present {
    (value, $v:expr) => {
        true
    };
    (optional, $v:expr) => {
        $v.is_some()
    };
    (count, $v:expr) => {
        true
    };
}

output_schema! {
    shared {
        collective_deg: value, "deg", Modes::ALL, "Collective pitch theta_75 (trimmed, or as given)";
        ct: value, "-", Modes::ALL, "Thrust coefficient T / (rho A (Omega R)^2)";
        cp: value, "-", Modes::ALL, "Power coefficient P / (rho A (Omega R)^3), equal to CQ";
        ct_over_sigma: value, "-", Modes::ALL, "Blade loading CT / sigma_e";
        figure_of_merit: optional, "-", Modes::HOVER.or(Modes::MISSION), "CT^1.5 / sqrt(2) / CP; hover (climb speed 0) with CT, CP > 0 only, else empty (always empty in forward mode)";
        kappa: optional, "-", Modes::ALL, "Induced power factor: integral lambda_i dCT / (CT lambda_i,ideal), the ideal from momentum theory (hover: CT^1.5/sqrt 2; forward: Glauert CT^2 / (2 sqrt(mu^2 + lambda^2)) at the same disk angle); CT > 0 only";
        cp_induced: value, "-", Modes::ALL, "Induced plus climb power coefficient, integral lambda dCT, plus the swirl loss where swirl is on (forward: integral (lambda_i + lambda_c) dCT)";
        cp_profile: value, "-", Modes::ALL, "Profile power coefficient CP - cp_induced (forward: CP - cp_induced - cp_parasite, the profile drag power integral 1/2 sigma u^3 cd)";
        thrust_n: value, "N", Modes::ALL, "Rotor thrust";
        power_kw: value, "kW", Modes::ALL, "Shaft power";
        torque_nm: value, "N m", Modes::ALL, "Shaft torque";
        induced_velocity_mps: value, "m/s", Modes::ALL, "Mean induced velocity over the blade annuli (area-weighted), positive down";
        tip_mach: value, "-", Modes::ALL, "Tip Mach number Omega R / a";
        re_75: value, "-", Modes::ALL, "Reynolds number at 0.75 R from the rotational speed there, rho (0.75 Omega R) c(0.75 R) / mu (the sections' own Reynolds numbers use their resultant speed)";
        max_alpha_deg: value, "deg", Modes::ALL, "Largest section angle of attack (forward: where the flow is mostly chordwise, UT >= |UP|)";
        stall_fraction: value, "-", Modes::ALL, "Fraction of the blade span (r0..1) beyond a stall angle (forward: share of the disk dynamic pressure, area weighted by u^2, where UT >= |UP|: retreating-blade and advancing-tip stall, not the reverse-flow region)";
        rpm: value, "rpm", Modes::ALL, "Rotor speed Omega in revolutions per minute: 60 tip_speed_mps / (2 pi radius_m)";
        chord_m: value, "m", Modes::ALL, "Blade chord at 0.75 R: pi R solidity / blades (solidity is the thrust-weighted value, the chord's at 0.75 R)";
    }
    forward {
        airspeed_mps: value, "m/s", "Forward: flight speed mu Omega R / cos alpha_tpp (the free stream's component in the reference plane is mu Omega R; climb_speed_mps is apart)";
        airspeed_kt: value, "kt", "Forward: airspeed_mps in knots (1 kt = 1852/3600 m/s)";
        cp_parasite: value, "-", "Forward: parasite (propulsive) power coefficient mu (CT tan alpha_tpp - CH); in propulsive trim the airframe drag power 1/2 (f/A) mu^3 / cos^2 alpha_tpp";
        cp_climb: value, "-", "Forward: climb power coefficient lambda_c CT (a part of cp_induced)";
        l_over_de: optional, "-", "Forward: rotor lift-to-effective-drag CT mu / (CP - cp_parasite); empty where the denominator is not positive";
        theta_1c_deg: value, "deg", "Forward: lateral cyclic theta_1c (pitch term theta_1c cos psi)";
        theta_1s_deg: value, "deg", "Forward: longitudinal cyclic theta_1s (pitch term theta_1s sin psi)";
        beta0_deg: value, "deg", "Forward: coning angle beta0";
        beta1c_deg: value, "deg", "Forward: longitudinal flapping beta1c relative to the reference plane (0 when trimmed to a thrust target: the reference plane is the tip-path plane)";
        beta1s_deg: value, "deg", "Forward: lateral flapping beta1s relative to the reference plane (0 when trimmed)";
        disk_angle_deg: value, "deg", "Forward: tip-path-plane angle alpha_tpp, positive tilted forward (given, or from propulsive trim)";
        ch: value, "-", "Forward: rotor H-force coefficient H / (rho A (Omega R)^2), in the tip-path plane, aft positive";
        inflow_ratio: value, "-", "Forward: thrust-weighted mean inflow ratio lambda through the tip-path plane (mu tan alpha_tpp + lambda_c + lambda_i)";
        advancing_tip_mach: value, "-", "Forward: advancing-tip Mach number M_tip (1 + mu)";
        reverse_flow_fraction: value, "-", "Forward: fraction of the disk area (r0..1) in reverse flow, UT < 0";
        trim_iterations: count, "-", "Forward: coupled Newton iterations of the trim (or of the free-flapping solve)";
    }
    mission {
        cruise_power_kw: value, "kW", None, "Mission: cruise-weighted mean shaft power over the cruise points, sum w_k P_k / sum w_k (w_k: cruise_weights; each point level flight in propulsive trim at the design's weight)";
        mission_power_kw: value, "kW", None, "Mission: time-weighted mean shaft power over the mission, (w_h P_hover + sum w_k P_k) / (w_h + sum w_k) (w_h: hover_weight; P_hover is power_kw)";
        cruise1_power_kw: optional, "kW", Some(0), "Mission: shaft power at the first cruise advance ratio";
        cruise2_power_kw: optional, "kW", Some(1), "Mission: shaft power at the second cruise advance ratio";
        cruise3_power_kw: optional, "kW", Some(2), "Mission: shaft power at the third cruise advance ratio";
        cruise4_power_kw: optional, "kW", Some(3), "Mission: shaft power at the fourth cruise advance ratio";
    }
}

/// One knot in m/s (`airspeed_kt`; `KNOT_MPS` in the prelude).
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// The GPU record of one design's shared columns: slot `i` of `values` holds column `i`
/// of [`COLUMNS`] in f32, `present` has bit `i` set where an optional column holds a value.
/// WGSL twin: `struct SharedRecord` of the generated prelude ([`wgsl_records`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SharedRecord {
    /// The shared columns, in [`COLUMNS`] order.
    pub values: [f32; N_SHARED],
    /// Status bits.
    pub status: u32,
    /// Bit `i`: optional column `i` holds a value.
    pub present: u32,
}

impl SharedRecord {
    /// Sets slot `i` (and its present bit).
    #[cfg(test)]
    fn set(&mut self, i: usize, v: f32, present: bool) {
        self.values[i] = v;
        if present {
            self.present |= 1 << i;
        }
    }

    /// Whether slot `i` holds a value (always, for a non-optional column).
    fn has(&self, i: usize) -> bool {
        COLUMNS[i].kind != Kind::Optional || (self.present >> i) & 1 != 0
    }
}

/// The GPU record of one forward-flight design: the shared columns, then the forward ones
/// (slot `i` of `values` holds column `N_SHARED + i`; `present` as in [`SharedRecord`]),
/// and the kernel's own `flags` ([`RECORD_LOOPS_CUT`]). WGSL twin: `struct ForwardRecord`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ForwardRecord {
    /// The shared columns (`shared` and `common` are WGSL keywords).
    pub head: SharedRecord,
    /// The forward columns, in [`COLUMNS`] order.
    pub values: [f32; N_FORWARD],
    /// Bit `i`: optional forward column `i` holds a value.
    pub present: u32,
    /// Kernel flags (not outputs).
    pub flags: u32,
}

/// `ForwardRecord::flags` bit: the driver ended the kernel's loops early (llvmpipe's cap of
/// 65535 loop iterations per invocation); the record is not a result.
pub const RECORD_LOOPS_CUT: u32 = 1;

const _: () = assert!(N_SHARED <= 32 && N_FORWARD <= 32, "one present bit per column");

/// Looks an output column up by name.
pub fn find(name: &str) -> Option<&'static Column> {
    COLUMNS.iter().find(|c| c.name == name)
}

/// The output columns a mode writes, in `points.csv` order: the shared ones, then the
/// mode's own (in mission mode, the summary columns and those of its `cruise_points`).
pub fn mode_columns(kind: ModeKind, cruise_points: usize) -> impl Iterator<Item = &'static Column> {
    COLUMNS.iter().filter(move |c| match c.group {
        Group::Shared => true,
        Group::Forward => kind == ModeKind::Forward,
        Group::Mission => kind == ModeKind::Mission && c.cruise_point.is_none_or(|k| k < cruise_points),
    })
}

/// WGSL declarations of the records and their column accessors (part of the generated
/// prelude): `COL_<NAME>` (the position in [`COLUMNS`]), `N_COLUMNS`, `N_SHARED_COLUMNS`,
/// `N_FORWARD_COLUMNS`, the optional columns' masks, `struct SharedRecord`,
/// `struct ForwardRecord`, `RECORD_LOOPS_CUT`, `set_shared` / `set_forward` (what a kernel
/// writes a column with), and `shared_column` / `forward_column` returning a `Value` (the
/// value and whether it holds one).
pub fn wgsl_records() -> String {
    let mut s = format!("const KNOT_MPS: f32 = {KNOT_MPS:?};\n");
    for (i, c) in COLUMNS.iter().enumerate() {
        s.push_str(&format!("const COL_{}: u32 = {i}u;\n", c.name.to_uppercase()));
    }
    let optional = |group: Group, offset: usize| -> u32 {
        COLUMNS
            .iter()
            .enumerate()
            .filter(|(_, c)| c.group == group && c.kind == Kind::Optional)
            .fold(0, |m, (i, _)| m | 1 << (i - offset))
    };
    s.push_str(&format!(
        "const N_COLUMNS: u32 = {}u;\nconst N_SHARED_COLUMNS: u32 = {N_SHARED}u;\nconst N_FORWARD_COLUMNS: u32 = {N_FORWARD}u;\n\
         const SHARED_OPTIONAL: u32 = {}u;\nconst FORWARD_OPTIONAL: u32 = {}u;\nconst RECORD_LOOPS_CUT: u32 = {RECORD_LOOPS_CUT}u;\n",
        COLUMNS.len(),
        optional(Group::Shared, 0),
        optional(Group::Forward, N_SHARED),
    ));
    s.push_str(WGSL_RECORDS);
    s
}

/// The records' WGSL (sizes from the constants above).
const WGSL_RECORDS: &str = r#"
struct SharedRecord {
    values: array<f32, N_SHARED_COLUMNS>,
    status: u32,
    present: u32,
}

struct ForwardRecord {
    head: SharedRecord,
    values: array<f32, N_FORWARD_COLUMNS>,
    present: u32,
    flags: u32,
}

// A column's value and whether it holds one.
struct Value {
    v: f32,
    ok: bool,
}

// Sets shared column `c` (`COL_*`) of a record (and its present bit: an optional column a
// kernel does not set stays empty).
fn set_shared(rec: ptr<function, SharedRecord>, c: u32, v: f32) {
    (*rec).values[c] = v;
    (*rec).present |= 1u << c;
}

// Sets forward column `c` (`COL_*`) of a record (and its present bit).
fn set_forward(rec: ptr<function, ForwardRecord>, c: u32, v: f32) {
    let k = c - N_SHARED_COLUMNS;
    (*rec).values[k] = v;
    (*rec).present |= 1u << k;
}

// Column `c` (`COL_*`) of a shared record: absent beyond the shared columns.
fn shared_column(r: SharedRecord, c: u32) -> Value {
    if c >= N_SHARED_COLUMNS {
        return Value(0.0, false);
    }
    let optional = ((SHARED_OPTIONAL >> c) & 1u) != 0u;
    return Value(r.values[c], !optional || ((r.present >> c) & 1u) != 0u);
}

// Column `c` (`COL_*`) of a forward record: absent beyond the forward columns.
fn forward_column(r: ForwardRecord, c: u32) -> Value {
    if c < N_SHARED_COLUMNS {
        return shared_column(r.head, c);
    }
    let k = c - N_SHARED_COLUMNS;
    if k >= N_FORWARD_COLUMNS {
        return Value(0.0, false);
    }
    let optional = ((FORWARD_OPTIONAL >> k) & 1u) != 0u;
    return Value(r.values[k], !optional || ((r.present >> k) & 1u) != 0u);
}
"#;

impl MissionOutputs {
    /// The power of cruise point `k` [kW], `None` beyond the mission's cruise points.
    pub fn cruise_point(&self, k: usize) -> Option<f64> {
        [self.cruise1_power_kw, self.cruise2_power_kw, self.cruise3_power_kw, self.cruise4_power_kw]
            .get(k)
            .copied()
            .flatten()
    }

    /// Sets the power of cruise point `k` (`k` below `MAX_CRUISE_POINTS`).
    pub fn set_cruise_point(&mut self, k: usize, kw: f64) {
        let slot = match k {
            0 => &mut self.cruise1_power_kw,
            1 => &mut self.cruise2_power_kw,
            2 => &mut self.cruise3_power_kw,
            _ => &mut self.cruise4_power_kw,
        };
        *slot = Some(kw);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_records_round_trip() {
        let mut names: Vec<_> = COLUMNS.iter().map(|c| c.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), COLUMNS.len());
        let mut r = DesignResult {
            ct: 0.006,
            figure_of_merit: Some(0.75),
            kappa: None,
            status: 4,
            ..Default::default()
        };
        r.forward = Some(ForwardOutputs {
            l_over_de: Some(5.5),
            trim_iterations: 7,
            ch: -1e-4,
            ..Default::default()
        });
        let back = ForwardRecord::of(&r).to_result();
        assert_eq!(back.status, 4);
        assert_eq!(back.figure_of_merit, Some(0.75f32 as f64));
        assert_eq!(back.kappa, None);
        let f = back.forward.unwrap();
        assert_eq!((f.trim_iterations, f.l_over_de), (7, Some(5.5)));
        assert_eq!(f.ch, -1e-4f32 as f64);
    }
}
