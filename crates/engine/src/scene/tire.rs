//! The tire a scene names: the built-in set or a `.tir` file, the MF 5.2 scaling factors a scene
//! puts on top of it and their checks, and the warnings for a tire that does not fit the car.
//!
//! `tire: (file: "x.tir", scaling: (lky: 1.2, lmuy: 0.9))`: each factor written MULTIPLIES the
//! set's own value of that factor (the file's `LKY`, the built-in set's [`BUILTIN_LKY`]); a factor
//! left out is 1, so a user's file is used as it is.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::schema::TireSpec;
use crate::driveline::ParamError;
use crate::tire::{MfCoefficients, TirError};
use crate::vehicle::{Axle, CORNER_NAMES, VehicleParams, corners, range};

/// The built-in tire's cornering-stiffness scaling factor LKY, one of the calibrated values
/// (README, "Calibration").
///
/// The built-in set is Pacejka's 205/60R15 (Table A3.1, [`MfCoefficients::default`], whose own
/// LKY is 1): 11.5 per radian of load at FNOMIN = 4 kN and 12.9 at this car's static rear load
/// (2.58 kN). Physical range: passenger-car radials have 11-19 % of the load per degree
/// (6.3-10.9 per radian) and 60-series and lower tires up to 25-30 % (14-17 per radian)
/// (Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, pp. 347-355, as quoted in
/// McHenry's SMAC documentation; test `tests/tire_reference.rs`), so for this 60-series set
/// LKY may lie between about 0.5 and 1.3. The calibration rows ask for more (the brake-only
/// turn's y(5 s) alone would take 1.8, i.e. 23 per radian: a race tire), so LKY sits at the
/// range's top, 1.3 (16.8 per radian, 29 % per degree, at the static rear load), and the gap is
/// reported.
pub const BUILTIN_LKY: f64 = 1.3;

/// The built-in tire: Pacejka's 205/60R15 set with [`BUILTIN_LKY`].
pub fn builtin_tire() -> MfCoefficients {
    MfCoefficients {
        lky: BUILTIN_LKY,
        ..MfCoefficients::default()
    }
}

/// One scaling factor's rule: `Positive` where 0 leaves no force (a shape, peak or stiffness
/// factor, or one the equations divide by), `NonNegative` where 0 switches a term off (a shift, a
/// curvature, a combined-slip interaction).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FactorRange {
    Positive,
    NonNegative,
}

/// One scaling factor of a scene: (field name, `.tir` key, value, allowed range).
pub(super) type FactorEntry = (&'static str, &'static str, Option<f64>, FactorRange);

macro_rules! scaling {
    ($($field:ident $key:literal $range:ident $what:literal;)*) => {
        /// The MF 5.2 scaling factors (Pacejka 2006, section 4.3.2: "user scaling factors", 1 by
        /// default), each one multiplying the tire set's own value of the same factor; `None`
        /// (left out of the scene) is 1.
        ///
        /// Allowed values: finite and > 0 for the factors the force needs (`LFZO` divides the
        /// load change (4.E2a); `LCX`, `LMUX`, `LKX`, `LCY`, `LMUY`, `LKY` at 0 leave no force),
        /// finite and >= 0 for the others (0 switches their term off). No tighter physical range
        /// is imposed: the factors are the user's adjustment of a measured tire (road friction,
        /// a tire the file does not quite describe), and the file's own values are the
        /// physical reference.
        #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct TireScaling {
            $(
                #[doc = concat!("`", $key, "`: ", $what, ".")]
                #[serde(skip_serializing_if = "Option::is_none")]
                pub $field: Option<f64>,
            )*
        }

        impl TireScaling {
            /// Multiplies each factor given onto the set's own value.
            pub fn apply(&self, c: &mut MfCoefficients) {
                $(
                    if let Some(f) = self.$field {
                        c.$field *= f;
                    }
                )*
            }

            /// Puts each factor `over` gives in the place of this one's.
            fn override_with(&mut self, over: &TireScaling) {
                $(
                    if over.$field.is_some() {
                        self.$field = over.$field;
                    }
                )*
            }

            /// Every factor by its `.tir` key, with its value (`None`: left out, i.e. 1).
            pub fn factors(&self) -> Vec<(&'static str, Option<f64>)> {
                vec![$(($key, self.$field),)*]
            }

            /// Every factor: (scene field name, `.tir` key, value, allowed range).
            pub(super) fn entries(&self) -> Vec<FactorEntry> {
                vec![$((stringify!($field), $key, self.$field, FactorRange::$range),)*]
            }
        }
    };
}

