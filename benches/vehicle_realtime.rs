//! One car at the default step, headless: the time to simulate 100 ms (one runner update, 20 ticks
//! of 5 ms). The real-time factor is 0.1 s divided by the measured time.

use criterion::{Criterion, criterion_group, criterion_main};
use tvdsim::scene::{Scene, Schedule};
use tvdsim::sim::{build_car, headless_app};

fn bench_vehicle(c: &mut Criterion) {
    let mut scene = Scene {
        name: "bench".into(),
        duration_s: 3600.0,
        ..Scene::default()
    };
    scene.maneuver.steer_deg = Schedule::constant(3.0);
    scene.maneuver.actuator1_n = Schedule::constant(3600.0);
    let car = build_car(&scene).unwrap();
    let mut app = headless_app(&scene, car, |_| {});
    // through the launch, so the bench measures cruising at 60 km/h on a circle with a slipping brake
    for _ in 0..80 {
        app.update();
    }
    c.bench_function("vehicle_100ms_sim", |b| b.iter(|| app.update()));
}

criterion_group!(benches, bench_vehicle);
criterion_main!(benches);
