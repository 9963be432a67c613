//! Magic Formula 5.2 coefficient set (the subset of an MF-Tyre / PAC2002 property file that
//! [`super::magic_formula`] and [`super::slip`] use).
//!
//! Field names are the property-file keys in lower case; dimensional fields carry their unit
//! (`fnomin_n`, `unloaded_radius_m`, ...). The coefficients themselves are dimensionless, except
//! the slip-angle ones, which are per radian as in every `.tir` file.
//!
//! # Where the default numbers come from
//!
//! [`MfCoefficients::default`] is the 205/60R15 91V passenger-car tire at 2.2 bar of
//! H. B. Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed. (Butterworth-Heinemann, 2006),
//! Appendix 3, Table A3.1 (ISO sign convention: `PDY1` and `PKY1` negative). It is the
//! published set closest to the tire we need (unloaded radius 313 mm, section width 205 mm,
//! against the 310 mm / 210 mm we want). I could not read the book itself; the numbers were
//! taken from two independent public transcriptions of that table, which agree on every value:
//!
//! * `tests/fixtures/tyres/pacejka2006_205_60R15.tir` in the GitHub repository
//!   `fgfdf145/MiniEngine` (commit `1e7c320621f2cafd1b6f6c00a36205dc79e136e3`), a `.tir` file
//!   whose header cites "Pacejka, Tyre and Vehicle Dynamics, 2nd ed. (2006), Appendix 3,
//!   Table A3.1" and states that coefficients the table does not list are zero;
//! * `data/tires/pacejka_2006_205_60r15/car.tyr.yaml` in `KMoula30/outlap`
//!   (commit `331f0b5f47af72f97c60bd1067a9ea7b0a75a713`), same citation.
//!
//! Hence `PDX3`, `PEX4`, `PVX1`, `PVX2`, `PHY3`, `REX1`, `REX2`, `REY1`, `REY2` and `RHY2` are 0:
//! the table has no such entries (or lists them as 0). `WIDTH` = 0.205 m is the nominal section
//! width of the size designation, and `LONGVL` = 16.67 m/s is the table's reference speed `V0`.
//!
//! Table A3.1 has no MF 5.2 relaxation-length coefficients (the book's transient model uses
//! carcass stiffnesses instead), so `PTX1..PTX3`, `PTY1`, `PTY2` come from a different published
//! passenger-car file: `data/vehicle/sedan/tire/Sedan_Pac02Tire.tir` in `projectchrono/chrono`
//! (commit `420fac5336b827090c9704d3e491d8e6780ad470`, a PAC2002 245/40R18 file; the same
//! values are in MSC Adams' PAC2002 235/60R16 example). They are normalised by `R0` and `FNOMIN`,
//! which is why they can be carried over; at `FNOMIN` they give sigma_kappa = 0.74 m and
//! sigma_alpha = 0.54 m for this tire. The table gives no `VERTICAL_STIFFNESS` either, so it is
//! `None`.
//!
//! The book's 2006 formulation differs from MF 5.2 only in camber terms (it has `PKY4..PKY7`
//! instead of `PHY3`, with `PKY4` = 2 reproducing the MF 5.2 cornering stiffness). At zero camber
//! the two agree for every coefficient stored here; with camber the default set is only
//! approximate.

use serde::{Deserialize, Serialize};

