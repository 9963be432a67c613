//! The network topology: shafts with inertia, ideal linear speed constraints, friction elements.
//!
//! Every ideal gear relation used here is linear and homogeneous in the shaft speeds, `g . w = 0`
//! (Willis' equation for planetary sets, the paper's equations (1) and (2) for the Ravigneaux set).
//! Differentiating gives the acceleration rows `G a = 0` of the paper's equation (7); the multiplier of
//! each row is the internal (mesh) force or torque that enforces it.

use super::friction::FrictionElement;
use super::solve::StepScratch;

/// Index of a shaft in its [`Network`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShaftId(pub usize);

/// A rigid rotating body: its name (for display and CSV columns) and its inertia.
#[derive(Debug, Clone)]
pub struct Shaft {
    /// Name for display and CSV columns.
    pub name: String,
    /// Moment of inertia about its axis (kg m^2): its diagonal entry of M in eq. 7.
    pub inertia_kgm2: f64,
}

/// One ideal, lossless speed constraint `sum_k coeff_k * w_k = 0`, with the physical meaning of its
/// multiplier for display.
#[derive(Debug, Clone)]
pub struct Constraint {
    /// Display name, saying what the multiplier is (e.g. "rav small-sun mesh F2").
    pub name: String,
    /// The row's terms `(shaft, coeff_k)`: coefficients dimensionless, or m in rows with radii.
    pub terms: Vec<(ShaftId, f64)>,
}

impl Constraint {
    /// Rigid connection `w_a = w_b`: the multiplier is the torque passed from b to a (N m).
    pub fn rigid(name: &str, a: ShaftId, b: ShaftId) -> Self {
        Self::new(name, vec![(a, 1.0), (b, -1.0)])
    }

    /// Gear pair with speed ratio `w_b = ratio * w_a`. Every shaft's positive direction is the one it
    /// turns in when the car drives forward, so the direction reversal of a plain external mesh is
    /// absorbed into the sign convention and `ratio` is positive for all gear pairs used here.
    pub fn gear_pair(name: &str, a: ShaftId, b: ShaftId, ratio_b_over_a: f64) -> Self {
        Self::new(name, vec![(a, ratio_b_over_a), (b, -1.0)])
    }

    /// Bevel (open) differential, `2 w_carrier - w_1 - w_2 = 0` (paper eq. 7, sixth row). The
    /// multiplier is F1 of the paper: half the carrier torque, the torque on each side gear.
    pub fn bevel_differential(name: &str, carrier: ShaftId, w1: ShaftId, w2: ShaftId) -> Self {
        Self::new(name, vec![(carrier, 2.0), (w1, -1.0), (w2, -1.0)])
    }

    /// The constraint `sum_k coeff_k * w_k = 0` with the given terms.
    pub fn new(name: &str, terms: Vec<(ShaftId, f64)>) -> Self {
        Self {
            name: name.to_string(),
            terms,
        }
    }
}

/// A rotational network: shafts, constraints and friction elements. Built once, stepped many times.
#[derive(Debug, Clone, Default)]
pub struct Network {
    /// The rigid bodies, indexed by [`ShaftId`].
    pub shafts: Vec<Shaft>,
    /// The ideal constraints: the rows of G (read them with [`Network::constraints`]). Not
    /// public: the step keeps what it derives from them ([`super::small_step`]) until their
    /// number changes, so they change only by [`Network::add_constraint`] and
    /// [`Network::add_constraints`] (code in this module must not edit a row in place).
    pub(super) constraints: Vec<Constraint>,
    /// The clutches and brakes (read them with [`Network::friction`]). Not public, for the same
    /// reason: their shafts are part of the structure the step keeps (added only by
    /// [`Network::add_friction`]); their force and state are set through [`super::Driveline`].
    pub(super) friction: Vec<FrictionElement>,
    /// Buffers reused by every step, so stepping allocates nothing (no state: see the type).
    pub(super) scratch: StepScratch,
}

impl Network {
    /// Adds a shaft of inertia `inertia_kgm2` (kg m^2) and returns its id.
    pub fn add_shaft(&mut self, name: &str, inertia_kgm2: f64) -> ShaftId {
        self.shafts.push(Shaft {
            name: name.to_string(),
            inertia_kgm2,
        });
        ShaftId(self.shafts.len() - 1)
    }

    /// Adds a constraint row and returns its index (that of its multiplier).
    pub fn add_constraint(&mut self, c: Constraint) -> usize {
        self.constraints.push(c);
        self.constraints.len() - 1
    }

    /// Adds several constraints at once (a Ravigneaux set contributes two rows).
    pub fn add_constraints(&mut self, cs: impl IntoIterator<Item = Constraint>) {
        self.constraints.extend(cs);
    }

    /// Adds a friction element and returns its index.
    pub fn add_friction(&mut self, f: FrictionElement) -> usize {
        self.friction.push(f);
        self.friction.len() - 1
    }

    /// The ideal constraints: the rows of G, in the order of their multipliers.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// The clutches and brakes, in the order of `StepReport::friction_power_w`.
    pub fn friction(&self) -> &[FrictionElement] {
        &self.friction
    }

    /// Number of shafts.
    pub fn shaft_count(&self) -> usize {
        self.shafts.len()
    }

    /// Id of the first shaft called `name`, if any.
    pub fn shaft_by_name(&self, name: &str) -> Option<ShaftId> {
        self.shafts.iter().position(|s| s.name == name).map(ShaftId)
    }

    /// The constraint matrix G (rows = constraints, columns = shafts).
    pub fn constraint_matrix(&self) -> nalgebra::DMatrix<f64> {
        let mut g = nalgebra::DMatrix::zeros(self.constraints.len(), self.shafts.len());
        for (row, c) in self.constraints.iter().enumerate() {
            for &(ShaftId(col), coeff) in &c.terms {
                g[(row, col)] += coeff;
            }
        }
        g
    }

    /// The diagonal mass (inertia) matrix M.
    pub fn mass_matrix(&self) -> nalgebra::DMatrix<f64> {
        let d = nalgebra::DVector::from_iterator(
            self.shafts.len(),
            self.shafts.iter().map(|s| s.inertia_kgm2),
        );
        nalgebra::DMatrix::from_diagonal(&d)
    }

    /// Largest constraint violation |G w| for speeds `w` (rad/s), for drift checks.
    pub fn constraint_violation(&self, w: &[f64]) -> f64 {
        self.constraints
            .iter()
            .map(|c| {
                c.terms
                    .iter()
                    .map(|&(ShaftId(i), k)| k * w[i])
                    .sum::<f64>()
                    .abs()
            })
            .fold(0.0, f64::max)
    }
}