scaling! {
    lfzo "LFZO" Positive "nominal load Fz0";
    lcx "LCX" Positive "Fx shape factor";
    lmux "LMUX" Positive "Fx peak friction coefficient";
    lex "LEX" NonNegative "Fx curvature factor";
    lkx "LKX" Positive "longitudinal slip stiffness";
    lhx "LHX" NonNegative "Fx horizontal shift";
    lvx "LVX" NonNegative "Fx vertical shift";
    lcy "LCY" Positive "Fy shape factor";
    lmuy "LMUY" Positive "Fy peak friction coefficient";
    ley "LEY" NonNegative "Fy curvature factor";
    lky "LKY" Positive "cornering stiffness";
    lhy "LHY" NonNegative "Fy horizontal shift";
    lvy "LVY" NonNegative "Fy vertical shift";
    lxal "LXAL" NonNegative "slip-angle influence on Fx";
    lyka "LYKA" NonNegative "slip-ratio influence on Fy";
    lvyka "LVYKA" NonNegative "slip-ratio induced side force";
    lsgkp "LSGKP" Positive "longitudinal relaxation length";
    lsgal "LSGAL" Positive "lateral relaxation length";
}

impl TireScaling {
    /// These factors with `over`'s given ones in their place (a factor `over` leaves out keeps
    /// this one's value).
    pub fn overridden_by(&self, over: &TireScaling) -> TireScaling {
        let mut out = *self;
        out.override_with(over);
        out
    }

    /// Checks every factor given against its rule (see the type's doc: > 0 where the force needs
    /// the factor, >= 0 where 0 switches a term off); the first problem found, named by the
    /// factor's field (`lky`).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (field, key, value, rule) in self.entries() {
            let Some(x) = value else { continue };
            let (ok, allowed) = match rule {
                FactorRange::Positive => (x > 0.0, "> 0"),
                FactorRange::NonNegative => (x >= 0.0, ">= 0 (0 switches the term off)"),
            };
            range(
                field,
                x,
                ok,
                &format!("a factor {allowed} multiplying the tire's own {key}, or None (1)"),
            )?;
        }
        Ok(())
    }
}

/// One axle's own tire, where it differs from the one the scene gives for both
/// ([`TireSpec`]): a file in the place of the shared one, and factors in the place of the shared
/// ones (a factor left out keeps the shared value, itself 1 when left out).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AxleTire {
    /// A .tir file for this axle (relative to the scene file, as `tire.file`); None: the
    /// shared one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Scaling factors for this axle, each overriding the shared factor of its name.
    #[serde(skip_serializing_if = "TireScaling::is_empty")]
    pub scaling: TireScaling,
}

impl AxleTire {
    /// Whether it overrides nothing (then the axle's tire is the shared one).
    pub fn is_empty(&self) -> bool {
        self.file.is_none() && self.scaling.is_empty()
    }
}

impl TireScaling {
    /// Whether no factor is given.
    pub fn is_empty(&self) -> bool {
        *self == TireScaling::default()
    }
}

impl TireSpec {
    /// The tire of `axle` as a single-tire spec: the axle's own file where it gives one, else the
    /// shared one; the shared factors with the axle's own in their place; the old
    /// `cornering_stiffness_scale` as it is. For a scene without per-axle tires it is the spec
    /// itself, so both axles get the very coefficients the one tire had.
    pub fn for_axle(&self, axle: Axle) -> TireSpec {
        let own = match axle {
            Axle::Front => &self.front,
            Axle::Rear => &self.rear,
        };
        TireSpec {
            file: own.file.clone().or_else(|| self.file.clone()),
            scaling: self.scaling.overridden_by(&own.scaling),
            cornering_stiffness_scale: self.cornering_stiffness_scale,
            front: AxleTire::default(),
            rear: AxleTire::default(),
        }
    }

    /// Whether the two axles' tires differ in what the scene gives (file or factors).
    pub fn is_per_axle(&self) -> bool {
        !(self.front.is_empty() && self.rear.is_empty())
    }

    /// The scene's tire files with the field each is written at (`file`, `front.file`,
    /// `rear.file`), to resolve and to read.
    pub fn files_mut(&mut self) -> impl Iterator<Item = (&'static str, &mut String)> {
        [
            ("file", self.file.as_mut()),
            ("front.file", self.front.file.as_mut()),
            ("rear.file", self.rear.file.as_mut()),
        ]
        .into_iter()
        .filter_map(|(name, f)| f.map(|f| (name, f)))
    }

    /// Checks the scene's own numbers on the tire: the old `cornering_stiffness_scale` > 0 and
    /// every [`TireScaling`] factor in its range, the shared ones and each axle's; the first
    /// problem found, named below the tire (`scaling.lky`, `rear.scaling.lmuy`). The file's coefficients are checked as the file is read
    /// ([`MfCoefficients::from_tir_file`]), and how the tire fits the car by
    /// [`tire_fit_warnings`].
    pub fn validate(&self) -> Result<(), ParamError> {
        if let (name, &Some(x)) = field!(self.cornering_stiffness_scale) {
            range(
                name,
                x,
                x > 0.0,
                "a factor > 0 on the tire's LKY (the old form of tire.scaling.lky), or None",
            )?;
        }
        let (name, scaling) = field!(self.scaling);
        scaling.validate().map_err(|e| e.under(name))?;
        for (name, scaling) in [field!(self.front.scaling), field!(self.rear.scaling)] {
            scaling.validate().map_err(|e| e.under(name))?;
        }
        Ok(())
    }