/// Coefficients of a Magic Formula 5.2 tire, named after the `.tir` keys.
///
/// Missing scaling factors mean 1; see [`MfCoefficients::from_tir_str`] for which keys a file
/// must contain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MfCoefficients {
    // [MODEL]
    /// `LONGVL`: reference speed of the measurements, m/s (informational; no speed term uses it).
    pub longvl_mps: Option<f64>,

    // [DIMENSION]
    /// `UNLOADED_RADIUS`: free tire radius R0, m.
    pub unloaded_radius_m: f64,
    /// `WIDTH`: nominal section width, m (informational).
    pub width_m: Option<f64>,

    // [VERTICAL]
    /// `FNOMIN`: nominal wheel load Fz0, N.
    pub fnomin_n: f64,
    /// `VERTICAL_STIFFNESS`: radial stiffness, N/m, when the file has one.
    pub vertical_stiffness_npm: Option<f64>,

    // [VERTICAL_FORCE_RANGE]
    /// `FZMIN`: smallest wheel load the fit is declared valid for, N, when the file has one.
    pub fzmin_n: Option<f64>,
    /// `FZMAX`: largest wheel load the fit is declared valid for, N, when the file has one.
    pub fzmax_n: Option<f64>,

    // [MODEL]
    /// `TYRESIDE`: the side of the car the property file describes. The coefficients are always
    /// those of a LEFT tire: a RIGHT file is mirrored when it is read (see [`TireSide`]).
    /// Serialized as `tire_side`; the field's old name `tyre_side` is still read.
    #[serde(alias = "tyre_side")]
    pub tire_side: TireSide,

    // [SCALING_COEFFICIENTS]
    /// `LFZO`: scale of the nominal load.
    pub lfzo: f64,
    /// `LCX`: scale of the Fx shape factor.
    pub lcx: f64,
    /// `LMUX`: scale of the Fx peak friction coefficient.
    pub lmux: f64,
    /// `LEX`: scale of the Fx curvature factor.
    pub lex: f64,
    /// `LKX`: scale of the longitudinal slip stiffness.
    pub lkx: f64,
    /// `LHX`: scale of the Fx horizontal shift.
    pub lhx: f64,
    /// `LVX`: scale of the Fx vertical shift.
    pub lvx: f64,
    /// `LCY`: scale of the Fy shape factor.
    pub lcy: f64,
    /// `LMUY`: scale of the Fy peak friction coefficient.
    pub lmuy: f64,
    /// `LEY`: scale of the Fy curvature factor.
    pub ley: f64,
    /// `LKY`: scale of the cornering stiffness.
    pub lky: f64,
    /// `LHY`: scale of the Fy horizontal shift.
    pub lhy: f64,
    /// `LVY`: scale of the Fy vertical shift.
    pub lvy: f64,
    /// `LXAL`: scale of the slip-angle influence on Fx.
    pub lxal: f64,
    /// `LYKA`: scale of the slip-ratio influence on Fy.
    pub lyka: f64,
    /// `LVYKA`: scale of the slip-ratio induced side force.
    pub lvyka: f64,
    /// `LSGKP`: scale of the longitudinal relaxation length sigma_kappa (MF 5.2 transient).
    pub lsgkp: f64,
    /// `LSGAL`: scale of the lateral relaxation length sigma_alpha (MF 5.2 transient).
    pub lsgal: f64,
    /// `VXLOW`: speed below which MF-Tyre treats the tire as slow, m/s (here: where the
    /// low-speed damping, wind-up cap and shift fade of the slip model, `tire::slip`, act);
    /// `None` means the default `slip::DEFAULT_VXLOW_MPS` (1 m/s).
    pub vxlow_mps: Option<f64>,

    // [LONGITUDINAL_COEFFICIENTS]
    /// Shape factor Cfx.
    pub pcx1: f64,
    /// Longitudinal friction mu_x at Fz0.
    pub pdx1: f64,
    /// Variation of mu_x with load.
    pub pdx2: f64,
    /// Variation of mu_x with camber squared.
    pub pdx3: f64,
    /// Curvature Efx at Fz0.
    pub pex1: f64,
    /// Variation of Efx with load.
    pub pex2: f64,
    /// Variation of Efx with load squared.
    pub pex3: f64,
    /// Factor in Efx while driving.
    pub pex4: f64,
    /// Slip stiffness Kfx/Fz at Fz0.
    pub pkx1: f64,
    /// Variation of Kfx/Fz with load.
    pub pkx2: f64,
    /// Exponent in Kfx/Fz with load.
    pub pkx3: f64,
    /// Horizontal shift Shx at Fz0.
    pub phx1: f64,
    /// Variation of Shx with load.
    pub phx2: f64,
    /// Vertical shift Svx/Fz at Fz0.
    pub pvx1: f64,
    /// Variation of Svx/Fz with load.
    pub pvx2: f64,
    /// Slope factor of the combined-slip Fx reduction.
    pub rbx1: f64,
    /// Variation of that slope with kappa.
    pub rbx2: f64,
    /// Shape factor of the combined-slip Fx reduction.
    pub rcx1: f64,
    /// Curvature factor of the combined Fx.
    pub rex1: f64,
    /// Variation of that curvature with load.
    pub rex2: f64,
    /// Shift factor of the combined-slip Fx reduction.
    pub rhx1: f64,
    /// Relaxation length sigma_kappa/R0 at Fz0 (MF 5.2 transient).
    pub ptx1: f64,
    /// Variation of sigma_kappa with load.
    pub ptx2: f64,
    /// Exponent of sigma_kappa with load.
    pub ptx3: f64,

    // [LATERAL_COEFFICIENTS]
    /// Shape factor Cfy.
    pub pcy1: f64,
    /// Lateral friction mu_y at Fz0 (negative in ISO-signed sets such as the default).
    pub pdy1: f64,
    /// Variation of mu_y with load.
    pub pdy2: f64,
    /// Variation of mu_y with camber squared.
    pub pdy3: f64,
    /// Curvature Efy at Fz0.
    pub pey1: f64,
    /// Variation of Efy with load.
    pub pey2: f64,
    /// Zero-order camber dependency of Efy (multiplies sgn(alpha)).
    pub pey3: f64,
    /// Variation of Efy with camber.
    pub pey4: f64,
    /// Maximum of the cornering stiffness Kfy/Fz0 (negative in ISO-signed sets).
    pub pky1: f64,
    /// Load, in units of Fz0, at which Kfy is largest.
    pub pky2: f64,
    /// Variation of Kfy/Fz0 with camber.
    pub pky3: f64,
    /// Horizontal shift Shy at Fz0.
    pub phy1: f64,
    /// Variation of Shy with load.
    pub phy2: f64,
    /// Variation of Shy with camber.
    pub phy3: f64,
    /// Vertical shift Svy/Fz at Fz0.
    pub pvy1: f64,
    /// Variation of Svy/Fz with load.
    pub pvy2: f64,
    /// Variation of Svy/Fz with camber.
    pub pvy3: f64,
    /// Variation of Svy/Fz with camber and load.
    pub pvy4: f64,
    /// Slope factor of the combined-slip Fy reduction.
    pub rby1: f64,
    /// Variation of that slope with alpha.
    pub rby2: f64,
    /// Shift term for alpha in that slope.
    pub rby3: f64,
    /// Shape factor of the combined-slip Fy reduction.
    pub rcy1: f64,
    /// Curvature factor of the combined Fy.
    pub rey1: f64,
    /// Variation of that curvature with load.
    pub rey2: f64,
    /// Shift factor of the combined-slip Fy reduction.
    pub rhy1: f64,
    /// Variation of that shift with load.
    pub rhy2: f64,
    /// kappa-induced side force Svyk/(mu_y Fz) at Fz0.
    pub rvy1: f64,
    /// Variation of Svyk/(mu_y Fz) with load.
    pub rvy2: f64,
    /// Variation of Svyk/(mu_y Fz) with camber.
    pub rvy3: f64,
    /// Variation of Svyk/(mu_y Fz) with alpha.
    pub rvy4: f64,
    /// Variation of Svyk/(mu_y Fz) with kappa.
    pub rvy5: f64,
    /// Variation of Svyk/(mu_y Fz) with atan(kappa).
    pub rvy6: f64,
    /// Peak of the relaxation length sigma_alpha/R0 (MF 5.2 transient).
    pub pty1: f64,
    /// Load, in units of Fz0, at which sigma_alpha is largest.
    pub pty2: f64,
}

