//! Road surfaces on the test pad: a tire-road friction scale per region, looked up under each
//! wheel's contact point every tick.
//!
//! # The model
//!
//! A surface is one number per place, the friction scale `s` relative to the dry asphalt the
//! tire's property file was measured on. It is applied at each contact as the MF-Tyre friction
//! scaling factors LMUX and LMUY (MF-Tyre / MF-Swift 6.x user manual, "scaling factors";
//! Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed., sec. 4.3.2, where lambda_mux and lambda_muy
//! are the factors a user sets "to represent a change in road surface"): the tire's own LMUX and
//! LMUY are multiplied by `s` for that contact and that tick (see
//! [`crate::tire::ContactInput::friction_scale`]). In the MF 5.2 formulas of `src/tire` that
//! means:
//!
//! * the peak factors scale: `Dx = mu_x Fz` with `mu_x = (PDX1 + PDX2 dfz)(1 - PDX3 gamma^2)
//!   LMUX` (4.E13), `Dy` likewise with LMUY (4.E23), so the peak Fx and Fy scale with `s`;
//! * the vertical shifts SVx (4.E18) and SVy (4.E28) carry LMUX / LMUY and scale with `s` too;
//! * the slip stiffnesses `Kx` (4.E15) and `Ky` (4.E25) hold no friction factor and are
//!   unchanged: `B = K / (C D)` grows as `D` shrinks, so at small slip the force is the same on
//!   ice as on dry asphalt and only the friction-limited part of the curve (the peak, at a slip
//!   about `s` times the dry one, and the sliding tail) is lower. That is the formula's
//!   behaviour, followed here as written (the book's optional degressive `lambda'_mu` of (4.E8),
//!   which also lowers the shifts less than proportionally, is not implemented in `src/tire`);
//! * the combined-slip weightings Gxa, Gyk (4.E51, 4.E59) do not contain LMUX / LMUY and the
//!   transient slip state (relaxation lengths from the stiffnesses) is unchanged.
//!
//! # Presets
//!
//! The named surfaces' scales are J. Y. Wong, *Theory of Ground Vehicles*, 4th ed. (2008),
//! Table 1.3 ("average values of coefficient of road adhesion", peak values), divided by Wong's
//! dry asphalt / concrete peak of 0.8-0.9 (taken as 0.85) and rounded to 0.05:
//!
//! | name | scale | Wong's peak mu | ratio range (0.8-0.9 dry) |
//! |---|---|---|---|
//! | `Dry` | 1.0 | asphalt and concrete, dry: 0.8-0.9 | 1 (the reference) |
//! | `Wet` | 0.7 | asphalt, wet: 0.5-0.7 | 0.56-0.88 |
//! | `Snow` | 0.25 | snow, hard-packed: 0.2 | 0.22-0.25 |
//! | `Ice` | 0.1 | ice: 0.1 | 0.11-0.13 |
//!
//! A free value (`Scale(s)`) is allowed in [`MIN_FRICTION_SCALE`]..=[`MAX_FRICTION_SCALE`].
//!
//! # Regions
//!
//! Axis-aligned rectangles in the pad's ISO world frame (x forward from the start, y to the
//! left, the frame of the telemetry's `x_m`, `y_m`; the car starts at the origin facing +x).
//! Later regions override earlier ones; outside all of them the `base` surface holds. A point on
//! a rectangle's edge belongs to it.
//!
//! Split-mu is geometric, as on a proving ground: a strip of one surface beside a strip of the
//! other, the car started straddling the line y = 0 (ISO 14512, straight-ahead braking on a
//! split-friction surface, places the vehicle so that each side's wheels are on one surface). A
//! car that yaws or drifts across the line puts a wheel on the other surface, which is what the
//! test measures; a per-side assignment (left wheels always on low mu wherever the car goes)
//! would not be a road.

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use super::validate::range;
use crate::driveline::ParamError;

/// The lowest free friction scale a scene may set: half of Wong's ice (0.1 of dry peak, 0.07
/// sliding), about wet glare ice; below it the tire model's friction-limited slips grow
/// unphysically large.
pub const MIN_FRICTION_SCALE: f64 = 0.05;
/// The highest free friction scale: 1.5 times dry asphalt, above the ~1.2 of a high-grip test
/// surface or a warm track (still within a road tire's fitted range of the shape factors).
pub const MAX_FRICTION_SCALE: f64 = 1.5;