    /// The coefficient set of the shared tire (both axles', where the scene gives no per-axle
    /// tire): the file's (or the built-in set), the old `cornering_stiffness_scale` if the scene
    /// has it, then [`TireScaling`]. An axle's own: `self.for_axle(axle).coefficients()`.
    ///
    /// The old field keeps its old meaning exactly: it multiplied the LKY of the file, or of
    /// Pacejka's table for the built-in tire (its default, 1.8, WAS the built-in calibration), so
    /// with it the built-in set starts from the table's LKY instead of [`BUILTIN_LKY`]. Old
    /// scenes and replays (which all hold it) give the same numbers bit for bit.
    pub fn coefficients(&self) -> Result<MfCoefficients, TirError> {
        let mut c = match (&self.file, self.cornering_stiffness_scale) {
            (Some(f), _) => MfCoefficients::from_tir_file(Path::new(f))?,
            (None, Some(_)) => MfCoefficients::default(),
            (None, None) => builtin_tire(),
        };
        if let Some(scale) = self.cornering_stiffness_scale {
            c.lky *= scale;
        }
        self.scaling.apply(&mut c);
        Ok(c)
    }
}

/// How far (relative) the tire's free radius may be from the car's `wheel_radius_m` without a
/// warning: 2 %. The car uses one radius for the free and the rolling radius; a radial tire
/// rolls at about R0 - d/3 for a static deflection d (the usual effective-rolling-radius
/// approximation, which MF-Tyre's BREFF / DREFF / FREFF model refines), some 5 mm (1.6 %) on
/// this car (2.3 to 3.6 kN on about 200 kN/m), so a
/// difference inside 2 % is within that approximation; the built-in tire (313 against 310 mm,
/// 1.0 %) passes.
pub const RADIUS_TOLERANCE: f64 = 0.02;

/// The band of static wheel loads, in units of the tire's nominal load Fz0' = FNOMIN * LFZO,
/// inside which the tire counts as made for the car: 0.5 to 2. The MF load dependence is a fit in
/// dfz = (Fz - Fz0') / Fz0' over the loads the tire was measured at, and files often declare a
/// wider `VERTICAL_FORCE_RANGE` than that (Chrono's PAC2002 files put FZMIN at about 0.05 and
/// FZMAX at about 2.1 to 2.25 times FNOMIN). The band is this simulator's choice: the three
/// passenger-car sets at hand (the built-in one, Chrono's sedan and van tires) carry the default
/// car at 0.57 to 0.95 Fz0', Chrono's HMMWV tire (FNOMIN 35 kN, LFZO 0.58) at 0.11 to 0.18,
/// although its FZMIN (1750 N) lies below the car's loads.
pub const NOMINAL_LOAD_BAND: (f64, f64) = (0.5, 2.0);

/// Why a tire does not fit the car it is on; `Display` gives one sentence naming both numbers.
#[derive(Debug, Clone, PartialEq)]
pub enum TireFitWarning {
    /// `UNLOADED_RADIUS` and `vehicle.wheel_radius_m` differ by more than [`RADIUS_TOLERANCE`].
    Radius {
        /// The tire's free radius, m.
        tire_m: f64,
        /// The car's wheel radius, m.
        car_m: f64,
    },
    /// Static wheel loads outside the file's `VERTICAL_FORCE_RANGE`.
    OutsideForceRange {
        /// The corners ("rl/rr") and their static load, N.
        corners: String,
        /// The static load, N.
        load_n: f64,
        /// `FZMIN`, N (absent: no lower bound).
        fzmin_n: Option<f64>,
        /// `FZMAX`, N (absent: no upper bound).
        fzmax_n: Option<f64>,
    },
    /// Static wheel loads outside [`NOMINAL_LOAD_BAND`] times the nominal load.
    FarFromNominalLoad {
        /// The corners ("rl/rr").
        corners: String,
        /// Their static load, N.
        load_n: f64,
        /// The tire's nominal load FNOMIN * LFZO, N.
        nominal_n: f64,
    },
}

fn bound(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v} N"))
}

