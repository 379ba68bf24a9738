//! Drag-based fluid (DESIGN.md §4.6): per-piece quasi-steady drag, added mass, buoyancy
//! and an optional bubble, for a still Newtonian medium.
//!
//! Each piece is a flat plate, ℓ along x, b across (y), h thick (z). Drag per body axis k
//! is F_k = −(c_k v_k + q_k |v_k| v_k) with v the piece velocity in its own frame: a
//! low-Reynolds (Stokes) linear term plus a form-drag quadratic term. Every coefficient
//! is proportional to ℓ (or ℓ³ for rotations), so the totals of a limb do not depend on
//! how finely it is cut. The stepper treats all of it implicitly
//! ([`super::integrator`]).

use super::body::Body;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Drag coefficient of a flat plate broadside to the flow, aspect ratio ≈ 5 (Hoerner,
/// *Fluid-Dynamic Drag*, 1965, ch. 3: 1.17 for a square plate, 1.98 in 2-D).
const PLATE_NORMAL_DRAG_COEFFICIENT: f64 = 1.2;
/// Drag coefficient of the blunt side face (h × ℓ) of a plate moving edgewise, on that
/// face's area (Hoerner 1965 ch. 3, flat-faced rectangular sections ≈ 1). An estimate.
const PLATE_EDGE_DRAG_COEFFICIENT: f64 = 1.0;

/// A still, Newtonian fluid.
#[derive(Debug, Clone, PartialEq)]
pub struct Medium {
    /// Name for reports ("water", "custom").
    pub name: String,
    /// Density ρ_f, kg/m³.
    pub density_kg_per_m3: f64,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity_pa_s: f64,
}

impl Medium {
    /// Water at 20 °C and 1 atm: ρ = 998.21 kg/m³, μ = 1.0016 mPa·s (IAPWS-95 density;
    /// IAPWS 2008 viscosity formulation, as tabulated in the CRC Handbook).
    pub fn water_20c() -> Self {
        Medium {
            name: "water".into(),
            density_kg_per_m3: 998.21,
            viscosity_pa_s: 1.0016e-3,
        }
    }
}

/// Per-axis drag of one piece in its own frame (x tangential, y edgewise, z normal).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Drag {
    /// Linear force coefficients c_k, N·s/m.
    pub linear_n_s_per_m: Vector3<f64>,
    /// Quadratic force coefficients q_k, N·s²/m².
    pub quadratic_n_s2_per_m2: Vector3<f64>,
    /// Linear torque coefficients about the piece axes, N·m·s.
    pub angular_linear_n_m_s: Vector3<f64>,
    /// Quadratic torque coefficients about the piece axes, N·m·s².
    pub angular_quadratic_n_m_s2: Vector3<f64>,
}

/// Fluid coefficients of one piece at its current length.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PieceFluid {
    /// Drag.
    pub drag: Drag,
    /// Added mass along the piece axes, kg.
    pub added_mass_kg: Vector3<f64>,
    /// Added moment of inertia about the piece axes, kg·m².
    pub added_inertia_kg_m2: Vector3<f64>,
    /// Mass of the displaced fluid ρ_f V, kg (buoyancy −ρ_f V g).
    pub displaced_mass_kg: f64,
}

impl PieceFluid {
    /// Coefficients of a plate ℓ × b × h in `medium`:
    ///
    /// - linear (Stokes) drag of a disk of diameter b per width-length of strip, i.e. the
    ///   disk laws 16 μ a (broadside) and 32 μ a / 3 (edgewise, any in-plane direction),
    ///   a = b/2 (Happel & Brenner, *Low Reynolds Number Hydrodynamics*, 1965, §4.26),
    ///   times ℓ/b: c = (16/3 μ ℓ, 16/3 μ ℓ, 8 μ ℓ);
    /// - quadratic (form) drag ½ ρ C_D A: broadside on ℓ b, edgewise on the side faces
    ///   h ℓ; none along x (the end faces are shared with the neighbours);
    /// - rotational drag from integrating the translational laws over the piece with the
    ///   local velocity ω·r: about x, Σ over the width of the normal law, (c_z b²/12,
    ///   q_z b³/32); about y, over the length, (c_z ℓ²/12, q_z ℓ³/32); about z, the
    ///   isotropic in-plane linear law (c_y (ℓ² + b²)/12) and the edgewise quadratic one
    ///   over the length (q_y ℓ³/32);
    /// - added mass of a 2-D thin plate moving broadside, ρ π b²/4 per length (Newman,
    ///   *Marine Hydrodynamics*, 1977, §4.13), m_a = ρ π b² ℓ/4 along z, none in plane;
    ///   added inertia about x of the 2-D plate turning about its centre line,
    ///   ρ π b⁴ ℓ/128 (Newman §4.13, ρ π a⁴/8 with a = b/2), and about y the strip-theory
    ///   integral of the sectional added mass, m_a ℓ²/12.
    pub fn plate(medium: &Medium, length_m: f64, width_m: f64, thickness_m: f64) -> Self {
        let (l, b, h) = (length_m, width_m, thickness_m);
        let (rho, mu) = (medium.density_kg_per_m3, medium.viscosity_pa_s);
        let in_plane = 16.0 / 3.0 * mu * l;
        let normal = 8.0 * mu * l;
        let form = |cd: f64, area: f64| 0.5 * rho * cd * area;
        let q_edge = form(PLATE_EDGE_DRAG_COEFFICIENT, h * l);
        let q_normal = form(PLATE_NORMAL_DRAG_COEFFICIENT, l * b);
        let added = rho * PI * b * b * l / 4.0;
        PieceFluid {
            drag: Drag {
                linear_n_s_per_m: Vector3::new(in_plane, in_plane, normal),
                quadratic_n_s2_per_m2: Vector3::new(0.0, q_edge, q_normal),
                angular_linear_n_m_s: Vector3::new(
                    normal * b * b / 12.0,
                    normal * l * l / 12.0,
                    in_plane * (l * l + b * b) / 12.0,
                ),
                angular_quadratic_n_m_s2: Vector3::new(
                    q_normal * b.powi(3) / 32.0,
                    q_normal * l.powi(3) / 32.0,
                    q_edge * l.powi(3) / 32.0,
                ),
            },
            added_mass_kg: Vector3::new(0.0, 0.0, added),
            added_inertia_kg_m2: Vector3::new(
                rho * PI * b.powi(4) * l / 128.0,
                added * l * l / 12.0,
                0.0,
            ),
            displaced_mass_kg: rho * l * b * h,
        }
    }
}