/// What a region of the pad is: a named preset or a free friction scale (relative to dry
/// asphalt, see the module documentation for the values and their source).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub enum Grip {
    /// Dry asphalt: 1.0 (the tire file's own friction).
    #[default]
    Dry,
    /// Wet asphalt: 0.7.
    Wet,
    /// Hard-packed snow: 0.25.
    Snow,
    /// Ice: 0.1.
    Ice,
    /// A free friction scale on LMUX and LMUY, in [`MIN_FRICTION_SCALE`]..=[`MAX_FRICTION_SCALE`].
    Scale(f64),
}

impl Grip {
    /// The friction scale (the factor on LMUX and LMUY).
    pub fn scale(self) -> f64 {
        match self {
            Grip::Dry => 1.0,
            Grip::Wet => 0.7,
            Grip::Snow => 0.25,
            Grip::Ice => 0.1,
            Grip::Scale(s) => s,
        }
    }

    /// A preset, or a free scale in [`MIN_FRICTION_SCALE`]..=[`MAX_FRICTION_SCALE`]; the error
    /// names `field`.
    fn validate(self, field: &str) -> Result<(), ParamError> {
        match self {
            Grip::Scale(x) => range(
                field,
                x,
                (MIN_FRICTION_SCALE..=MAX_FRICTION_SCALE).contains(&x),
                &format!(
                    "Dry, Wet, Snow, Ice or Scale(s) with {MIN_FRICTION_SCALE} <= s <= \
                     {MAX_FRICTION_SCALE} (the friction relative to dry asphalt)"
                ),
            ),
            _ => Ok(()),
        }
    }
}

/// One rectangle of the pad with its own surface (ISO world frame, m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceRegion {
    /// Its extent forward of the start, (min, max) m, min < max.
    pub x_m: (f64, f64),
    /// Its extent left of the start, (min, max) m, min < max.
    pub y_m: (f64, f64),
    /// Its surface.
    pub grip: Grip,
}

impl SurfaceRegion {
    /// Whether the ISO world point (x, y) lies in it (edges included).
    pub fn contains(&self, x_m: f64, y_m: f64) -> bool {
        (self.x_m.0..=self.x_m.1).contains(&x_m) && (self.y_m.0..=self.y_m.1).contains(&y_m)
    }
}

/// The road surface of the whole pad: a base surface and regions over it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceSpec {
    /// The surface wherever no region lies (default dry: exactly the tire file's friction).
    pub base: Grip,
    /// Rectangles, each over the ones before it.
    pub regions: Vec<SurfaceRegion>,
}

/// A bound that covers any run on the pad (m): 10 km, more than the paper's longest circle
/// travels in the longest scene (3600 s is allowed, but nothing leaves a 10 km square in a way a
/// surface test would care about).
pub const FAR_M: f64 = 10_000.0;

