//! N cars in one app (the batch runner) at the default step, headless: the time to simulate
//! 100 ms of every car (one update, 20 ticks of 5 ms), reported per car (criterion's elements/s
//! are cars x 100 ms per second, so the real-time factor per car is elements/s / 10). The
//! single-car app (`headless_app`, benches/vehicle_realtime.rs' case) runs in the same session
//! for the ratio. Each app is rebuilt, untimed, before its scenes' hour runs out ([`Warm`]).

use std::time::{Duration, Instant};

use bevy::app::App;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use tvdsim::scene::{Scene, Schedule};
use tvdsim::sim::{batch_headless_app, build_car, headless_app};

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

/// Updates a scene's app may take after the launch before its hour (`duration_s`, the longest a
/// scene may be) runs out: a run that has ended costs next to nothing per update, and criterion,
/// which takes as many updates as fit in its time, would time those.
const UPDATES_PER_APP: u64 = 35_000;

/// The bench's app, rebuilt (untimed) before its runs reach their end.
struct Warm {
    make: Box<dyn Fn() -> App>,
    app: App,
    left: u64,
}

impl Warm {
    /// `make`'s app, through the launch (80 updates of 100 ms), as vehicle_realtime does.
    fn new(make: Box<dyn Fn() -> App>) -> Self {
        let app = Self::launched(&make);
        Self {
            make,
            app,
            left: UPDATES_PER_APP,
        }
    }

    fn launched(make: &dyn Fn() -> App) -> App {
        let mut app = make();
        for _ in 0..80 {
            app.update();
        }
        app
    }

    /// The time of `iters` updates, each timed alone.
    fn time(&mut self, iters: u64) -> Duration {
        let mut total = Duration::ZERO;
        for _ in 0..iters {
            if self.left == 0 {
                self.app = Self::launched(&self.make);
                self.left = UPDATES_PER_APP;
            }
            let t0 = Instant::now();
            self.app.update();
            total += t0.elapsed();
            self.left -= 1;
        }
        total
    }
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
