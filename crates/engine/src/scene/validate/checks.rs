//! The range checks the scene's own parts use (the models check theirs in their own `validate`):
//! a number in its range, a (min, max) pair, a schedule's initial value and points.

use super::super::schema::Schedule;
use super::FieldError;

pub(super) fn range(
    field: &str,
    v: f64,
    ok: bool,
    allowed: impl Into<String>,
) -> Result<(), FieldError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("{v} is out of range"),
            allowed,
        ))
    }
}

pub(super) fn min_max((field, v): (&str, &Option<(f64, f64)>)) -> Result<(), FieldError> {
    match *v {
        Some((lo, hi)) if lo.is_nan() || hi.is_nan() || lo > hi => Err(FieldError::new(
            field,
            format!("min {lo} > max {hi}"),
            "(min, max) with min <= max, or None",
        )),
        _ => Ok(()),
    }
}

pub(super) fn schedule(
    (field, s): (&str, &Schedule),
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), FieldError> {
    let allowed = format!("values in [{lo}, {hi}] {unit}");
    let (initial, &x) = field!(s.initial);
    range(
        &format!("{field}.{initial}"),
        x,
        (lo..=hi).contains(&x),
        allowed.as_str(),
    )?;
    let points = format!("{field}.{}", field!(s.points).0);
    for (k, &(t, v)) in s.points.iter().enumerate() {
        if k > 0 && t < s.points[k - 1].0 {
            return Err(FieldError::new(
                points,
                format!(
                    "point [{k}] at t = {t} s comes after t = {} s: times decrease",
                    s.points[k - 1].0
                ),
                "(t_s, value) pairs with non-decreasing times",
            ));
        }
        if !(lo..=hi).contains(&v) {
            return Err(FieldError::new(
                points,
                format!("point [{k}] has value {v}, out of range"),
                allowed,
            ));
        }
    }
    Ok(())
}