impl SurfaceSpec {
    /// The names [`Self::named`] knows, in the order `tvdsim maneuvers --surface` lists them.
    pub fn names() -> &'static [&'static str] {
        &["dry", "wet", "snow", "ice", "split_mu"]
    }

    /// A named surface: `dry`, `wet`, `snow`, `ice` (uniform) or `split_mu` (dry asphalt, with
    /// ice on the left half, y > 0, from 50 m behind the start on).
    pub fn named(name: &str) -> Option<SurfaceSpec> {
        let uniform = |grip| SurfaceSpec {
            base: grip,
            regions: Vec::new(),
        };
        Some(match name {
            "dry" => uniform(Grip::Dry),
            "wet" => uniform(Grip::Wet),
            "snow" => uniform(Grip::Snow),
            "ice" => uniform(Grip::Ice),
            "split_mu" => SurfaceSpec {
                base: Grip::Dry,
                regions: vec![SurfaceRegion {
                    x_m: (-50.0, FAR_M),
                    y_m: (0.0, FAR_M),
                    grip: Grip::Ice,
                }],
            },
            _ => return None,
        })
    }

    /// Whether it is the default (uniform dry asphalt): a scene leaves such a surface out when
    /// written, so scenes and replays without one are written as before.
    pub fn is_default(&self) -> bool {
        *self == SurfaceSpec::default()
    }

    /// The surface at the ISO world point (x, y): the last region containing it, else the base.
    pub fn grip_at(&self, x_m: f64, y_m: f64) -> Grip {
        self.regions
            .iter()
            .rev()
            .find(|r| r.contains(x_m, y_m))
            .map_or(self.base, |r| r.grip)
    }

    /// The friction scale at the ISO world point (x, y).
    pub fn friction_scale_at(&self, x_m: f64, y_m: f64) -> f64 {
        self.grip_at(x_m, y_m).scale()
    }

    /// Checks the surface: every free friction scale in
    /// [`MIN_FRICTION_SCALE`]..=[`MAX_FRICTION_SCALE`], every region a non-empty rectangle; the
    /// first problem found, its field named below the surface (`base`, `regions[1].y_m`).
    pub fn validate(&self) -> Result<(), ParamError> {
        let (base, &grip) = field!(self.base);
        grip.validate(base)?;
        let regions = field!(self.regions).0;
        for (k, r) in self.regions.iter().enumerate() {
            let at = |f: &str| format!("{regions}[{k}].{f}");
            for (name, &(lo, hi)) in [field!(r.x_m), field!(r.y_m)] {
                if lo >= hi || lo.is_nan() || hi.is_nan() {
                    return Err(ParamError::new(
                        &at(name),
                        format!("({lo}, {hi})"),
                        "(min_m, max_m) with min_m < max_m (ISO world frame: x forward from the \
                         start, y left)",
                    )
                    .with_problem("is an empty extent: min must be below max"));
                }
            }
            let (name, &grip) = field!(r.grip);
            grip.validate(&at(name))?;
        }
        Ok(())
    }
}

/// The current run's surface, set from the scene on every (re)start; the vehicle systems read it
/// (absent = uniform dry asphalt).
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct PadSurface(pub SurfaceSpec);

/// A car's own surface, on its entity, for an app with many cars (a batch of scenes, each with
/// its scene's surface): the vehicle systems read it in place of the app's [`PadSurface`].
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct CarSurface(pub SurfaceSpec);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn later_regions_override_earlier_ones_and_the_base_holds_elsewhere() {
        let s = SurfaceSpec {
            base: Grip::Wet,
            regions: vec![
                SurfaceRegion {
                    x_m: (0.0, 100.0),
                    y_m: (-10.0, 10.0),
                    grip: Grip::Snow,
                },
                SurfaceRegion {
                    x_m: (40.0, 60.0),
                    y_m: (-10.0, 0.0),
                    grip: Grip::Scale(0.4),
                },
            ],
        };
        assert_eq!(s.friction_scale_at(-1.0, 0.0), 0.7);
        assert_eq!(s.friction_scale_at(20.0, 5.0), 0.25);
        assert_eq!(s.friction_scale_at(50.0, -5.0), 0.4);
        // the second region's left edge is its own; just left of it the first region holds
        assert_eq!(s.friction_scale_at(50.0, 0.0), 0.4);
        assert_eq!(s.friction_scale_at(50.0, 0.001), 0.25);
        assert_eq!(s.friction_scale_at(100.001, 0.0), 0.7);
    }

    #[test]
    fn every_name_is_known_and_split_mu_puts_ice_on_the_left() {
        for name in SurfaceSpec::names() {
            assert!(SurfaceSpec::named(name).is_some(), "{name}");
        }
        assert_eq!(SurfaceSpec::named("gravel"), None);
        assert!(SurfaceSpec::named("dry").unwrap().is_default());
        let split = SurfaceSpec::named("split_mu").unwrap();
        // a car at the start, track 1.5 m: left wheels on ice, right ones on dry asphalt
        assert_eq!(split.friction_scale_at(0.0, 0.75), 0.1);
        assert_eq!(split.friction_scale_at(0.0, -0.75), 1.0);
        assert_eq!(split.friction_scale_at(500.0, 0.75), 0.1);
    }
}
