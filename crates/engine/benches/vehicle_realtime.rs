//! One car at the default step, headless: the time to simulate 100 ms (one runner update, 20 ticks
//! of 5 ms), through the launch (80 updates first), so it measures cruising at 60 km/h on a
//! circle with a slipping brake. The real-time factor is 0.1 s divided by the measured time.

#[path = "common/warm.rs"]
mod warm;

use criterion::{Criterion, criterion_group, criterion_main};
use tvdsim_engine::scene::{Scene, Schedule};
use tvdsim_engine::sim::{build_car, headless_app};
use warm::Warm;

fn bench_vehicle(c: &mut Criterion) {
    let mut scene = Scene {
        name: "bench".into(),
        duration_s: 3600.0,
        ..Scene::default()
    };
    scene.maneuver.steer_deg = Schedule::constant(3.0);
    scene.maneuver.actuator1_n = Schedule::constant(3600.0);
    let mut app = Warm::new(Box::new(move || {
        let car = build_car(&scene).unwrap();
        headless_app(&scene, car, |_| {})
    }));
    c.bench_function("vehicle_100ms_sim", |b| {
        b.iter_custom(|iters| app.time(iters))
    });
}

criterion_group!(benches, bench_vehicle);
criterion_main!(benches);
