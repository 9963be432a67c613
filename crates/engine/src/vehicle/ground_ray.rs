//! Suspension rays against the fixed colliders only, cast straight at each one's shape.
//!
//! Rapier's query pipeline with `QueryFilter::only_fixed()` walks its whole bounding-volume tree
//! (every car's body collider among the leaves, each tested against the filter and rejected)
//! before it reaches the pad: at 16 cars on one pad that walk was about a quarter of a car-tick.
//! The fixed colliders are few (the pad, and whatever fixed colliders a scene adds), so a tick
//! first lists the tree's leaves that pass the same filter ([`fixed_leaves`], once for all cars)
//! and every ray then runs the pipeline's own best-first search over that list only
//! ([`cast_at_fixed`]): the same leaf test (the leaf's box in the tree, then parry's
//! `RayCast::cast_ray_and_get_normal` of the collider's shape at its position, the calls rapier's
//! `QueryPipeline::cast_ray_and_get_normal` makes), the same strictly-nearer rule, so the same
//! hit, bit for bit (the test `casting_at_the_fixed_leaves_gives_the_pipelines_hit`).
//!
//! The one difference: when two fixed colliders are hit at exactly the same time of impact, the
//! pipeline keeps the one its tree visits first, this the first in the tree's leaf order. The
//! time of impact is the same either way; only the normal can differ, and only where two fixed
//! shapes meet exactly under a wheel.

use bevy::prelude::*;
use bevy_rapier3d::parry::query::{Ray, RayIntersection};
use bevy_rapier3d::rapier::pipeline::QueryPipeline;

/// Lists into `out` (cleared first, its capacity kept, so a tick allocates nothing once warm)
/// the leaves of the pipeline's tree whose collider passes the pipeline's filter, in the tree's
/// leaf order: the only leaves a ray of this pipeline can hit.
pub(super) fn fixed_leaves(qp: &QueryPipeline<'_>, out: &mut Vec<u32>) {
    out.clear();
    out.extend(qp.bvh.leaves(|_| true).filter(|&leaf| {
        qp.colliders
            .get_unknown_gen(leaf)
            .is_some_and(|(co, handle)| qp.filter.test(qp.bodies, handle, co))
    }));
}

