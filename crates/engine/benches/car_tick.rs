//! The per-car arithmetic of one physics tick, without Bevy or rapier: the speed controller,
//! the four tires (predicted for the driveline, then committed), the yaw controller and the
//! driveline solve, i.e. `vehicle::tires_and_driveline_step` on one car. The car, its pose and
//! its velocity are taken from a headless run of the same scene as `vehicle_realtime` after its
//! launch (cruising at 60 km/h on a circle with B1 slipping), so the wheels' loads, slips and the
//! stick/slip states are the real ones; the body's velocity then stays as it was, and the
//! wheels and tires settle to it.

use bevy::prelude::*;
use bevy_rapier3d::prelude::Velocity;
use criterion::{Criterion, criterion_group, criterion_main};
use tvdsim_engine::driveline::LinearLoad;
use tvdsim_engine::scene::{Scene, Schedule};
use tvdsim_engine::sim::{build_car, headless_app};
use tvdsim_engine::vehicle::{Car, DriveCommand, PadSurface, tires_and_driveline_step};

fn bench_car_tick(c: &mut Criterion) {
    let mut scene = Scene {
        name: "bench".into(),
        duration_s: 3600.0,
        ..Scene::default()
    };
    scene.maneuver.steer_deg = Schedule::constant(3.0);
    scene.maneuver.actuator1_n = Schedule::constant(3600.0);
    let car = build_car(&scene).unwrap();
    let mut app = headless_app(&scene, car, |_| {});
    for _ in 0..80 {
        app.update();
    }
    let world = app.world_mut();
    let (mut car, tf, vel) = {
        let mut q = world.query::<(&Car, &Transform, &Velocity)>();
        let (car, tf, vel) = q.single(world).unwrap();
        (car.clone(), *tf, *vel)
    };
    let command = *world.resource::<DriveCommand>();
    let surface = world.get_resource::<PadSurface>().cloned();
    assert!(
        car.wheels.iter().all(|w| w.contact.is_some()),
        "every wheel on the ground"
    );
    let dt = 0.005;
    let mut loads: Vec<LinearLoad> = Vec::new();
    c.bench_function("car_tick", |b| {
        b.iter(|| {
            tires_and_driveline_step(
                &mut car,
                &tf,
                std::hint::black_box(&vel),
                &command,
                surface.as_ref().map(|s| &s.0),
                dt,
                &mut loads,
            )
        })
    });
}

criterion_group!(benches, bench_car_tick);
criterion_main!(benches);
