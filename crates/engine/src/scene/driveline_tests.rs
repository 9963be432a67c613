//! The scene reader's driveline tests: the kinds, each kind's own fields, the old `params` form,
//! round trips, and the names users see taken from the types.

use super::hints::{PATH_HINTS, driveline_kinds, hint_for_path, outcomes};
use super::load::ron_options;
use super::schema::Scene;
use super::tests::{assert_at, err, parse};
use crate::driveline::{DrivelineKind, DrivelineSpec, RavTvdParams, SolidAxleParams};

#[test]
fn every_kind_reads_bare_and_raw() {
    for kind in DrivelineKind::ALL {
        for text in [
            format!("(driveline: (kind: {}))", kind.code()),
            format!("(driveline: (kind: r#{}))", kind.code()),
        ] {
            assert_eq!(parse(&text).unwrap().driveline.kind(), kind, "{text}");
        }
    }
    // Only outside strings and comments.
    let s =
        parse("( // kind: SPC-TVD\n description: \"SPC-TVD vs Rav-TVD\", driveline: (kind: OD))")
            .unwrap();
    assert_eq!(s.description, "SPC-TVD vs Rav-TVD");
    assert_eq!(s.driveline.kind(), DrivelineKind::OpenDiff);
}

#[test]
fn unknown_driveline_kind() {
    let e = err("(\n  driveline: (\n    kind: Foo,\n  ),\n)");
    assert_at(&e, 3, 11, "driveline.kind");
    assert_eq!(e.message, "unknown driveline kind `Foo`");
    assert_eq!(e.allowed, driveline_kinds());
    assert!(
        e.to_string()
            .ends_with("(allowed: SA, OD, SPC-TVD, STC-TVD, Rav-TVD)")
    );

    // Columns after a rewritten kind on the same line are those of the original text.
    let e = err("(driveline: (kind: SPC-TVD, kind: STC-TVD, x: 1))");
    assert_at(&e, 1, 29, "driveline.kind");
    let e = err("(driveline: (kind: SPC-TVD, x: 1))");
    assert_at(&e, 1, 29, "driveline.x");
    assert_eq!(
        e.allowed,
        "kind, input_inertia_kgm2, member_inertia_kgm2, ratio_fast, ratio_slow, actuator"
    );

    for text in [
        "(driveline: (kind: \"SA\"))",
        "(driveline: (kind: SPC-XYZ))",
        "(driveline: (kind: 3))",
    ] {
        let e = err(text);
        assert_at(&e, 1, 20, "driveline.kind");
        assert_eq!(e.allowed, driveline_kinds(), "{e}");
    }
    let e = err("(driveline: (kind: spc-tvd))");
    assert_eq!(e.field, "driveline.kind", "{e}");
}

#[test]
fn rav_config_out_of_range() {
    let e = err("(\n  driveline: (\n    kind: Rav-TVD,\n    config: 13,\n  ),\n)");
    assert_at(&e, 4, 5, "driveline.config");
    assert!(e.message.contains("13"), "{e}");
    assert!(e.allowed.contains("1..=12"), "{e}");
    let e = err("(driveline: (config: 0))");
    assert_at(&e, 1, 14, "driveline.config");
    let e = err("(driveline: (ratios: (i_sl: 2.5, i_ss: 2.0)))");
    assert_at(&e, 1, 34, "driveline.ratios.i_ss");
}

#[test]
fn each_driveline_takes_only_its_own_fields() {
    for (text, col, field) in [
        ("(driveline: (kind: SA, config: 2))", 24, "driveline.config"),
        (
            "(driveline: (kind: SA, ratio_fast: 1.2))",
            24,
            "driveline.ratio_fast",
        ),
    ] {
        let e = err(text);
        assert_at(&e, 1, col, field);
        assert!(e.message.starts_with("unknown field"), "{e}");
        assert_eq!(e.allowed, "kind, input_inertia_kgm2", "{e}");
    }
    // `kind` left out: the default Rav-TVD, with the fields written.
    let s = parse("(driveline: (config: 5))").unwrap();
    assert_eq!(
        s.driveline,
        DrivelineSpec::RavTvd(RavTvdParams {
            config: 5,
            ..RavTvdParams::default()
        })
    );
    let e = err("(driveline: (config: 5, kind: SA))");
    assert_at(&e, 1, 25, "driveline");
    assert_eq!(e.message, "`kind` must be the driveline's first field");
}

