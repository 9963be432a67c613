//! One corner's suspension and tire in the vertical direction: the quarter-car of handling
//! models with a massless wheel (Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 5,
//! with the tire's radial spring of Pacejka, *Tyre and Vehicle Dynamics*, 2nd ed., ch. 9).
//!
//! From the body hardpoint a ray runs down the body's vertical axis to the pad. Along it sit, in
//! series: the strut (spring, damper, anti-roll bar share and a progressive bump stop) from the
//! hardpoint to the wheel centre, and the tire's radial spring from the wheel centre to the
//! ground. The wheel carries no vertical inertia (its mass is in the body, its weight goes to the
//! tire), so each tick the wheel centre sits where the forces on it balance:
//!
//! ```text
//! cz * max(0, R0 - (d - L) cos(theta))                        tire: pushes the wheel up
//!   = ks (Lf - L) + kb ((Lf - L) - z_other) + k_bump max(0, L_bump - L)
//!     + cs (L_old - L) / dt                                  strut: pushes it down
//!     + W + J                                                unsprung weight, jacking
//! ```
//!
//! with `d` the ray's length to the ground, `L` the strut length (hardpoint to wheel centre),
//! `theta` the angle between the ray and the ground normal, `z_other` the other wheel's strut
//! compression of the last tick (the anti-roll bar couples the two sides) and `J` the vertical
//! part of the link force (see [`jacking_force_n`]). The damper is taken backward Euler, so the
//! balance is linear in `L` on each side of the kinks (tire contact, bump stop) and monotonic:
//! [`solve_corner`] finds its one root exactly. `L` never exceeds `Lf` (the droop stop).
//!
//! The tire load is then `cz * deflection`, the loaded radius `R0 - deflection` and the force on
//! the body is that load along the ground normal at the contact point (rapier's own ray-cast
//! vehicle applies its suspension force the same way).

use super::params::SuspensionParams;

/// Bump-stop stiffness as a multiple of the spring rate, engaged in the last `BUMP_ZONE_M` of
/// travel (a progressive rubber stop; its only job is to keep the strut inside its travel).
const BUMP_STIFFNESS_FACTOR: f64 = 10.0;
const BUMP_ZONE_M: f64 = 0.02;

/// What one corner sees this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerInput {
    /// Distance from the hardpoint to the ground along the ray (m); `None` when the ray does not
    /// reach the ground.
    pub ray_to_ground_m: Option<f64>,
    /// Cosine of the angle between the ray and the ground normal (1 for an upright body).
    pub cos_tilt: f64,
    /// Strut length of the last tick (m).
    pub old_length_m: f64,
    /// Strut compression of the other wheel of the axle, last tick (m), for the anti-roll bar.
    pub other_compression_m: f64,
    /// Anti-roll bar rate at the wheel (N/m).
    pub anti_roll_bar_npm: f64,
    /// Tire radial stiffness (N/m).
    pub tire_stiffness_npm: f64,
    /// Unloaded tire radius R0 (m).
    pub unloaded_radius_m: f64,
    /// Unsprung weight component along the ground normal plus the jacking force (N).
    pub direct_load_n: f64,
    /// Physics step (s).
    pub dt_s: f64,
}

/// The corner's state after the tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerState {
    /// Strut length (m, hardpoint to wheel centre).
    pub length_m: f64,
    /// Tire normal load (N, >= 0).
    pub tire_load_n: f64,
    /// Tire radial deflection (m, >= 0).
    pub deflection_m: f64,
    /// Rate of strut compression over the tick (m/s, positive in compression).
    pub compression_rate_mps: f64,
}

/// Compression of a strut of length `length_m` (m, positive when shorter than free).
pub fn compression_m(p: &SuspensionParams, length_m: f64) -> f64 {
    p.free_length_m - length_m
}

/// Length where the bump stop starts to act.
fn bump_length_m(p: &SuspensionParams) -> f64 {
    p.free_length_m - p.travel_m + BUMP_ZONE_M
}

