//! Step sizes, chemistry grid and Newton settings.

use serde::{Deserialize, Serialize};

use super::validate::{Bound, Checker, Range};

/// Mechanics step, s.
const DT_S: Range = Range::new(Bound::Open(1e-7), Bound::Closed(1.0), "s");
/// Smallest and largest chemistry step, s.
const CHEMISTRY_DT_MIN_S: f64 = 1e-6;
const CHEMISTRY_DT_MAX_S: f64 = 100.0;
/// Contact penalty stiffness per point, N/m.
const CONTACT_STIFFNESS_N_PER_M: Range = Range::open_closed(0.0, 1e9, "N/m");
/// Contact penalty stiffness per unit of face area, N/m³ (1e15: 1e9 N/m on 1 mm²).
const CONTACT_STIFFNESS_N_PER_M3: Range = Range::open_closed(0.0, 1e15, "N/m³");
/// Friction slip (creep) speed, m/s.
const SLIP_SPEED_M_PER_S: Range = Range::open_closed(0.0, 1.0, "m/s");
/// Newton residual tolerance, dimensionless.
const NEWTON_TOLERANCE: Range = Range::open_closed(0.0, 1e-2, "");

/// Numerical settings; every key has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Solver {
    /// Mechanics time step, s, (1e-7, 1]; default 1e-3.
    pub dt_s: f64,
    /// Chemistry/swelling time step, s, (1e-6, 100] and >= `dt_s`; default 0.1.
    pub chemistry_dt_s: f64,
    /// Layers through the thickness for light and chemistry, 2..=1000; default 40.
    pub chemistry_layers: u32,
    /// Thickness of the first (lit) layer of the graded grid, m, (0, thickness);
    /// default 1e-6.
    pub first_layer_m: f64,
    /// Newton residual tolerance, dimensionless, (0, 1e-2]; default 1e-9.
    pub newton_tolerance: f64,
    /// Newton iteration limit, 1..=1000; default 50.
    pub max_newton_iterations: u32,
    /// Least contact penalty stiffness of a contact point, N/m, (0, 1e9]; default 100
    /// (a 50 mg robot resting on four points sinks 1.2 µm).
    pub contact_stiffness_n_per_m: f64,
    /// Least contact penalty stiffness under a face per unit of its area, N/m³ (Pa of
    /// contact pressure per m of penetration), (0, 1e15]; default 6.4e8, at which a
    /// 0.5 mm gel sheet lying flat in air sinks 8 nm. Each corner of a face gets at least
    /// a quarter of k_A × area, so that a sheet cut into fewer, larger pieces rests on as
    /// stiff a floor; the default meets the per-point 100 N/m at the 0.42 × 1.5 mm limb
    /// pieces of the shipped walkers, where both bounds hold alike.
    pub contact_stiffness_n_per_m3: f64,
    /// Friction regularisation: a sticking point creeps at most at this speed, m/s,
    /// (0, 1]; default 1e-5 (1 % of a 1 mm/s gait).
    pub slip_speed_m_per_s: f64,
    /// Time discretisation of the mechanics: `auto` (default: BDF2, with each step on
    /// which the contacts pressing on a solid change cut into dt/4 of backward Euler,
    /// then dt/4 and dt/2 of BDF2), `bdf2` (second order; a step after a landing or a
    /// lift-off falls back to backward Euler whole) or `backward_euler` (first order).
    pub integrator: Integrator,
}

/// Time discretisation of the mechanics step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// The most accurate scheme for the cost: BDF2 whose landing and lift-off steps
    /// are cut into sub-steps (README, "Speed against error", for the walker's figures
    /// against `bdf2` and backward Euler).
    #[default]
    Auto,
    /// First order, the most dissipative.
    BackwardEuler,
    /// Second order while the pairs in contact stay the same.
    Bdf2,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            dt_s: 1e-3,
            chemistry_dt_s: 0.1,
            chemistry_layers: 40,
            first_layer_m: 1e-6,
            newton_tolerance: 1e-9,
            max_newton_iterations: 50,
            contact_stiffness_n_per_m: 100.0,
            contact_stiffness_n_per_m3: 6.4e8,
            slip_speed_m_per_s: 1e-5,
            integrator: Integrator::default(),
        }
    }
}

impl Solver {
    /// Check every value; `thickness_m` is the robot's, if valid.
    pub(crate) fn check(&self, c: &mut Checker, thickness_m: Option<f64>) {
        let dt_ok = c.range("dt_s", self.dt_s, DT_S);
        let chemistry = if dt_ok && self.dt_s > CHEMISTRY_DT_MIN_S {
            Range::closed(self.dt_s, CHEMISTRY_DT_MAX_S, "s").because("at least solver.dt_s")
        } else {
            Range::open_closed(CHEMISTRY_DT_MIN_S, CHEMISTRY_DT_MAX_S, "s")
        };
        c.range("chemistry_dt_s", self.chemistry_dt_s, chemistry);
        c.count("chemistry_layers", self.chemistry_layers, 2, 1000);
        let first_layer = match thickness_m {
            Some(h) => Range::open(0.0, h, "m").because("thinner than robot.thickness_m"),
            None => Range::positive("m"),
        };
        c.range("first_layer_m", self.first_layer_m, first_layer);
        c.range("newton_tolerance", self.newton_tolerance, NEWTON_TOLERANCE);
        c.count("max_newton_iterations", self.max_newton_iterations, 1, 1000);
        c.range(
            "contact_stiffness_n_per_m",
            self.contact_stiffness_n_per_m,
            CONTACT_STIFFNESS_N_PER_M,
        );
        c.range(
            "contact_stiffness_n_per_m3",
            self.contact_stiffness_n_per_m3,
            CONTACT_STIFFNESS_N_PER_M3,
        );
        c.range(
            "slip_speed_m_per_s",
            self.slip_speed_m_per_s,
            SLIP_SPEED_M_PER_S,
        );
    }
}
