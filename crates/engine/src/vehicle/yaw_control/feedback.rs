//! The desired yaw moment: steady-state feedforward from the linear single-track model plus PI
//! feedback on the yaw-rate error, its gains scheduled on speed, with conditional integration
//! against windup.

/// The car's linear single-track (bicycle) model: what the feedforward and the gain schedule are
/// built from.
///
/// Model (Rajamani, *Vehicle Dynamics and Control*, 2nd ed., ch. 2, the lateral "bicycle"
/// model; Gillespie ch. 6), with an external yaw moment M_z added to the yaw equation:
///
/// ```text
///     m v (beta' + r) = F_yf + F_yr
///     I_z r'          = a F_yf - b F_yr + M_z
///     F_yf = C_f (delta - beta - a r / v),   F_yr = C_r (-beta + b r / v)
/// ```
///
/// In steady state (beta' = r' = 0), eliminating beta gives (derived here; the cross terms
/// collapse through `(a^2 C_f + b^2 C_r)(C_f + C_r) - (a C_f - b C_r)^2 = C_f C_r L^2`):
///
/// ```text
///     M_z = C_eq [ (L + K v^2) r / v - delta ],   C_eq = C_f C_r L / (C_f + C_r),
///     K = m (b C_r - a C_f) / (L C_f C_r)        (the model's understeer gradient, rad/(m/s^2))
/// ```
///
/// With M_z = 0 this is the familiar `r = v delta / (L + K v^2)`; the yaw moment needed for a
/// yaw rate r at steer delta is the feedforward, and `dM_z/dr = C_eq (L + K v^2) / v` is the
/// inverse of the steady yaw-rate gain per N m, the gain schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleTrack {
    /// Mass (kg).
    pub mass_kg: f64,
    /// CG to front axle a (m).
    pub cg_to_front_m: f64,
    /// CG to rear axle b (m).
    pub cg_to_rear_m: f64,
    /// Front axle cornering stiffness C_f, both tires (N/rad, > 0).
    pub front_cornering_stiffness_n_per_rad: f64,
    /// Rear axle cornering stiffness C_r, both tires (N/rad, > 0).
    pub rear_cornering_stiffness_n_per_rad: f64,
}

impl SingleTrack {
    /// Wheelbase L = a + b (m).
    pub fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_m + self.cg_to_rear_m
    }

    /// The model's understeer gradient K = m (b C_r - a C_f) / (L C_f C_r), rad/(m/s^2)
    /// (Gillespie ch. 6: `K = W_f / C_f - W_r / C_r` per g).
    pub fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        let (cf, cr) = (
            self.front_cornering_stiffness_n_per_rad,
            self.rear_cornering_stiffness_n_per_rad,
        );
        self.mass_kg * (self.cg_to_rear_m * cr - self.cg_to_front_m * cf)
            / (self.wheelbase_m() * cf * cr)
    }

    /// C_eq = C_f C_r L / (C_f + C_r) (N m/rad).
    fn c_eq(&self) -> f64 {
        let (cf, cr) = (
            self.front_cornering_stiffness_n_per_rad,
            self.rear_cornering_stiffness_n_per_rad,
        );
        cf * cr * self.wheelbase_m() / (cf + cr)
    }

    /// `L + K v^2`, kept >= L / 4: past the critical speed of an oversteering model the steady
    /// gain has no meaning, and the floor caps the scheduled gain at 4x the neutral-steer one.
    fn path_length_m(&self, speed_mps: f64) -> f64 {
        let l = self.wheelbase_m();
        (l + self.understeer_gradient_rad_per_mps2() * speed_mps * speed_mps).max(0.25 * l)
    }

    /// Steady yaw moment per rad/s of yaw rate at `speed_mps` (> 0): `C_eq (L + K v^2) / v`
    /// (N m s/rad), the inverse of the model's steady yaw-rate gain per N m of moment.
    pub fn moment_per_yaw_rate(&self, speed_mps: f64) -> f64 {
        self.c_eq() * self.path_length_m(speed_mps) / speed_mps
    }

    /// Steady yaw moment (N m, positive turning left) that holds the yaw rate `yaw_rate_radps` at
    /// steer `steer_rad` and speed `speed_mps` (> 0): `C_eq [(L + K v^2) r / v - delta]`.
    pub fn steady_moment_nm(&self, speed_mps: f64, steer_rad: f64, yaw_rate_radps: f64) -> f64 {
        self.moment_per_yaw_rate(speed_mps) * yaw_rate_radps - self.c_eq() * steer_rad
    }
}

/// The PI part's state: the integral term, in N m (so a change of the scheduled gain does not
/// step the output).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct YawRatePi {
    /// The integral term (N m).
    pub integral_nm: f64,
}

impl YawRatePi {
    /// The PI output before this tick's integration (N m): `kp g(v) e + I`, with `g(v)` the
    /// scheduled gain [`SingleTrack::moment_per_yaw_rate`] and e = r_ref - r (rad/s).
    pub fn output_nm(&self, kp: f64, gain_nm_per_radps: f64, error_radps: f64) -> f64 {
        kp * gain_nm_per_radps * error_radps + self.integral_nm
    }

    /// Integrates `ki g(v) e dt` unless the actuator is saturated and the error would drive the
    /// demand further into saturation (conditional integration, also called clamping: Astrom and
    /// Hagglund, *Advanced PID Control*, ISA 2006, sec. 3.5; Astrom and Murray, *Feedback
    /// Systems*, sec. 10.4). `demand_nm` is the total demand the allocator could not meet when
    /// `saturated`. The integrator so stops growing the moment the actuator limits, and recovers
    /// as soon as the error changes sign.
    pub fn integrate(
        &mut self,
        ki_per_s: f64,
        gain_nm_per_radps: f64,
        error_radps: f64,
        dt_s: f64,
        saturated: bool,
        demand_nm: f64,
    ) {
        let winding_up = saturated && error_radps * demand_nm > 0.0;
        if !winding_up {
            self.integral_nm += ki_per_s * gain_nm_per_radps * error_radps * dt_s;
        }
    }
}