impl fmt::Display for TireFitWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TireFitWarning::Radius { tire_m, car_m } => write!(
                f,
                "the tire's UNLOADED_RADIUS {tire_m} m differs from the car's \
                 vehicle.wheel_radius_m {car_m} m by {:.1} % (more than {} %)",
                (tire_m - car_m).abs() / car_m * 100.0,
                RADIUS_TOLERANCE * 100.0
            ),
            TireFitWarning::OutsideForceRange {
                corners,
                load_n,
                fzmin_n,
                fzmax_n,
            } => write!(
                f,
                "the static wheel load {load_n:.0} N ({corners}) is outside the tire's \
                 VERTICAL_FORCE_RANGE FZMIN {} .. FZMAX {}",
                bound(*fzmin_n),
                bound(*fzmax_n)
            ),
            TireFitWarning::FarFromNominalLoad {
                corners,
                load_n,
                nominal_n,
            } => write!(
                f,
                "the static wheel load {load_n:.0} N ({corners}) is {:.2} times the tire's \
                 nominal load FNOMIN*LFZO {nominal_n:.0} N (outside {} .. {}): the tire is made for \
                 another car",
                load_n / nominal_n,
                NOMINAL_LOAD_BAND.0,
                NOMINAL_LOAD_BAND.1
            ),
        }
    }
}

/// The ways tire `c` does not fit the car `v` (empty when it fits): a free radius more than
/// [`RADIUS_TOLERANCE`] off the car's wheel radius, static wheel loads
/// ([`corners`]`(v)[k].static_load_n`) outside the file's `VERTICAL_FORCE_RANGE`, or outside
/// [`NOMINAL_LOAD_BAND`] times its nominal load.
pub fn tire_fit_warnings(c: &MfCoefficients, v: &VehicleParams) -> Vec<TireFitWarning> {
    fit_warnings(c, v, None)
}

/// [`tire_fit_warnings`] of the tire of one axle, on that axle's corners only.
pub fn axle_tire_fit_warnings(
    c: &MfCoefficients,
    v: &VehicleParams,
    axle: Axle,
) -> Vec<TireFitWarning> {
    fit_warnings(c, v, Some(axle))
}

/// The warnings of tire `c` on the corners of `axle` (`None`: all four).
fn fit_warnings(c: &MfCoefficients, v: &VehicleParams, axle: Option<Axle>) -> Vec<TireFitWarning> {
    let mut out = Vec::new();
    let (tire_m, car_m) = (c.unloaded_radius_m, v.wheel_radius_m);
    if (tire_m - car_m).abs() > RADIUS_TOLERANCE * car_m {
        out.push(TireFitWarning::Radius { tire_m, car_m });
    }
    // Corners with the same static load are named together (the car is symmetric at rest).
    let mut loads: Vec<(f64, Vec<&str>)> = Vec::new();
    for (corner, name) in corners(v).iter().zip(CORNER_NAMES) {
        if axle.is_some_and(|a| a != Axle::of(corner.is_front)) {
            continue;
        }
        match loads.iter_mut().find(|(l, _)| *l == corner.static_load_n) {
            Some((_, names)) => names.push(name),
            None => loads.push((corner.static_load_n, vec![name])),
        }
    }
    let nominal_n = c.fnomin_n * c.lfzo;
    for (load_n, names) in &loads {
        let corners = names.join("/");
        let below = c.fzmin_n.is_some_and(|m| *load_n < m);
        let above = c.fzmax_n.is_some_and(|m| *load_n > m);
        if below || above {
            out.push(TireFitWarning::OutsideForceRange {
                corners: corners.clone(),
                load_n: *load_n,
                fzmin_n: c.fzmin_n,
                fzmax_n: c.fzmax_n,
            });
        }
        let ratio = load_n / nominal_n;
        if !(NOMINAL_LOAD_BAND.0..=NOMINAL_LOAD_BAND.1).contains(&ratio) {
            out.push(TireFitWarning::FarFromNominalLoad {
                corners,
                load_n: *load_n,
                nominal_n,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tire checks its own numbers and names them below itself (the scene puts them at
    /// `tire.`, see `scene::tests`).
    #[test]
    fn the_tire_spec_names_a_bad_factor_below_itself() {
        assert_eq!(TireSpec::default().validate(), Ok(()));
        let scaled = |scaling| TireSpec {
            scaling,
            ..TireSpec::default()
        };
        let e = scaled(TireScaling {
            lky: Some(0.0),
            ..TireScaling::default()
        })
        .validate()
        .unwrap_err();
        assert_eq!((e.field.as_str(), e.value.as_str()), ("scaling.lky", "0"));
        // 0 switches a shift off
        let off = TireScaling {
            lhy: Some(0.0),
            ..TireScaling::default()
        };
        assert_eq!(scaled(off).validate(), Ok(()));
        let old = TireSpec {
            cornering_stiffness_scale: Some(-1.0),
            ..TireSpec::default()
        };
        assert_eq!(
            old.validate().unwrap_err().field,
            "cornering_stiffness_scale"
        );
    }
}