/// The vertical part of the force a wheel's links put on the body (N, up positive), for a lateral
/// tire force `fy_n` (positive to the left) at a wheel on `side` (+1 left, -1 right) of an axle
/// with its roll centre `roll_centre_height_m` above the ground.
///
/// The "force-based roll centre" of Milliken and Milliken, *Race Car Vehicle Dynamics*, ch. 17:
/// the lateral force reaches the body along the line from the contact patch to the roll centre on
/// the car's centre line, rising `h` over half the track. Its vertical part loads the tire on the
/// outside of a turn and unloads the inside one, which is the geometric load transfer
/// `Fy_axle h / track`; only the moment about the roll axis, `Fy (h_cg - h)`, goes through the
/// springs and rolls the body.
pub fn jacking_force_n(fy_n: f64, side: f64, roll_centre_height_m: f64, track_m: f64) -> f64 {
    -side * fy_n * 2.0 * roll_centre_height_m / track_m
}

/// Solves the corner's force balance (module docs) for this tick.
pub fn solve_corner(p: &SuspensionParams, input: &CornerInput) -> CornerState {
    let ks = p.spring_npm;
    let kb = input.anti_roll_bar_npm;
    let k_bump = BUMP_STIFFNESS_FACTOR * ks;
    let cd = p.damper_nspm / input.dt_s;
    let cz = input.tire_stiffness_npm * input.cos_tilt;
    let lf = p.free_length_m;
    let l_bump = bump_length_m(p);
    // The length below which the tire touches the ground: (d - L) cos = R0.
    let l_touch = input
        .ray_to_ground_m
        .map(|d| d - input.unloaded_radius_m / input.cos_tilt.max(1e-6));
    let tire = |l: f64| l_touch.map_or(0.0, |lt| cz * (l - lt).max(0.0));
    let strut = |l: f64| {
        ks * (lf - l)
            + kb * ((lf - l) - input.other_compression_m)
            + k_bump * (l_bump - l).max(0.0)
            + cd * (input.old_length_m - l)
            + input.direct_load_n
    };
    // Increasing in l: the tire pushes harder and the strut less as the wheel goes down.
    let balance = |l: f64| tire(l) - strut(l);
    let length_m = if balance(lf) <= 0.0 {
        lf
    } else {
        // The kinks below the droop stop, highest first; the root lies in the first interval
        // (from the top) whose lower end has a negative balance. Each piece is linear, so the
        // root is exact.
        // (At most two kinks, kept in an array: nothing in the tick allocates.)
        let mut kinks = [l_bump, l_touch.unwrap_or(f64::NEG_INFINITY)];
        kinks.sort_by(|a, b| b.total_cmp(a));
        let mut upper = lf;
        let mut root = None;
        for &k in kinks.iter().filter(|&&k| k < lf && k.is_finite()) {
            if balance(k) <= 0.0 {
                root = Some(linear_root(k, upper, balance(k), balance(upper)));
                break;
            }
            upper = k;
        }
        root.unwrap_or_else(|| {
            // Below every kink the balance is linear with the slope of its lowest piece.
            let slope = ks + kb + k_bump + cd + if l_touch.is_some() { cz } else { 0.0 };
            upper - balance(upper) / slope
        })
    };
    let tire_load_n = tire(length_m);
    CornerState {
        length_m,
        tire_load_n,
        deflection_m: tire_load_n / input.tire_stiffness_npm,
        compression_rate_mps: (input.old_length_m - length_m) / input.dt_s,
    }
}

/// Root of the line through (a, fa) and (b, fb), with fa <= 0 < fb.
fn linear_root(a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    if fb - fa <= 0.0 {
        return a;
    }
    a + (b - a) * (-fa) / (fb - fa)
}