/// The nearest hit of the ray from `origin` along `dir` (time of impact in units of `dir`'s
/// length, below `max_toi`) among the `leaves` ([`fixed_leaves`] of the same pipeline), with the
/// hit leaf: what `qp.cast_ray_and_get_normal` returns when `leaves` are all the leaves its filter
/// lets through. `solid`: a ray that starts inside a shape hits it at time 0.
pub(super) fn cast_at_fixed(
    qp: &QueryPipeline<'_>,
    leaves: &[u32],
    origin: Vec3,
    dir: Vec3,
    max_toi: f32,
    solid: bool,
) -> Option<(u32, RayIntersection)> {
    let ray = Ray::new(origin, dir);
    let mut best_toi = max_toi;
    let mut best = None;
    for &leaf in leaves {
        // The tree's leaf box first, as the pipeline's search does: a box the ray misses (or
        // meets no nearer than the best so far) cannot hold a nearer hit.
        let Some(node) = qp.bvh.leaf_node(leaf) else {
            continue;
        };
        let box_toi = node.cast_ray(&ray, best_toi);
        if !(box_toi < best_toi && box_toi != f32::MAX) {
            continue;
        }
        let Some((co, _)) = qp.colliders.get_unknown_gen(leaf) else {
            continue;
        };
        if let Some(hit) = co
            .shape()
            .cast_ray_and_get_normal(co.position(), &ray, best_toi, solid)
        {
            // Strictly nearer, as the pipeline keeps its best: an equal time keeps the first.
            if hit.time_of_impact < best_toi {
                best_toi = hit.time_of_impact;
                best = Some((leaf, hit));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use bevy_rapier3d::rapier::prelude::*;

    use super::{Ray, cast_at_fixed, fixed_leaves};

    /// A rapier world with the pad's half-space, fixed boxes (on a fixed body, and one with no
    /// body), a fixed sensor, a tilted fixed box, and dynamic boxes in and around them, stepped
    /// once so the broad phase's tree holds them all.
    struct World {
        bodies: RigidBodySet,
        colliders: ColliderSet,
        broad_phase: DefaultBroadPhase,
        narrow_phase: NarrowPhase,
    }

    fn world() -> World {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed());
        colliders.insert_with_parent(
            ColliderBuilder::new(SharedShape::halfspace(Vector::Y)).build(),
            ground,
            &mut bodies,
        );
        for (k, x) in [-3.0f32, 0.0, 2.5].into_iter().enumerate() {
            let ramp = bodies.insert(
                RigidBodyBuilder::fixed()
                    .translation(Vector::new(x, 0.1 * k as f32, 0.7 * k as f32))
                    .rotation(Vector::new(0.05 * k as f32, 0.3, -0.1)),
            );
            colliders.insert_with_parent(
                ColliderBuilder::cuboid(1.2, 0.2 + 0.1 * k as f32, 0.8).build(),
                ramp,
                &mut bodies,
            );
        }
        // A fixed collider with no body (the pipeline's `only_fixed` takes it too), overlapping
        // the boxes above, and a sensor (not excluded by `only_fixed` either).
        colliders.insert(
            ColliderBuilder::ball(0.6)
                .translation(Vector::new(0.5, 0.3, 0.2))
                .build(),
        );
        colliders.insert(
            ColliderBuilder::cuboid(0.5, 0.5, 0.5)
                .translation(Vector::new(-1.0, 0.4, -1.0))
                .sensor(true)
                .build(),
        );
        // Dynamic cars' bodies in the way: the filter rejects them.
        for k in 0..6 {
            let car = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(k as f32 - 3.0, 0.6, 0.3 * k as f32 - 1.0))
                    .gravity_scale(0.0),
            );
            colliders.insert_with_parent(
                ColliderBuilder::cuboid(2.25, 0.55, 0.85).build(),
                car,
                &mut bodies,
            );
        }
        let mut broad_phase = DefaultBroadPhase::new();
        let mut narrow_phase = NarrowPhase::new();
        PhysicsPipeline::new().step(
            Vector::ZERO,
            &IntegrationParameters::default(),
            &mut IslandManager::new(),
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut ImpulseJointSet::new(),
            &mut MultibodyJointSet::new(),
            &mut CCDSolver::new(),
            &(),
            &(),
        );
        World {
            bodies,
            colliders,
            broad_phase,
            narrow_phase,
        }
    }

    #[test]
    fn casting_at_the_fixed_leaves_gives_the_pipelines_hit() {
        let w = world();
        let qp = w.broad_phase.as_query_pipeline(
            w.narrow_phase.query_dispatcher(),
            &w.bodies,
            &w.colliders,
            QueryFilter::only_fixed(),
        );
        let mut leaves = Vec::new();
        fixed_leaves(&qp, &mut leaves);
        // The half-space, three boxes, the ball and the sensor; no dynamic body.
        assert_eq!(leaves.len(), 6, "{leaves:?}");
        // Rays from a grid of hardpoints over and inside the shapes, down and tilted, short and
        // long, solid or not: every answer must be the pipeline's, to the bit.
        let (mut hits, mut compared) = (0, 0);
        for i in 0..24 {
            for j in 0..16 {
                for (tilt, max_toi, solid) in [
                    (0.0f32, 0.6f32, true),
                    (0.35, 2.0, true),
                    (-0.6, 5.0, false),
                    (1.2, 50.0, true),
                ] {
                    let origin = Vector::new(
                        -5.0 + 0.41 * i as f32,
                        -0.05 + 0.09 * j as f32,
                        -2.0 + 0.27 * j as f32,
                    );
                    let dir = Vector::new(tilt.sin() * 0.8, -tilt.cos(), tilt * 0.3);
                    let theirs = qp.cast_ray_and_get_normal(&Ray::new(origin, dir), max_toi, solid);
                    let ours = cast_at_fixed(&qp, &leaves, origin, dir, max_toi, solid);
                    compared += 1;
                    let (Some((handle, h)), Some((leaf, o))) = (theirs, ours) else {
                        assert!(
                            theirs.is_none() && ours.is_none(),
                            "ray {origin:?} {dir:?} {max_toi} {solid}: pipeline {theirs:?}, \
                             ours {ours:?}"
                        );
                        continue;
                    };
                    hits += 1;
                    assert_eq!(
                        h.time_of_impact.to_bits(),
                        o.time_of_impact.to_bits(),
                        "ray {origin:?} {dir:?}: {h:?} vs {o:?}"
                    );
                    // At an exact tie of two shapes' times only the time is promised.
                    let tie = leaves
                        .iter()
                        .filter(|&&l| {
                            let (co, _) = w.colliders.get_unknown_gen(l).unwrap();
                            co.shape()
                                .cast_ray(co.position(), &Ray::new(origin, dir), max_toi, solid)
                                .is_some_and(|t| t == h.time_of_impact)
                        })
                        .count()
                        > 1;
                    if !tie {
                        assert_eq!(handle.into_raw_parts().0, leaf, "ray {origin:?} {dir:?}");
                        assert_eq!(
                            h.normal.to_array().map(f32::to_bits),
                            o.normal.to_array().map(f32::to_bits),
                            "ray {origin:?} {dir:?}: {h:?} vs {o:?}"
                        );
                    }
                }
            }
        }
        // The grid must meet every kind of answer: misses, and hits on many shapes.
        assert!(
            hits > compared / 3 && hits < compared,
            "{hits} hits of {compared}"
        );
    }
}
