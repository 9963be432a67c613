//! N cars in one app (the batch runner) at the default step, headless: the time to simulate
//! 100 ms of every car (one update, 20 ticks of 5 ms), reported per car (criterion's elements/s
//! are cars x 100 ms per second, so the real-time factor per car is elements/s / 10). The
//! single-car app (`headless_app`, benches/vehicle_realtime.rs' case) runs in the same session
//! for the ratio. Each app is rebuilt, untimed, before its scenes' hour runs out ([`Warm`]).

#[path = "common/warm.rs"]
mod warm;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use tvdsim_engine::scene::{Scene, Schedule};
use tvdsim_engine::sim::{batch_headless_app, build_car, headless_app};
use warm::Warm;

/// The vehicle_realtime scene: 60 km/h on a 3 degree circle with a slipping B1 brake; car `i`
/// gets a slightly different brake force so the cars are not copies of one another.
fn scene(i: usize) -> Scene {
    let mut scene = Scene {
        name: format!("bench-{i}"),
        duration_s: 3600.0,
        ..Scene::default()
    };
    scene.maneuver.steer_deg = Schedule::constant(3.0);
    scene.maneuver.actuator1_n = Schedule::constant(3600.0 + i as f64);
    scene
}

fn bench_batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch_100ms_sim");
    let mut single = Warm::new(Box::new(|| {
        let s = scene(0);
        let car = build_car(&s).unwrap();
        headless_app(&s, car, |_| {})
    }));
    group.throughput(Throughput::Elements(1));
    group.bench_function("single_app", |b| b.iter_custom(|iters| single.time(iters)));
    for n in [1usize, 4, 16, 32, 64] {
        let mut batch = Warm::new(Box::new(move || {
            let runs = (0..n)
                .map(|i| {
                    let s = scene(i);
                    let car = build_car(&s).unwrap();
                    (s, car)
                })
                .collect();
            batch_headless_app(runs).unwrap()
        }));
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(format!("cars_{n}"), |b| {
            b.iter_custom(|iters| batch.time(iters))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_batch);
criterion_main!(benches);