/// Which side of the car a property file's tire was measured on (`TYRESIDE` in `[MODEL]`).
///
/// The vehicle evaluates every tire as a LEFT one and mirrors the right-hand corners (it feeds
/// them mirrored slip and maps the forces back), so a set of coefficients here always describes
/// a left tire. A file that describes a RIGHT tire is turned into its mirror image when it is
/// read ([`MfCoefficients::mirror_side`]); `tire_side` keeps what the file said, so the writer
/// can give the file back as it came.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TireSide {
    /// `TYRESIDE = 'LEFT'`, also `'UNKNOWN'` and no `TYRESIDE` at all (MF-Tool writes
    /// `'UNKNOWN'`; Chrono's `ChPac02Tire` reads it as left, and so does this reader).
    #[default]
    Left,
    /// `TYRESIDE = 'RIGHT'`: mirrored into the left-tire frame when read.
    Right,
}

impl Default for MfCoefficients {
    /// Pacejka (2006) Table A3.1, 205/60R15 91V at 2.2 bar, with PAC2002 relaxation
    /// coefficients; see the module documentation for the exact sources.
    fn default() -> Self {
        Self {
            longvl_mps: Some(16.67),
            unloaded_radius_m: 0.313,
            width_m: Some(0.205),
            fnomin_n: 4000.0,
            vertical_stiffness_npm: None,
            fzmin_n: None,
            fzmax_n: None,
            tire_side: TireSide::Left,

            lfzo: 1.0,
            lcx: 1.0,
            lmux: 1.0,
            lex: 1.0,
            lkx: 1.0,
            lhx: 1.0,
            lvx: 1.0,
            lcy: 1.0,
            lmuy: 1.0,
            ley: 1.0,
            lky: 1.0,
            lhy: 1.0,
            lvy: 1.0,
            lxal: 1.0,
            lyka: 1.0,
            lvyka: 1.0,
            lsgkp: 1.0,
            lsgal: 1.0,
            // Table A3.1 has no VXLOW; see `slip::DEFAULT_VXLOW_MPS`.
            vxlow_mps: None,

            pcx1: 1.685,
            pdx1: 1.210,
            pdx2: -0.037,
            pdx3: 0.0,
            pex1: 0.344,
            pex2: 0.095,
            pex3: -0.020,
            pex4: 0.0,
            pkx1: 21.51,
            pkx2: -0.163,
            pkx3: 0.245,
            phx1: -0.002,
            phx2: 0.002,
            pvx1: 0.0,
            pvx2: 0.0,
            rbx1: 12.35,
            rbx2: -10.77,
            rcx1: 1.092,
            rex1: 0.0,
            rex2: 0.0,
            rhx1: 0.007,
            ptx1: 2.3657,
            ptx2: 1.4112,
            ptx3: 0.56626,

            pcy1: 1.193,
            pdy1: -0.990,
            pdy2: 0.145,
            pdy3: -11.23,
            pey1: -1.003,
            pey2: -0.537,
            pey3: -0.083,
            pey4: -4.787,
            pky1: -14.95,
            pky2: 2.130,
            pky3: -0.028,
            phy1: 0.003,
            phy2: -0.001,
            phy3: 0.0,
            pvy1: 0.045,
            pvy2: -0.024,
            pvy3: -0.532,
            pvy4: 0.039,
            rby1: 6.461,
            rby2: 4.196,
            rby3: -0.015,
            rcy1: 1.081,
            rey1: 0.0,
            rey2: 0.0,
            rhy1: 0.009,
            rhy2: 0.0,
            rvy1: 0.053,
            rvy2: -0.073,
            rvy3: 0.517,
            rvy4: 35.44,
            rvy5: 1.9,
            rvy6: -10.71,
            pty1: 2.1439,
            pty2: 1.9829,
        }
    }
}