/// The longest ray the suspension needs: full droop plus the unloaded tire radius.
pub fn ray_length_m(p: &SuspensionParams, unloaded_radius_m: f64) -> f64 {
    p.free_length_m + unloaded_radius_m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(d: Option<f64>) -> CornerInput {
        CornerInput {
            ray_to_ground_m: d,
            cos_tilt: 1.0,
            old_length_m: 0.35,
            other_compression_m: 0.0,
            anti_roll_bar_npm: 0.0,
            tire_stiffness_npm: 200_000.0,
            unloaded_radius_m: 0.31,
            direct_load_n: 0.0,
            dt_s: 0.005,
        }
    }

    /// Spring and tire in series at rest: the load is what both springs' deflections say.
    #[test]
    fn spring_and_tire_in_series_carry_the_same_load() {
        let p = SuspensionParams::default();
        // Ground 0.7 m below the hardpoint, and the last tick already at the equilibrium.
        let mut inp = input(Some(0.7));
        for _ in 0..200 {
            let s = solve_corner(&p, &inp);
            inp.old_length_m = s.length_m;
        }
        let s = solve_corner(&p, &inp);
        let spring_n = p.spring_npm * (p.free_length_m - s.length_m);
        assert!((s.tire_load_n - spring_n).abs() < 1e-6, "{s:?}");
        // series rate: d (load) / d (ground distance) = ks cz / (ks + cz)
        let mut up = inp;
        up.ray_to_ground_m = Some(0.699);
        for _ in 0..400 {
            let s2 = solve_corner(&p, &up);
            up.old_length_m = s2.length_m;
        }
        let rate = (solve_corner(&p, &up).tire_load_n - s.tire_load_n) / 0.001;
        let series = p.spring_npm * 200_000.0 / (p.spring_npm + 200_000.0);
        assert!((rate - series).abs() < 1e-3 * series, "{rate} vs {series}");
        assert!((s.deflection_m - s.tire_load_n / 200_000.0).abs() < 1e-12);
    }

    #[test]
    fn a_wheel_off_the_ground_hangs_at_the_droop_stop_with_no_load() {
        let p = SuspensionParams::default();
        let mut inp = input(None);
        inp.old_length_m = p.free_length_m - 0.01;
        let s = solve_corner(&p, &inp);
        assert_eq!(s.tire_load_n, 0.0);
        assert!(s.length_m <= p.free_length_m);
        // the ground just out of reach at full droop
        let far = solve_corner(
            &p,
            &CornerInput {
                ray_to_ground_m: Some(p.free_length_m + 0.31 + 0.01),
                ..inp
            },
        );
        assert_eq!(far.tire_load_n, 0.0);
    }

    /// At the end of travel the bump stop takes over and the load rises steeply but stays finite.
    #[test]
    fn the_bump_stop_is_progressive_and_finite() {
        let p = SuspensionParams::default();
        let at = |d: f64| {
            let mut inp = input(Some(d));
            for _ in 0..400 {
                inp.old_length_m = solve_corner(&p, &inp).length_m;
            }
            solve_corner(&p, &inp)
        };
        let free = at(0.7);
        let bottomed = at(p.free_length_m - p.travel_m + 0.31 - 0.02);
        assert!(
            bottomed.tire_load_n > free.tire_load_n * 3.0,
            "{bottomed:?}"
        );
        assert!(bottomed.tire_load_n < 60_000.0, "{bottomed:?}");
    }

    #[test]
    fn the_anti_roll_bar_loads_the_compressed_side() {
        let p = SuspensionParams::default();
        let mut a = input(Some(0.7));
        a.anti_roll_bar_npm = 6000.0;
        a.old_length_m = 0.4;
        let level = solve_corner(&p, &a);
        a.other_compression_m = 0.05; // the other side compressed more: this one is pulled up
        let lifted = solve_corner(&p, &a);
        assert!(lifted.tire_load_n < level.tire_load_n);
    }

    #[test]
    fn jacking_loads_the_outer_wheel_and_unloads_the_inner_one() {
        // left turn: both lateral forces point left (+); the right wheel is the outer one
        let outer = jacking_force_n(3000.0, -1.0, 0.1, 1.8);
        let inner = jacking_force_n(2000.0, 1.0, 0.1, 1.8);
        assert!((outer - 3000.0 * 0.2 / 1.8).abs() < 1e-9);
        assert!((inner + 2000.0 * 0.2 / 1.8).abs() < 1e-9);
    }
}