/// A gas bubble stuck to one piece: a constant lift −ρ_f V_b g at a point of it
/// (thesis §5.4: ≈ 0.5 µL, ≈ 5 µN, applied at the swimmer's centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bubble {
    /// Piece the bubble sits on.
    pub segment: usize,
    /// Point of attachment in the piece frame, m.
    pub offset_m: Vector3<f64>,
    /// Mass of the fluid the bubble displaces ρ_f V_b, kg (its own mass is neglected).
    pub displaced_mass_kg: f64,
}

impl Bubble {
    /// A bubble of `volume_m3` in `medium`.
    pub fn new(medium: &Medium, volume_m3: f64, segment: usize, offset_m: Vector3<f64>) -> Self {
        Bubble {
            segment,
            offset_m,
            displaced_mass_kg: medium.density_kg_per_m3 * volume_m3,
        }
    }
}

/// Everything the stepper needs of the fluid, for the current piece lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidLoads {
    /// The medium.
    pub medium: Medium,
    /// Per-piece coefficients (index = piece).
    pub pieces: Vec<PieceFluid>,
    /// Optional bubble.
    pub bubble: Option<Bubble>,
}

impl FluidLoads {
    /// Coefficients of every piece of `body` at the lengths `length_m` (m).
    pub fn new(medium: Medium, bubble: Option<Bubble>, body: &Body, length_m: &[f64]) -> Self {
        let mut loads = FluidLoads {
            medium,
            pieces: Vec::new(),
            bubble,
        };
        loads.set_lengths(body, length_m);
        loads
    }

    /// Recompute the coefficients after the piece lengths changed (cheap: O(pieces)).
    pub fn set_lengths(&mut self, body: &Body, length_m: &[f64]) {
        self.pieces = body
            .segments
            .iter()
            .zip(length_m)
            .map(|(s, l)| {
                let mut piece = PieceFluid::plate(&self.medium, *l, s.width_m, s.thickness_m);
                // A gel that deswells under light expels the water it loses: its mass falls
                // by ρ_w ΔV with its volume, so its net weight (m − ρ_f V) g stays that of the
                // reference sheet. The body keeps its reference mass, so the buoyancy keeps
                // the reference volume too (exact in water; otherwise a sheet that shrank by
                // 0.3 % would lose ≈ 2.4 µN of a swimmer's buoyancy, half its bubble).
                piece.displaced_mass_kg =
                    self.medium.density_kg_per_m3 * s.length_m * s.width_m * s.thickness_m;
                piece
            })
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_microlitre_bubble_lifts_about_five_micronewtons() {
        // Thesis §5.4: "~0.5 µL ... net upward force of ~5 µN".
        let bubble = Bubble::new(&Medium::water_20c(), 0.5e-9, 0, Vector3::zeros());
        let lift = bubble.displaced_mass_kg * crate::model::constants::STANDARD_GRAVITY_M_PER_S2;
        // ρ g V = 998.21 × 9.80665 × 5e-10 = 4.894 µN; the thesis quotes one digit.
        assert!((lift - 4.894e-6).abs() < 1e-9, "{lift}");
    }

    #[test]
    fn coefficients_add_up_along_a_limb() {
        // Two half pieces carry the translational drag and added mass of one whole piece;
        // rotational terms are the within-piece O(ℓ³) remainder.
        let water = Medium::water_20c();
        let whole = PieceFluid::plate(&water, 2e-3, 5e-3, 5e-4);
        let half = PieceFluid::plate(&water, 1e-3, 5e-3, 5e-4);
        let rel = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() / b.norm();
        assert!(
            rel(
                2.0 * half.drag.linear_n_s_per_m,
                whole.drag.linear_n_s_per_m
            ) < 1e-15
        );
        assert!(
            rel(
                2.0 * half.drag.quadratic_n_s2_per_m2,
                whole.drag.quadratic_n_s2_per_m2
            ) < 1e-15
        );
        assert!(rel(2.0 * half.added_mass_kg, whole.added_mass_kg) < 1e-15);
        // Added mass is 5–15 × the body mass for a 5 mm × 0.5 mm sheet (DESIGN.md §4.6).
        let ratio = whole.added_mass_kg.z / (1010.0 * 2e-3 * 5e-3 * 5e-4);
        assert!((5.0..15.0).contains(&ratio), "{ratio}");
    }
}
