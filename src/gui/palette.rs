//! The window's colors, defined once and converted for both painters: egui's [`Color32`] for the
//! panels and Bevy's [`Color`] for the 3-D scene, so a state looks the same on the car and in the
//! lever diagram.

use bevy::prelude::Color;
use bevy_egui::egui::Color32;

use crate::driveline::SlipState;

/// An sRGB color, 8 bits a channel: the one definition both painters convert from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// For egui.
    pub fn egui(self) -> Color32 {
        Color32::from_rgb(self.0, self.1, self.2)
    }

    /// For Bevy.
    pub fn bevy(self) -> Color {
        Color::srgb_u8(self.0, self.1, self.2)
    }
}

/// An actuator that neither slips under load nor holds: grey.
const OPEN: Rgb = Rgb(140, 140, 140);
/// Slipping in either direction: orange.
const SLIPPING: Rgb = Rgb(255, 140, 0);
/// Stuck (holding without slip): red.
const STUCK: Rgb = Rgb(230, 30, 30);

/// The color code of an actuator state, on the car's lamps and in the lever diagram alike.
pub fn slip_state(state: SlipState) -> Rgb {
    match state {
        SlipState::Open => OPEN,
        SlipState::Forward | SlipState::Backward => SLIPPING,
        SlipState::Stuck => STUCK,
    }
}

/// A check that passed (playback matching its recording).
pub const GOOD: Rgb = Rgb(90, 200, 90);
/// A check that failed (playback differing from its recording).
pub const BAD: Rgb = Rgb(240, 90, 90);