impl MfCoefficients {
    /// Turns the coefficients of a tire into those of its mirror image (a right tire into the
    /// left one, and back; applying it twice restores every value exactly).
    ///
    /// Mirroring about the wheel's x-z plane flips y: slip angle alpha, camber gamma and Fy change
    /// sign, kappa and Fx do not. A left tire therefore has `Fy_L(kappa, alpha, gamma) =
    /// -Fy_R(kappa, -alpha, -gamma)` and `Fx_L(kappa, alpha, gamma) = Fx_R(kappa, -alpha, -gamma)`.
    /// Written out in the MF 5.2 equations of [`crate::combined_forces`], that holds when
    /// exactly the terms that are odd in alpha or gamma at zero slip change sign:
    ///
    /// * `PHY1`, `PHY2`: the horizontal shift SHy (4.E27), ply steer and conicity;
    /// * `PVY1`, `PVY2`: the vertical shift SVy (4.E28);
    /// * `PEY3`: the sgn(alpha) term of the curvature Ey (4.E24);
    /// * `RHX1`: the alpha shift SHxa of the combined Fx reduction (4.E57);
    /// * `RBY3`: the alpha shift in the slope Byk of the combined Fy reduction (4.E62);
    /// * `RVY1`, `RVY2`: the kappa-induced side force SVyk at zero camber (4.E67).
    ///
    /// The camber terms (`PHY3`, `PVY3`, `PVY4`, `PEY4`, `RVY3`) are odd in gamma and multiply an
    /// odd quantity, so they keep their sign; every other coefficient is even in alpha and gamma.
    /// The list is the force part of the one Chrono applies when it mounts a tire on the other
    /// side (`ChPac02Tire::Initialize`, projectchrono/chrono commit 7689fbc02d, which also flips
    /// aligning-moment terms this model does not have); the test
    /// `right_file_is_the_mirror_image_of_the_left_one` checks the identity on the equations.
    pub fn mirror_side(&mut self) {
        for x in [
            &mut self.phy1,
            &mut self.phy2,
            &mut self.pvy1,
            &mut self.pvy2,
            &mut self.pey3,
            &mut self.rhx1,
            &mut self.rby3,
            &mut self.rvy1,
            &mut self.rvy2,
        ] {
            *x = -*x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped property file is the single source of truth for the default set, so the
    /// two must never drift apart.
    #[test]
    fn shipped_tir_file_is_exactly_the_default_set() {
        let text = include_str!("../../../assets/tires/pac2002_205_60R15.tir");
        let parsed = MfCoefficients::from_tir_str(text, "assets/tires/pac2002_205_60R15.tir")
            .expect("shipped .tir must parse");
        assert_eq!(parsed, MfCoefficients::default());
    }

    #[test]
    fn default_relaxation_lengths_at_nominal_load() {
        let c = MfCoefficients::default();
        let (sigma_kappa_m, sigma_alpha_m) = super::super::slip::relaxation_lengths_m(&c, 4000.0);
        // At Fz = Fz0: sigma_kappa = PTX1*R0, sigma_alpha = PTY1*sin(2*atan(1/PTY2))*R0.
        assert!((sigma_kappa_m - 2.3657 * 0.313).abs() < 1e-12);
        let expected_alpha = 2.1439 * (2.0 * (1.0f64 / 1.9829).atan()).sin() * 0.313;
        assert!((sigma_alpha_m - expected_alpha).abs() < 1e-12);
        assert!((sigma_kappa_m - 0.7405).abs() < 1e-4);
        assert!((sigma_alpha_m - 0.5396).abs() < 1e-4);
    }

    #[test]
    fn the_side_is_written_as_tire_side_and_its_old_name_still_read() {
        let right = MfCoefficients {
            tire_side: TireSide::Right,
            ..MfCoefficients::default()
        };
        let json = serde_json::to_value(&right).unwrap();
        assert_eq!(json["tire_side"], "Right");
        assert!(json.get("tyre_side").is_none());
        let mut old = json.clone();
        let side = old.as_object_mut().unwrap().remove("tire_side").unwrap();
        old["tyre_side"] = side;
        let back: MfCoefficients = serde_json::from_value(old).unwrap();
        assert_eq!(back, right);
    }
}