#[test]
fn the_old_driveline_form_still_loads_or_says_how_to_write_it_now() {
    let old = parse(
        "(driveline: (kind: SPC-TVD, params: (input_inertia_kgm2: 0.18, spc_ratio_fast: 1.2, \
         rav: (i_sl: 1.5, i_ss: 2.0), rav_config: 2, wheel_inertia_kgm2: 2.7, \
         actuator: (friction_faces: 3))))",
    )
    .unwrap();
    let new = parse("(driveline: (kind: SPC-TVD, ratio_fast: 1.2, actuator: (friction_faces: 3)))")
        .unwrap();
    assert_eq!(old, new);
    let s = parse("(driveline: (params: (rav_config: 7)))").unwrap();
    assert_eq!(s.driveline.kind(), DrivelineKind::RavTvd);
    let s = parse("(driveline: (params: (input_inertia_kgm2: 0.2), kind: SA))").unwrap();
    assert_eq!(
        s.driveline,
        DrivelineSpec::SolidAxle(SolidAxleParams {
            input_inertia_kgm2: 0.2
        })
    );
    // An old field the kind never read, changed from its default: refused, with the new form.
    let e = err("(driveline: (kind: SA, params: (rav_config: 5)))");
    assert_eq!(e.line, 1, "{e}");
    assert!(e.field.starts_with("driveline"), "{e}");
    assert!(e.message.contains("rav_config = 5"), "{e}");
    assert!(
        e.message.contains("(kind:SA,input_inertia_kgm2:0.18)"),
        "{e}"
    );
    let e = err("(driveline: (kind: OD, params: (wheel_inertia_kgm2: 0.5)))");
    assert!(
        e.message
            .contains("write it as vehicle: (wheel_inertia_kgm2: 0.5)"),
        "{e}"
    );
    // Errors inside the old form still point at the field as written.
    let e = err(
        "(\n  driveline: (\n    kind: Rav-TVD,\n    params: (\n      rav_config: 13,\n    ),\n  ),\n)",
    );
    assert_at(&e, 5, 7, "driveline.config");
    assert!(!e.message.contains("(default)"), "{e}");
    let e = err("(driveline: (params: (rav: (i_sl: 2.5, i_ss: 2.0))))");
    assert_at(&e, 1, 40, "driveline.ratios.i_ss");
    let e = err("(driveline: (kind: SPC-TVD, params: (\n  actuator: (mu_kinetic: 0.2),\n)))");
    assert_at(&e, 2, 3, "driveline.actuator.mu_static");
    let e = err("(driveline: (params: (rav_config: 300)))");
    assert_at(&e, 1, 35, "driveline.params.rav_config");
    let e = err("(driveline: (params: (rav_confi: 3)))");
    assert_at(&e, 1, 23, "driveline.params.rav_confi");
}

#[test]
fn every_driveline_round_trips_through_ron_and_json_kind_first() {
    for kind in DrivelineKind::ALL {
        let s = Scene {
            name: "x".into(),
            driveline: DrivelineSpec::default_for(kind),
            ..Scene::default()
        };
        let text = ron_options().to_string(&s).unwrap();
        assert!(
            text.contains(&format!("driveline:(kind:{}", kind.code()))
                || text.contains(&format!("driveline:(kind:r#{}", kind.code())),
            "{text}"
        );
        assert_eq!(parse(&text).unwrap(), s, "{text}");
        let json = serde_json::to_string(&s).unwrap();
        assert!(
            json.contains(&format!("\"driveline\":{{\"kind\":\"{}\"", kind.code())),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<Scene>(&json).unwrap(), s, "{json}");
    }
}

#[test]
fn names_shown_to_users_are_the_serde_names() {
    for kind in DrivelineKind::ALL {
        assert_eq!(
            serde_json::to_value(kind).unwrap(),
            serde_json::json!(kind.code())
        );
    }
    assert_eq!(driveline_kinds(), "SA, OD, SPC-TVD, STC-TVD, Rav-TVD");
    assert_eq!(outcomes(), "straight, circle, spin, rollover, diverged");
    use super::schema::Outcome;
    for name in outcomes().split(", ") {
        let o: Outcome = serde_json::from_value(serde_json::json!(name)).unwrap();
        assert_eq!(o.label(), name);
    }
}

#[test]
fn every_path_with_a_hint_exists_in_the_schema() {
    // Each path is written into a scene with a value of the wrong form: the schema must know the
    // field (no "unknown field"), and the error must carry that path's hint.
    let paths = PATH_HINTS
        .iter()
        .flat_map(|(paths, _)| paths.iter())
        .chain(&["driveline.kind", "expect.outcome"]);
    for path in paths {
        let bad = if matches!(*path, "name" | "description" | "tire.file") {
            "[]"
        } else {
            "\"text\""
        };
        let mut text = bad.to_string();
        for p in path.split('.').rev() {
            text = format!("({p}: {text})");
        }
        let e = err(&text);
        assert_eq!(e.field, *path, "{text}: {e}");
        assert!(!e.message.starts_with("unknown field"), "{text}: {e}");
        let hint = hint_for_path(path, &ron::Error::ExpectedFloat).unwrap();
        assert_eq!(e.allowed, hint, "{text}: {e}");
    }
}
