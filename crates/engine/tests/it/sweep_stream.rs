//! A plan's points streamed one at a time hold no more memory as the plan grows, and are the
//! points the plan expands to all at once.

use crate::alloc_count::peak_bytes;
use crate::common::repo;

use tvdsim_engine::sweep::{SweepPlan, parse_plan};

/// A grid of 4 steer angles by `forces` brake forces on a short inline scene.
fn grid(forces: usize) -> SweepPlan {
    let text = format!(
        r#"Sweep(base: (name: "g", duration_s: 0.5), parameters: [(path: "maneuver.steer_deg.initial", values: [1.0, 2.0, 3.0, 4.0]), (path: "maneuver.actuator1_n.initial", linear: (0.0, 4000.0, {forces}))])"#
    );
    parse_plan(&text, &repo("stream.sweep.ron")).unwrap_or_else(|e| panic!("{e}"))
}

/// The most bytes this thread holds while walking the plan's stream to its end, each point
/// dropped when the next is made, and how many points there were.
fn streamed_peak(plan: &SweepPlan) -> (usize, usize) {
    peak_bytes(|| {
        let mut n = 0;
        for p in plan.stream() {
            p.unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
        n
    })
}

#[test]
fn streaming_a_hundred_times_the_points_holds_no_more() {
    let (small, big) = (grid(10), grid(1000));
    let (n_small, peak_small) = streamed_peak(&small);
    let (n_big, peak_big) = streamed_peak(&big);
    assert_eq!((n_small, n_big), (40, 4000));
    // The same bound for 100 times the points: what is held is one point and the value lists
    // (1000 numbers of 24 bytes more in the big one), not the points made so far.
    assert!(
        peak_big < peak_small + 64 * 1024,
        "streaming 4000 points held {peak_big} bytes at most, 40 points {peak_small}"
    );
    // The measure sees a plan held whole: all the points at once take far more.
    let (points, peak_all) = peak_bytes(|| big.points().unwrap());
    assert_eq!(points.len(), 4000);
    assert!(
        peak_all > 20 * peak_big,
        "4000 points at once held {peak_all} bytes, streamed {peak_big}"
    );
}

#[test]
fn the_stream_is_the_expanded_plan_point_for_point_in_every_combination() {
    for (combine, params) in [
        (
            "Grid",
            r#"(path: "driveline.i_sl", values: [1.35, 1.5]), (path: "duration_s", linear: (1.0, 2.0, 3))"#,
        ),
        (
            "Zip",
            r#"(path: "driveline.i_sl", values: [1.35, 1.5]), (path: "duration_s", values: [1.0, 2.0])"#,
        ),
        (
            "OneAtATime",
            r#"(path: "driveline.i_sl", values: [1.35, 1.5]), (path: "duration_s", values: [1.0, 2.0, 3.0])"#,
        ),
        (
            "LatinHypercube(points: 5, seed: 3)",
            r#"(path: "driveline.i_sl", linear: (1.3, 1.7, 5)), (path: "duration_s", random: (distribution: Uniform(1.0, 3.0), count: 5, seed: 1))"#,
        ),
    ] {
        let text = format!(
            r#"Sweep(base: (name: "c", duration_s: 1.0), parameters: [{params}], combine: {combine})"#
        );
        let plan = parse_plan(&text, &repo("c.sweep.ron")).unwrap_or_else(|e| panic!("{e}"));
        let all = plan.points().unwrap();
        let mut stream = plan.stream();
        for p in &all {
            assert_eq!(stream.next().unwrap().unwrap(), *p, "{combine}");
        }
        assert!(stream.next().is_none(), "{combine}");
        let n = match combine {
            "Grid" => 6,
            "Zip" => 2,
            "OneAtATime" => 5,
            _ => 5,
        };
        assert_eq!(all.len(), n, "{combine}");
        assert!(
            all.iter().enumerate().all(|(i, p)| p.index == i),
            "{combine}"
        );
    }
}

#[test]
fn a_point_that_cannot_be_built_ends_the_stream_with_its_error() {
    // The second value makes i_ss <= i_sl: point 1 is not a valid scene.
    let text = r#"Sweep(base: (name: "e", duration_s: 1.0), parameters: [(path: "driveline.i_sl", values: [1.35, 2.5, 1.5])])"#;
    let plan = parse_plan(text, &repo("e.sweep.ron")).unwrap();
    let items: Vec<_> = plan.stream().collect();
    assert_eq!(items.len(), 2);
    assert!(items[0].is_ok());
    let e = items[1].as_ref().unwrap_err().to_string();
    assert!(e.contains("point 1"), "{e}");
    assert_eq!(
        plan.points().unwrap_err().to_string(),
        e,
        "points() fails with the same error"
    );
    // With skip_invalid the point is left out and the indices count the points kept.
    let skip = parse_plan(
        &text.replace("])])", "])], skip_invalid: true)"),
        &repo("e.sweep.ron"),
    )
    .unwrap();
    let kept: Vec<usize> = skip.stream().map(|p| p.unwrap().index).collect();
    assert_eq!(kept, [0, 1]);
}
