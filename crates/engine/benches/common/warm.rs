//! An app for a criterion bench that keeps running: rebuilt, untimed, before its scenes' runs
//! reach their end (benches/batch_realtime.rs, benches/vehicle_realtime.rs).

use std::time::{Duration, Instant};

use bevy::app::App;

/// Updates a scene's app may take after the launch before its hour (`duration_s`, the longest a
/// scene may be) runs out: a run that has ended costs next to nothing per update, and criterion,
/// which takes as many updates as fit in its time, would time those.
const UPDATES_PER_APP: u64 = 35_000;

/// The bench's app, rebuilt (untimed) before its runs reach their end.
pub struct Warm {
    make: Box<dyn Fn() -> App>,
    app: App,
    left: u64,
}

impl Warm {
    /// `make`'s app, through the launch (80 updates of 100 ms), as vehicle_realtime does.
    pub fn new(make: Box<dyn Fn() -> App>) -> Self {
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
    pub fn time(&mut self, iters: u64) -> Duration {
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
