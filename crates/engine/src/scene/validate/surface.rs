//! The pad's surface: its friction scales and regions.

use super::FieldError;
use super::checks::range;
use crate::vehicle::{Grip, MAX_FRICTION_SCALE, MIN_FRICTION_SCALE, SurfaceSpec};

/// The pad's surface: free friction scales in range, every region a non-empty rectangle.
pub(super) fn surface((field, s): (&str, &SurfaceSpec)) -> Result<(), FieldError> {
    let grip = |name: String, g: Grip| match g {
        Grip::Scale(x) => range(
            &name,
            x,
            (MIN_FRICTION_SCALE..=MAX_FRICTION_SCALE).contains(&x),
            format!(
                "Dry, Wet, Snow, Ice or Scale(s) with {MIN_FRICTION_SCALE} <= s <= \
                 {MAX_FRICTION_SCALE} (the friction relative to dry asphalt)"
            ),
        ),
        _ => Ok(()),
    };
    grip(format!("{field}.{}", field!(s.base).0), s.base)?;
    let regions = field!(s.regions).0;
    for (k, r) in s.regions.iter().enumerate() {
        let at = |f: &str| format!("{field}.{regions}[{k}].{f}");
        for (name, (lo, hi)) in [field!(r.x_m), field!(r.y_m)] {
            if lo >= hi || lo.is_nan() || hi.is_nan() {
                return Err(FieldError::new(
                    at(name),
                    format!("({lo}, {hi}) is an empty extent: min must be below max"),
                    "(min_m, max_m) with min_m < max_m (ISO world frame: x forward from the \
                     start, y left)",
                ));
            }
        }
        grip(at(field!(r.grip).0), r.grip)?;
    }
    Ok(())
}
