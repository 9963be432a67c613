//! The external-stepping core at a 50 Hz control step, headless: one `Stepper` (criterion's
//! elements/s = env steps/s) and a `BatchStepper` of 32 cars (elements/s = car steps/s, one
//! call a step for all of them), each step 20 ms of simulated time: 20 ticks at a 1 ms physics
//! step, and 4 ticks at the default 5 ms. The car cruises at 60 km/h on a 3 degree circle, its
//! yaw-moment request changing every step (the allocator pressing one brake, then the other).
//! A stepper is rebuilt, untimed, before its scene's hour runs out.

use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use tvdsim_engine::scene::Scene;
use tvdsim_engine::sim::{Actuators, BatchStepper, Drive, StepCommand, Stepper};

/// The control step: 50 Hz.
const CONTROL_S: f64 = 0.02;

fn scene(step_s: f64, i: usize) -> Scene {
    let mut scene = Scene {
        name: format!("bench-{i}"),
        duration_s: 3600.0,
        step_s,
        ..Scene::default()
    };
    scene.maneuver.launch_s = 10.0;
    scene
}

/// Step `k`'s command of car `i`: 60 km/h, 3 degrees, a yaw moment that alternates its sign.
fn command(i: usize, k: u64) -> StepCommand {
    let sign = if (k + i as u64).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    };
    StepCommand {
        steer_deg: 3.0,
        drive: Drive::TargetSpeedKmh(60.0),
        actuators: Actuators::YawMomentNm(sign * (400.0 + i as f64)),
    }
}

fn ticks_per_step(step_s: f64) -> u32 {
    (CONTROL_S / step_s).round() as u32
}

/// A stepper through its launch (10 s at 60 km/h).
fn launched(step_s: f64) -> Stepper {
    let mut s = Stepper::new(&scene(step_s, 0)).unwrap();
    let ticks = ticks_per_step(step_s);
    for k in 0..500 {
        s.step(&command(0, k), ticks).unwrap();
    }
    s
}

fn launched_batch(step_s: f64, cars: usize) -> BatchStepper {
    let scenes: Vec<Scene> = (0..cars).map(|i| scene(step_s, i)).collect();
    let mut b = BatchStepper::new(&scenes).unwrap();
    let ticks = ticks_per_step(step_s);
    for k in 0..500 {
        let commands: Vec<StepCommand> = (0..cars).map(|i| command(i, k)).collect();
        b.step(&commands, ticks).unwrap();
    }
    b
}

/// Steps a stepper may take before its scene's hour (and its launch) run out: rebuilt then.
const STEPS_PER_STEPPER: u64 = 150_000;

fn bench_stepper(c: &mut Criterion) {
    let mut group = c.benchmark_group("stepper_50hz");
    for step_s in [0.001, 0.005] {
        let ms = (step_s * 1000.0) as u32;
        let ticks = ticks_per_step(step_s);
        let mut stepper = launched(step_s);
        let mut k = 0u64;
        group.throughput(Throughput::Elements(1));
        group.bench_function(format!("single_{ms}ms_{ticks}ticks"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if k == STEPS_PER_STEPPER {
                        stepper = launched(step_s);
                        k = 0;
                    }
                    let c = command(0, k);
                    let t0 = Instant::now();
                    stepper.step(&c, ticks).unwrap();
                    total += t0.elapsed();
                    k += 1;
                }
                total
            })
        });
        let cars = 32;
        let mut batch = launched_batch(step_s, cars);
        let mut k = 0u64;
        group.throughput(Throughput::Elements(cars as u64));
        group.bench_function(format!("batch{cars}_{ms}ms_{ticks}ticks"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    if k == STEPS_PER_STEPPER {
                        batch = launched_batch(step_s, cars);
                        k = 0;
                    }
                    let commands: Vec<StepCommand> = (0..cars).map(|i| command(i, k)).collect();
                    let t0 = Instant::now();
                    batch.step(&commands, ticks).unwrap();
                    total += t0.elapsed();
                    k += 1;
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_stepper);
criterion_main!(benches);
