//! One solver step of each driveline, with a slipping actuator and tire-like wheel loads.

use criterion::{Criterion, criterion_group, criterion_main};
use tvdsim_engine::driveline::LinearLoad;
use tvdsim_engine::driveline::{DrivelineKind, DrivelineSpec};

fn bench_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("driveline_step");
    for kind in DrivelineKind::ALL {
        let mut d = DrivelineSpec::default_for(kind)
            .build(tvdsim_engine::driveline::PAPER_WHEEL_INERTIA_KGM2)
            .unwrap();
        d.set_rolling_speed(50.0);
        d.set_actuator_force(0, 7200.0);
        let n = d.network.shaft_count();
        group.bench_function(kind.code(), |b| {
            b.iter(|| {
                let mut loads = vec![LinearLoad::default(); n];
                loads[d.input.0] = LinearLoad::constant(200.0);
                for w in d.wheels {
                    let s = d.speeds_radps[w.0];
                    loads[w.0] = LinearLoad {
                        torque_nm: -2.0 * s,
                        slope_nm_per_radps: -2e3,
                    };
                }
                d.step(std::hint::black_box(&loads), 1e-3);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_steps);
criterion_main!(benches);
