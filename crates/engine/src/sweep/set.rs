//! One scene's parameters set by their sweep paths (the Python package's `Scene.with_params`):
//! the paths a plan's `path:` takes, resolved, set and checked the way a plan's point is, with
//! the same messages, so a path that works in a plan works here and a mistake reads the same.

use serde_json::Value;

use super::paths;
use super::point::ParameterValue;
use crate::scene::Scene;

/// Why a parameter could not be set: the parameter's path as given, what is wrong and what is
/// allowed (the names at the level where the path failed, with a "did you mean"; a field's
/// range; empty when nothing specific can be said).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("parameter {path}: {message}{}", crate::scene::allowed_suffix(.allowed))]
pub struct ParameterError {
    /// The parameter's path, as given.
    pub path: String,
    /// What is wrong.
    pub message: String,
    /// What is allowed (may be empty).
    pub allowed: String,
}

/// `scene` with each `(path, value)` set, as a plan's point sets its values into its base: the
/// driveline's kind first (it resets the driveline's other fields), each value checked against
/// its field's type as it is set, then the whole scene validated like a scene file, and a tire
/// file it now names read. A relative tire file is taken as it is (relative to the working
/// folder).
pub fn set_parameters(
    scene: &Scene,
    parameters: &[(String, ParameterValue)],
) -> Result<Scene, ParameterError> {
    let mut tree = paths::tree(scene);
    let mut resolved = Vec::with_capacity(parameters.len());
    for (path, value) in parameters {
        let err = |message: String, allowed: String| ParameterError {
            path: path.clone(),
            message,
            allowed,
        };
        let r = paths::resolve(&tree, path).map_err(|e| err(e.message, e.allowed))?;
        if let Some((other, _, _)) = resolved.iter().find(|(_, q, _)| *q == r) {
            return Err(err(
                format!("the field is set twice (also as `{other}`)"),
                "each field once".to_string(),
            ));
        }
        resolved.push((path.clone(), r, value.clone()));
    }
    // The driveline's kind first: it resets the driveline's other fields.
    resolved.sort_by_key(|(_, r, _)| !r.is_driveline_kind());
    for (path, r, value) in &resolved {
        let err = |message: String| ParameterError {
            path: path.clone(),
            message,
            allowed: String::new(),
        };
        let json = match value {
            ParameterValue::Number(x) => Value::Number(
                serde_json::Number::from_f64(*x)
                    .ok_or_else(|| err(format!("the value {x} is not finite")))?,
            ),
            ParameterValue::Text(s) => Value::String(s.clone()),
        };
        paths::set(&mut tree, r, json).map_err(err)?;
        // Each value against its field's type as it goes in, so the error names this parameter.
        paths::to_scene(&tree).map_err(|e| {
            err(format!(
                "the value {} does not fit the field: {e}",
                super::plan::show(value)
            ))
        })?;
    }
    let out = paths::to_valid_scene(&tree).map_err(|problem| {
        let (field, message, allowed) = problem.into_parts();
        // The parameter the field is about: the same field, or one containing it or within it.
        let path = resolved
            .iter()
            .find(|(_, r, _)| r.dotted() == field)
            .or_else(|| {
                resolved.iter().find(|(_, r, _)| {
                    let d = r.dotted();
                    !field.is_empty() && (field.starts_with(&d) || d.starts_with(&field))
                })
            })
            .or(resolved.first())
            .map_or_else(|| field.clone(), |(p, _, _)| p.clone());
        let about = if field.is_empty() {
            String::new()
        } else {
            format!(", field {field}")
        };
        ParameterError {
            path,
            message: format!("the scene is not valid with these values{about}: {message}"),
            allowed,
        }
    })?;
    if out.tire.file.is_some()
        && out.tire.file != scene.tire.file
        && let Err(e) = out.tire.coefficients()
    {
        let path = resolved
            .iter()
            .find(|(_, r, _)| r.0 == ["tire", "file"])
            .map_or_else(|| "tire.file".to_string(), |(p, _, _)| p.clone());
        return Err(ParameterError {
            path,
            message: e.to_string(),
            allowed: "a readable MF-Tyre 5.x property file (.tir)".to_string(),
        });
    }
    Ok(out)
}

/// The value at a parameter path of `scene` (the paths of [`set_parameters`]), as the scene's
/// JSON form holds it: a number, a text, a flag, or null for an unset optional field.
pub fn parameter_at(scene: &Scene, path: &str) -> Result<Value, ParameterError> {
    let tree = paths::tree(scene);
    let r = paths::resolve(&tree, path).map_err(|e| ParameterError {
        path: path.to_string(),
        message: e.message,
        allowed: e.allowed,
    })?;
    Ok(paths::get(&tree, &r).cloned().unwrap_or(Value::Null))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driveline::DrivelineSpec;

    fn num(path: &str, x: f64) -> (String, ParameterValue) {
        (path.to_string(), ParameterValue::Number(x))
    }

    #[test]
    fn the_short_forms_set_the_fields_a_plan_sets() {
        let s = set_parameters(
            &Scene::default(),
            &[
                num("driveline.i_sl", 1.4),
                num("vehicle.cg_to_front_axle_m", 1.2),
            ],
        )
        .unwrap();
        let DrivelineSpec::RavTvd(r) = &s.driveline else {
            panic!("the default is a Rav-TVD")
        };
        assert_eq!(r.ratios.i_sl, 1.4);
        assert_eq!(s.vehicle.cg_to_front_axle_m, 1.2);
        assert_eq!(
            parameter_at(&s, "driveline.i_sl").unwrap(),
            serde_json::json!(1.4)
        );
    }

    #[test]
    fn a_typo_is_refused_with_the_plans_guess() {
        let e = set_parameters(&Scene::default(), &[num("vehicle.mas_kg", 1200.0)]).unwrap_err();
        assert_eq!(e.path, "vehicle.mas_kg");
        assert!(e.message.contains("`vehicle` has no field `mas_kg`"), "{e}");
        assert!(e.allowed.contains("did you mean `mass_kg`?"), "{e}");
    }

    #[test]
    fn a_value_out_of_range_names_its_parameter_and_what_is_allowed() {
        let e = set_parameters(&Scene::default(), &[num("driveline.i_ss", 1.0)]).unwrap_err();
        assert_eq!(e.path, "driveline.i_ss");
        assert!(e.message.contains("not valid"), "{e}");
        assert!(!e.allowed.is_empty(), "{e}");
        let e = set_parameters(
            &Scene::default(),
            &[(
                "vehicle.mass_kg".into(),
                ParameterValue::Text("heavy".into()),
            )],
        )
        .unwrap_err();
        assert!(e.message.contains("does not fit the field"), "{e}");
        let e = set_parameters(&Scene::default(), &[num("vehicle.mass_kg", f64::NAN)]).unwrap_err();
        assert!(e.message.contains("not finite"), "{e}");
    }

    #[test]
    fn a_tire_file_that_does_not_read_is_refused_at_its_parameter() {
        let e = set_parameters(
            &Scene::default(),
            &[(
                "tire.file".into(),
                ParameterValue::Text("no/such.tir".into()),
            )],
        )
        .unwrap_err();
        assert_eq!(e.path, "tire.file");
        assert!(e.message.contains("no/such.tir"), "{e}");
    }

    #[test]
    fn the_same_field_twice_is_refused() {
        let e = set_parameters(
            &Scene::default(),
            &[
                num("driveline.i_sl", 1.4),
                num("driveline.ratios.i_sl", 1.3),
            ],
        )
        .unwrap_err();
        assert!(e.message.contains("set twice"), "{e}");
    }
}
