//! Squeeze-film (lubrication) resistance of the water between a gel piece and a solid it
//! lies on: the Reynolds equation for a face closing on or opening from the solid at ḣ.
//! It is what keeps a flat wet sheet on the floor (Stefan adhesion): lifting it needs
//! water to flow into a micron gap, while an arch resting on its tips (edge contacts that
//! pivot) feels almost nothing — the asymmetry behind the thesis's "flat sheet does not
//! respond" (§4.3.3).
//!
//! A piece stands for a stretch of a limb, so its film is part of the limb's one film
//! ([`FilmProfile`], [`film_share`]): the gap along the piece's axis s is the limb's own
//! surface, h(s) = h_c + α s + ½ κ_n (s² − L²/4) (the arc through the joints bulges by
//! κL²/8 off the chord), continued along the limb past the piece's ends, and across the
//! width it rises linearly where the face is rolled about its axis (an arm tip as the
//! walker rocks); the width-mean pressure solves the Reynolds equation along the limb
//! with the flow across the width as a leak; each piece takes the share that acts on it. So the pieces add up to the limb's
//! film however finely it is cut. For a rectangle at a uniform gap the exact solution of
//! ∇²p = 12 μ ḣ/h³ is F = β(W/L) μ L W³ ḣ/h³ (W ≤ L, β(λ) = 1 − (192/π⁵) λ Σ_{n odd}
//! tanh(nπ/(2λ))/n⁵, 1 for a long strip, 0.4217 for a square); the leak is within
//! 12.3 % of it (tested). The film used to be a flat plate per piece at the gap of its
//! centre with p = 0 at the piece's own edges: on the lit walker's limb tips its
//! dissipation fell by half with every doubling of the pieces (7.9, 4.9, 2.4, 1.1 nJ over
//! 60 s at 3, 6, 12, 24 per limb), since a tip piece landing edge-on took its chord's
//! slope, off the limb's by κL/2, and the cuts between pieces drained a flat limb's film.
//!
//! A face sliding over the film at v shears it: the Couette traction μ v/h, summed over
//! the wetted face ([`FilmShare::shear_n_s_per_m`]). Under a few microns of water it is
//! what resists a piece that floats on its film without touching, (δ/h) times the drag
//! of open water with δ = √(ν/ω) the boundary layer (≈ 0.5 mm at the walkers' 0.7 Hz).
//! The shear of the pressure-driven flow (h/2 ∂p/∂s, the squeeze term's) is left out.

use super::body::Chains;
use super::integrator::Configuration;
use nalgebra::Vector3;

/// Smallest film thickness, m: the roughness of gel and glass. Below it the film does not
/// thin further (contact). The outcome is insensitive to it: at 10 µm a flat 7.5 mm sheet
/// still needs ~10³ N·s/m to lift, so it stays put under µN loads.
pub const MIN_FILM_M: f64 = 1e-6;

/// The gap under a piece's face toward a solid along the piece's axis s (module docs):
/// h(s) = h_c + α s + ½ κ_n (s² − L²/4) over the piece, s ∈ [−L/2, L/2], continued over
/// the limb beyond its ends as far as `reach_m` (the limb's length past each end) or to
/// where an arch turns away from the solid. Where the gap exceeds `drained_above_m` the
/// film counts as drained (p = 0, [`FilmProfile::domain`]): contact detection finds the pieces only that far from
/// the solid, so a piece beyond it, which cannot carry its share, must not have one, and a
/// long piece must not carry the share of a part of the limb beyond it either (that would
/// make coarse pieces hold a wider film than fine ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmProfile {
    /// Gap at the face centre, m.
    pub centre_gap_m: f64,
    /// dh/ds of the chord: the solid's normal along the piece's axis.
    pub slope: f64,
    /// d²h/ds² of the limb's surface, 1/m: the solid's normal along the rate at which the
    /// limb's axis turns (negative for an arch standing on the solid).
    pub curvature_per_m: f64,
    /// Length of the limb past the piece's −s and +s ends, m.
    pub reach_m: (f64, f64),
    /// Half the rise of the gap across the face's width, m: |∂h/∂y| W/2, with ∂h/∂y the
    /// solid's normal along the piece's width axis (the face rolled about its own axis).
    pub half_roll_m: f64,
    /// Gap above which the film counts as drained, m.
    pub drained_above_m: f64,
}

impl FilmProfile {
    /// The profile under `piece` (at `config`, pieces `lengths_m` long, its face
    /// `width_m` wide and `thickness_m` thick) toward a solid whose surface passes through
    /// `surface_m` with outward unit `normal`, along the body's `chains`, drained above
    /// `drained_above_m`; the limb's curvature is read from how its axis turns between the
    /// piece's chain neighbours.
    pub fn of_piece(
        piece: usize,
        config: &Configuration,
        lengths_m: &[f64],
        (width_m, thickness_m): (f64, f64),
        chains: &Chains,
        (normal, surface_m): (&Vector3<f64>, &Vector3<f64>),
        drained_above_m: f64,
    ) -> Self {
        let axis = |i: usize| config.orientation[i] * Vector3::x();
        let face_normal = config.orientation[piece] * Vector3::z();
        // The gap at the face centre: the centre's height along the normal less the
        // half-thickness of the face toward the solid.
        let centre_gap_m = normal.dot(&(config.position_m[piece] - surface_m))
            - 0.5 * thickness_m * normal.dot(&face_normal).abs();
        let (before, after) = chains.neighbours[piece];
        let (start, end, spacing) = match (before, after) {
            (Some(b), Some(a)) => (
                b,
                a,
                0.5 * lengths_m[b] + lengths_m[piece] + 0.5 * lengths_m[a],
            ),
            (Some(b), None) => (b, piece, 0.5 * (lengths_m[b] + lengths_m[piece])),
            (None, Some(a)) => (piece, a, 0.5 * (lengths_m[piece] + lengths_m[a])),
            (None, None) => (piece, piece, 1.0),
        };
        let width_axis = config.orientation[piece] * Vector3::y();
        FilmProfile {
            centre_gap_m,
            slope: normal.dot(&axis(piece)),
            curvature_per_m: normal.dot(&(axis(end) - axis(start))) / spacing,
            reach_m: chains.reach_m[piece],
            half_roll_m: 0.5 * width_m * normal.dot(&width_axis).abs(),
            drained_above_m,
        }
    }

    /// The gap on the face's centre line, unclamped.
    fn centre_line_m(&self, s: f64, length_m: f64) -> f64 {
        self.centre_gap_m
            + self.slope * s
            + 0.5 * self.curvature_per_m * (s * s - 0.25 * length_m * length_m)
    }

    fn gap_m(&self, s: f64, length_m: f64) -> f64 {
        self.centre_line_m(s, length_m).max(MIN_FILM_M)
    }

    /// The gap at the face's low edge across the width at s, at least [`MIN_FILM_M`].
    fn low_edge_m(&self, s: f64, length_m: f64) -> f64 {
        (self.centre_line_m(s, length_m) - self.half_roll_m).max(MIN_FILM_M)
    }

    /// The gap across the width at s, linear from its low edge to its high edge (each at
    /// least [`MIN_FILM_M`]), as its mean h̄ and half-spread δ = (h₂ − h₁)/(h₂ + h₁).
    fn across(&self, s: f64, length_m: f64) -> (f64, f64) {
        let low = self.low_edge_m(s, length_m);
        let high = (self.centre_line_m(s, length_m) + self.half_roll_m).max(MIN_FILM_M);
        (0.5 * (low + high), (high - low) / (high + low))
    }

    /// The mean of h³ across the width at s, h̄³(1 + δ²): what carries the flow along s.
    fn flow_cube_m3(&self, s: f64, length_m: f64) -> f64 {
        let (mean, spread) = self.across(s, length_m);
        mean.powi(3) * (1.0 + spread * spread)
    }

    /// The mean of 1/h across the width at s, (1/h̄)·artanh(δ)/δ
    /// ([`inverse_gap_factor`]): what the shear of a face sliding over the film takes.
    fn mean_inverse_gap_per_m(&self, s: f64, length_m: f64) -> f64 {
        let (mean, spread) = self.across(s, length_m);
        inverse_gap_factor(spread) / mean
    }

    /// The cube of the uniform gap that leaks across the width at s as this one does,
    /// h̄³/S(δ) ([`leak_factor`]).
    fn leak_cube_m3(&self, s: f64, length_m: f64) -> f64 {
        let (mean, spread) = self.across(s, length_m);
        mean.powi(3) / leak_factor(spread)
    }

    /// Where the gap is least on [lo, hi]: the vertex of a valley inside it, else the
    /// lower end.
    fn lowest_s(&self, length_m: f64, lo: f64, hi: f64) -> f64 {
        let c = self.curvature_per_m;
        match (c > 0.0).then(|| -self.slope / c) {
            Some(v) if v > lo && v < hi => v,
            _ if self.gap_m(lo, length_m) < self.gap_m(hi, length_m) => lo,
            _ => hi,
        }
    }

    /// The film's extent along s, or `None` where the piece lies wholly in drained water:
    /// the wetted stretch (gap at most `drained_above_m`) around the piece's lowest point,
    /// within the limb's ends and short of the crest of an arch beyond the piece (past it
    /// the surface turns back toward the solid, a part of the limb this continuation no
    /// longer describes).
    fn domain(&self, length_m: f64) -> Option<(f64, f64)> {
        let half = 0.5 * length_m;
        // The centre line is wet where the face's low edge is.
        let drained = self.drained_above_m + self.half_roll_m;
        let (mut lo, mut hi) = (-half - self.reach_m.0, half + self.reach_m.1);
        let c2 = 0.5 * self.curvature_per_m;
        if c2 < 0.0 {
            let crest = -self.slope / self.curvature_per_m;
            if crest > half {
                hi = hi.min(crest);
            } else if crest < -half {
                lo = lo.max(crest);
            }
        }
        let lowest = self.lowest_s(length_m, -half, half);
        if self.gap_m(lowest, length_m) > drained {
            return None;
        }
        // Where h(s) = c₀ + c₁ s + c₂ s² reaches the drained gap on either side.
        let (c1, c0) = (self.slope, self.centre_gap_m - c2 * half * half - drained);
        let crossings: Vec<f64> = if c2.abs() * half * half < 1e-9 * drained {
            if c1 != 0.0 {
                vec![-c0 / c1]
            } else {
                Vec::new()
            }
        } else {
            let disc = c1 * c1 - 4.0 * c2 * c0;
            if disc < 0.0 {
                Vec::new()
            } else {
                let root = disc.sqrt();
                vec![(-c1 - root) / (2.0 * c2), (-c1 + root) / (2.0 * c2)]
            }
        };
        for x in crossings {
            if x > lowest {
                hi = hi.min(x);
            } else if x < lowest {
                lo = lo.max(x);
            }
        }
        Some((lo, hi))
    }
}

/// Cells of the film's grid: the first where the face comes closest is a tenth of the
/// distance over which the gap doubles there, each next one [`CELL_GROWTH`] times wider,
/// none wider than the domain over [`MIN_CELLS`] or an eighth of the width (the leak's
/// boundary layer at a domain end is W/√12 wide).
const CELL_GROWTH: f64 = 1.15;
const MIN_CELLS: f64 = 40.0;

/// Node positions over [lo, hi], graded toward where the gap is least.
fn film_grid(profile: &FilmProfile, length_m: f64, width_m: f64, lo: f64, hi: f64) -> Vec<f64> {
    let c = profile.curvature_per_m;
    let s0 = profile.lowest_s(length_m, lo, hi);
    let h0 = profile.low_edge_m(s0, length_m);
    let rise = (profile.slope + c * s0).abs() + (c.abs() * h0).sqrt();
    let widest = ((hi - lo) / MIN_CELLS).min(0.125 * width_m);
    let first = (0.1 * h0 / rise.max(f64::MIN_POSITIVE)).min(widest);
    let side = |end: f64| {
        let span = (end - s0).abs();
        let mut nodes = Vec::new();
        let (mut at, mut width) = (0.0, first);
        while at + 0.5 * width < span {
            at += width;
            nodes.push(s0 + (end - s0).signum() * at.min(span));
            width = (width * CELL_GROWTH).min(widest);
        }
        if span > 0.0 {
            nodes.pop();
            nodes.push(end);
        }
        nodes
    };
    let mut grid: Vec<f64> = side(lo).into_iter().rev().collect();
    grid.push(s0);
    grid.extend(side(hi));
    grid
}

/// A piece's share of a film: its damping, where along the piece it acts, and the
/// film's resistance to the face sliding over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmShare {
    /// Damping, N·s/m (F = c ḣ for the face approaching as a whole).
    pub damping_n_s_per_m: f64,
    /// Centre of the film's pressure on the piece, along its axis from its centre, m.
    pub centre_m: f64,
    /// Shear damping, N·s/m: F = c_t v for the face sliding at v over the film, the
    /// Couette traction μ v/h over the wetted face, c_t = μ ∫∫ dA/h.
    pub shear_n_s_per_m: f64,
}

impl FilmShare {
    /// How the share is split over contact points at axial positions `along_m` (the
    /// piece frame's x), each weight ≥ 0, summing to 1: equal, tilted linearly toward
    /// the centre of pressure (exactly onto it while no weight turns negative).
    pub fn point_weights(&self, along_m: &[f64]) -> Vec<f64> {
        let m = along_m.len() as f64;
        let mean = along_m.iter().sum::<f64>() / m;
        let spread: f64 = along_m.iter().map(|s| (s - mean).powi(2)).sum();
        let tilt = if spread > 0.0 {
            (self.centre_m - mean) / spread
        } else {
            0.0
        };
        let raw: Vec<f64> = along_m
            .iter()
            .map(|s| (1.0 / m + tilt * (s - mean)).max(0.0))
            .collect();
        let total: f64 = raw.iter().sum();
        raw.iter().map(|w| w / total).collect()
    }
}

/// Below this spread δ the rolled-face factors take their series to δ⁶, exact to rounding
/// there (next term < 1e-16); above it their closed forms, whose cancellation is then
/// still small.
const SERIES_BELOW_SPREAD: f64 = 0.01;

/// S(δ) = 3(artanh δ − δ)/δ³ = Σₖ 3δ²ᵏ/(2k + 3): how much more a gap rising linearly
/// across the width from h̄(1 − δ) to h̄(1 + δ) resists the flow out across it than a
/// uniform h̄. The across-width problem (h³p′)′ = 12 μ ḣ, p = 0 at both edges, has
/// ∫p dy = −12 μ ḣ (I₂ − I₁²/I₀) with I_k = ∫ y^k h⁻³ dy, which is −μ ḣ W³ S(δ)/h̄³
/// (1 for δ = 0, the uniform gap's μ W³ ḣ/h³; it grows as ln(1/(1 − δ)) as the low edge
/// closes). Series below [`SERIES_BELOW_SPREAD`].
fn leak_factor(spread: f64) -> f64 {
    if spread < SERIES_BELOW_SPREAD {
        let d2 = spread * spread;
        1.0 + d2 * (0.6 + d2 * (3.0 / 7.0 + d2 / 3.0))
    } else {
        3.0 * (spread.atanh() - spread) / spread.powi(3)
    }
}

/// (1/W) ∫ h̄/h dy = artanh(δ)/δ = Σₖ δ²ᵏ/(2k + 1) for a gap rising linearly across the
/// width from h̄(1 − δ) to h̄(1 + δ): how much more a rolled face's film shears than at
/// a uniform h̄ (it grows as ½ ln(1/(1 − δ)) as the low edge closes). Series below
/// [`SERIES_BELOW_SPREAD`].
fn inverse_gap_factor(spread: f64) -> f64 {
    if spread < SERIES_BELOW_SPREAD {
        let d2 = spread * spread;
        1.0 + d2 * (1.0 / 3.0 + d2 * (0.2 + d2 / 7.0))
    } else {
        spread.atanh() / spread
    }
}

/// The share of the film under a piece `length_m` long (along its axis) and `width_m`
/// wide whose gap follows `profile`.
///
/// The width-mean pressure p of the film over the whole [`FilmProfile::domain`] solves the
/// Reynolds equation along the axis with the flow across the width as a leak,
/// (W h³ p′)′/(12 μ) − h³ p/(μ W) = W ḣ (for a face rolled across its width, the mean
/// of h³ along and the gap that leaks alike across),
/// p = 0 at the domain's ends (the limb's, or
/// where the film is drained): a long strip
/// across (each slice drains sideways as μ W³ ḣ/h³ per length) or along (W ≫ L: the
/// one-dimensional problem) in its limits, and for a uniform gap
/// μ L W³ ḣ/h³ (1 − tanh(kL/2)/(kL/2)), k = √12/W, at most 12.3 % above the rectangle's series
/// (module docs; worst at L/W ≈ 0.46). The piece's damping is
/// its share −W ∫ p ds over its own extent, so the pieces along a limb add up to the
/// limb's film however finely it is cut. Solved by finite volumes on [`film_grid`]; the
/// shear damping μ W ∫ ⟨1/h⟩ ds by trapezoids on the same nodes over the piece's own
/// wetted extent.
pub fn film_share(
    viscosity_pa_s: f64,
    length_m: f64,
    width_m: f64,
    profile: &FilmProfile,
) -> FilmShare {
    let Some((lo, hi)) = profile.domain(length_m) else {
        return FilmShare {
            damping_n_s_per_m: 0.0,
            centre_m: 0.0,
            shear_n_s_per_m: 0.0,
        };
    };
    let s = film_grid(profile, length_m, width_m, lo, hi);
    let n = s.len();
    // Per unit ḣ and in units of μ: the flux coefficient W h³/(12 Δ) of each cell face,
    // and for the interior nodes 1..n−1 (p = 0 at both ends) the leak h³/W and the source
    // W over their control volumes (h³ the flow and leak cubes of a rolled face).
    let face: Vec<f64> = s
        .windows(2)
        .map(|c| {
            width_m * profile.flow_cube_m3(0.5 * (c[0] + c[1]), length_m) / (12.0 * (c[1] - c[0]))
        })
        .collect();
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        let volume = 0.5 * (s[i + 1] - s[i - 1]);
        diag[i] =
            -(face[i - 1] + face[i]) - profile.leak_cube_m3(s[i], length_m) / width_m * volume;
        rhs[i] = width_m * volume;
    }
    let (lower, upper) = (|i: usize| face[i - 1], |i: usize| face[i]);
    // Thomas algorithm over the interior nodes.
    for i in 2..n - 1 {
        let m = lower(i) / diag[i - 1];
        diag[i] -= m * upper(i - 1);
        rhs[i] -= m * rhs[i - 1];
    }
    let mut p = vec![0.0; n];
    for i in (1..n - 1).rev() {
        p[i] = (rhs[i] - upper(i) * p[i + 1]) / diag[i];
    }
    // −W ∫ p ds and W ∫ ⟨1/h⟩ ds over the piece, trapezoids clipped to [−L/2, L/2].
    let (a, b) = (-0.5 * length_m, 0.5 * length_m);
    let (mut share, mut moment, mut shear) = (0.0, 0.0, 0.0);
    // ⟨1/h⟩ at the end of the last cell taken, which starts the next one.
    let mut carried: Option<(f64, f64)> = None;
    for i in 0..n - 1 {
        let (x0, x1) = (s[i].max(a), s[i + 1].min(b));
        if x1 <= x0 {
            continue;
        }
        let g0 = match carried {
            Some((x, g)) if x == x0 => g,
            _ => profile.mean_inverse_gap_per_m(x0, length_m),
        };
        let g1 = profile.mean_inverse_gap_per_m(x1, length_m);
        carried = Some((x1, g1));
        shear += 0.5 * (g0 + g1) * (x1 - x0);
        let at = |x: f64| p[i] + (p[i + 1] - p[i]) * (x - s[i]) / (s[i + 1] - s[i]);
        let p0 = if x0 == s[i] { p[i] } else { at(x0) };
        let p1 = if x1 == s[i + 1] { p[i + 1] } else { at(x1) };
        share += 0.5 * (p0 + p1) * (x1 - x0);
        // ∫ p s ds of the linear piece.
        moment += (x1 - x0) * (p0 * (2.0 * x0 + x1) + p1 * (x0 + 2.0 * x1)) / 6.0;
    }
    FilmShare {
        damping_n_s_per_m: -viscosity_pa_s * width_m * share,
        centre_m: if share != 0.0 { moment / share } else { 0.0 },
        shear_n_s_per_m: viscosity_pa_s * width_m * shear,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The exact film of a rectangle `length_m` × `width_m` at a uniform gap `gap_m`
    /// (module docs), N·s/m: the reference the leak is checked against.
    fn face_damping_n_s_per_m(viscosity_pa_s: f64, length_m: f64, width_m: f64, gap_m: f64) -> f64 {
        let (long, short) = if length_m >= width_m {
            (length_m, width_m)
        } else {
            (width_m, length_m)
        };
        let h = gap_m.max(MIN_FILM_M);
        shape_factor(short / long) * viscosity_pa_s * long * short.powi(3) / h.powi(3)
    }

    /// β(λ) of a rectangle with sides in the ratio λ ≤ 1 (module docs).
    fn shape_factor(lambda: f64) -> f64 {
        // Odd n up to 15: the truncated tail is below 1e-6 of β.
        let series: f64 = (1..=15)
            .step_by(2)
            .map(|n| {
                let n = f64::from(n);
                (n * PI / (2.0 * lambda)).tanh() / n.powi(5)
            })
            .sum();
        1.0 - 192.0 / PI.powi(5) * lambda * series
    }

    /// The shape factor tends to 1 for a long strip (as 1 − 0.63 W/L) and is 0.42173 for a
    /// square, the value of the converged series.
    #[test]
    fn shape_factor_limits() {
        let strip = face_damping_n_s_per_m(1.0, 1e3, 1.0, 1.0);
        assert!((strip / 1e3 - 1.0).abs() < 1e-3);
        let square = face_damping_n_s_per_m(1.0, 1.0, 1.0, 1.0);
        assert!((square - 0.42173).abs() < 1e-5, "{square}");
    }

    /// A flat face tilted by `slope` along its axis whose film ends with it.
    fn isolated_face(centre_gap_m: f64, slope: f64) -> FilmProfile {
        FilmProfile {
            centre_gap_m,
            slope,
            curvature_per_m: 0.0,
            reach_m: (0.0, 0.0),
            half_roll_m: 0.0,
            drained_above_m: f64::INFINITY,
        }
    }

    /// Damping grows as h⁻³ and saturates at the roughness.
    #[test]
    fn inverse_cube_with_floor() {
        let level = |h: f64| film_share(1e-3, 2e-3, 1e-3, &isolated_face(h, 0.0)).damping_n_s_per_m;
        assert!((level(1e-5) / level(2e-5) - 8.0).abs() < 1e-12);
        assert_eq!(level(-1e-6), level(MIN_FILM_M));
    }

    /// A uniform gap under a face that ends the film: the closed form of the leaky
    /// strip (to the grid's second-order error, ≈ 1e-3 at 40 cells), close to the
    /// rectangle's series, and the series itself in both strip limits.
    #[test]
    fn a_level_face_is_nearly_the_rectangle() {
        let (mu, h) = (1e-3, 3e-6);
        for (length, width) in [
            (0.42e-3, 1.5e-3),
            (2.5e-3, 2.5e-3),
            (15e-3, 1.5e-3),
            (0.05e-3, 50e-3),
        ] {
            let c = film_share(mu, length, width, &isolated_face(h, 0.0)).damping_n_s_per_m;
            let half_kl = 12f64.sqrt() / width * length / 2.0;
            let closed = mu * length * width.powi(3) / h.powi(3) * (1.0 - half_kl.tanh() / half_kl);
            assert!(
                (c / closed - 1.0).abs() < 2e-3,
                "{length} x {width}: {c} vs {closed}"
            );
            // The width-mean leak overestimates the series by at most 12.3 % (at L/W ≈
            // 0.46, over L/W from 0.01 to 100), and by 1.4 % or less past L/W = 40 or
            // below L/W = 0.025, the two strip limits.
            let series = face_damping_n_s_per_m(mu, length, width, h);
            let bound = if (length / width - 1.0).abs() < 0.9 {
                0.124
            } else {
                0.015
            };
            assert!(
                (c / series - 1.0).abs() < bound,
                "{length} x {width}: {c} vs {series}"
            );
        }
    }

    /// G(r) of a wedge whose gap rises from h₀ to r h₀: the one-dimensional Reynolds
    /// problem over it has the film 12 μ W G(r)/α³ per its extent W across (α the slope),
    /// from I_k = ∫ x^k/h³ dx in h = h₀ + αx: G = a₂ − a₁²/a₀, a₀ = ½(1 − r⁻²),
    /// a₁ = (1 − r⁻¹) − a₀, a₂ = ln r − 2(1 − r⁻¹) + a₀.
    fn wedge_g(r: f64) -> f64 {
        let a0 = 0.5 * (1.0 - r.powi(-2));
        let a1 = (1.0 - 1.0 / r) - a0;
        let a2 = r.ln() - 2.0 * (1.0 - 1.0 / r) + a0;
        a2 - a1 * a1 / a0
    }

    /// A face tilted by α along its axis with its low edge at h₀ (a wedge, long across):
    /// the closed form of the one-dimensional Reynolds problem ([`wedge_g`]).
    #[test]
    fn a_tilted_face_is_the_wedge() {
        let (mu, length, width, h0, alpha) = (1e-3, 0.4e-3, 1.0, 1e-6, 0.2);
        let wedge = isolated_face(h0 + 0.5 * alpha * length, alpha);
        let c = film_share(mu, length, width, &wedge).damping_n_s_per_m;
        let r = 1.0 + alpha * length / h0;
        let closed = 12.0 * mu * width * wedge_g(r) / alpha.powi(3);
        // Across-width drainage of a 1 m wide face is negligible (its leak is h²/W² ≈
        // 1e-8 of the flux along); the graded grid's error is ≈ 1e-3.
        assert!((c / closed - 1.0).abs() < 2e-3, "{c} vs {closed}");
    }

    /// Low and high edge gaps of the rolled faces the tests take, m: a wedge of ratio 9,
    /// one barely rolled (ratio 1.025, where the log forms cancel most) and one steep.
    const ROLLED_EDGES_M: [(f64, f64); 3] = [(1e-6, 9e-6), (2e-6, 2.05e-6), (1e-6, 400e-6)];

    /// A level face whose gap rises across its width from `low` to `high`, m.
    fn rolled_face(low: f64, high: f64) -> FilmProfile {
        FilmProfile {
            half_roll_m: 0.5 * (high - low),
            ..isolated_face(0.5 * (low + high), 0.0)
        }
    }

    /// A rolled-face factor is exactly 1 unrolled, and its series and closed form meet at
    /// the switch to the rounding of the closed form there (≈ ε/δ² ≈ 1e-12).
    fn assert_series_meets_closed_form(factor: fn(f64) -> f64) {
        assert_eq!(factor(0.0), 1.0);
        let below = factor(SERIES_BELOW_SPREAD - 1e-12);
        let above = factor(SERIES_BELOW_SPREAD);
        assert!((below / above - 1.0).abs() < 1e-11, "{below} vs {above}");
    }

    /// A long face rolled about its axis, its gap rising across the width from h₁ to h₂:
    /// each slice drains sideways as the across-width wedge, 12 μ G(h₂/h₁)/β³ per length
    /// (β = (h₂ − h₁)/W), which the leak's S(δ) reproduces (the two closed forms agree to
    /// rounding: one sums I_k in logarithms, the other is 3(artanh δ − δ)/δ³); the film
    /// of the leaky strip along it, with its ends drained, is that less the ends'
    /// boundary layers, μ L W³ S/h̄³ (1 − tanh(kL/2)/(kL/2)) with
    /// k² = 12/(W² S (1 + δ²)).
    #[test]
    fn a_rolled_face_drains_as_the_wedge_across() {
        let (mu, length, width) = (1e-3, 30e-3, 1.5e-3);
        for (low, high) in ROLLED_EDGES_M {
            let mean = 0.5 * (low + high);
            let spread = (high - low) / (high + low);
            let slope = (high - low) / width;
            let per_length = 12.0 * mu * wedge_g(high / low) / slope.powi(3);
            let leak = mu * width.powi(3) * leak_factor(spread) / mean.powi(3);
            // The log form loses ≈ ε/(r − 1)³ of itself to cancellation (ε the rounding,
            // r = h₂/h₁): 2e-11 in the middle case (r = 1.025), 1e-7 at r − 1 ≈ 1.3e-3.
            assert!(
                (per_length / leak - 1.0).abs() < 1e-7,
                "{per_length} vs {leak}"
            );
            let c = film_share(mu, length, width, &rolled_face(low, high)).damping_n_s_per_m;
            let k = (12.0 / (width * width * leak_factor(spread) * (1.0 + spread * spread))).sqrt();
            let half_kl = 0.5 * k * length;
            let closed = leak * length * (1.0 - half_kl.tanh() / half_kl);
            // The graded grid's second-order error, ≈ 1e-3 as for the level face.
            assert!(
                (c / closed - 1.0).abs() < 2e-3,
                "{low} to {high}: {c} vs {closed}"
            );
        }
        assert_series_meets_closed_form(leak_factor);
    }

    /// A face sliding over its film shears it as Couette flow, μ ∫∫ dA/h: exactly μLW/h at
    /// a uniform gap, the logarithm of a linear gap across a rolled face or along a
    /// tilted one, and the same at the roughness once the face touches.
    #[test]
    fn a_face_sliding_over_its_film_shears_it_as_couette() {
        let (mu, length, width) = (1e-3, 0.5e-3, 1.5e-3);
        let shear = |p: &FilmProfile| film_share(mu, length, width, p).shear_n_s_per_m;
        for h in [1e-6, 5e-6, 1e-4] {
            let c = shear(&isolated_face(h, 0.0));
            // A constant on the grid: trapezoids are exact, the sum rounds.
            assert!(
                (c * h / (mu * length * width) - 1.0).abs() < 1e-12,
                "{h}: {c}"
            );
        }
        assert_eq!(
            shear(&isolated_face(-1e-6, 0.0)),
            shear(&isolated_face(MIN_FILM_M, 0.0))
        );
        let log_mean = |low: f64, high: f64| (high / low).ln() / (high - low);
        for (low, high) in ROLLED_EDGES_M {
            let closed = mu * length * width * log_mean(low, high);
            // artanh(δ)/δ against the logarithm: rounding of ln(1 + (r − 1)) ≈ ε/(r − 1),
            // 1e-14 at r = 1.025.
            let c = shear(&rolled_face(low, high));
            assert!(
                (c / closed - 1.0).abs() < 1e-12,
                "{low} to {high}: {c} vs {closed}"
            );
            let tilted = isolated_face(0.5 * (low + high), (high - low) / length);
            let closed = mu * width * length * log_mean(low, high);
            let c = shear(&tilted);
            // Trapezoids of 1/h on the graded grid: (Δh/h)²/12 per cell, the gap changing
            // by a tenth over the first cell and by ≈ 0.15 once the cells have grown
            // (each 1.15× the last): ≈ 2e-3.
            assert!(
                (c / closed - 1.0).abs() < 3e-3,
                "tilted {low} to {high}: {c} vs {closed}"
            );
        }
        assert_series_meets_closed_form(inverse_gap_factor);
    }

    /// The film under a curved limb landing on its tip is the same however finely the limb
    /// is cut: each piece near the solid takes its share of the limb's one film.
    #[test]
    fn the_tip_film_of_an_arc_does_not_depend_on_the_pieces() {
        // A 2.5 mm arch limb, curvature 85 1/m, tip tangent 0.25 rad to the floor, tip edge
        // at 1 µm, cut into n equal pieces; piece k counted from the tip.
        let (limb, kappa, tip_slope, h0) = (2.5e-3, 85.0, 0.25, 1e-6);
        // Drained 0.15 mm off the floor (the walker's prediction distance): the film then
        // ends inside some pieces, which must still add up.
        let drained_above_m = 0.15e-3;
        let film = |n: usize| -> (f64, f64) {
            let len = limb / n as f64;
            (0..n)
                .map(|k| {
                    // Distance from the tip to the piece's centre; its chord's slope and
                    // centre gap on the arc h(u) = h₀ + α u − ½ κ u².
                    let u = (k as f64 + 0.5) * len;
                    let profile = FilmProfile {
                        centre_gap_m: h0 + tip_slope * u
                            - 0.5 * kappa * u * u
                            - kappa * len * len / 8.0,
                        // s runs toward the tip: dh/ds = −dh/du at the centre.
                        slope: -(tip_slope - kappa * u),
                        curvature_per_m: -kappa,
                        reach_m: (limb - (k + 1) as f64 * len, k as f64 * len),
                        half_roll_m: 0.0,
                        drained_above_m,
                    };
                    let share = film_share(1e-3, len, 1.5e-3, &profile);
                    (share.damping_n_s_per_m, share.shear_n_s_per_m)
                })
                .fold((0.0, 0.0), |(c, t), (dc, dt)| (c + dc, t + dt))
        };
        let (coarse, fine, finest) = (film(3), film(24), film(96));
        // The shear's trapezoids are cut where the pieces end, inside the film's cells:
        // second order in those cells, (Δh/h)²/12 ≤ 2e-3 (see the Couette test), 3e-4 here.
        for (n, (_, c)) in [(3, coarse), (24, fine)] {
            assert!(
                (c / finest.1 - 1.0).abs() < 1e-3,
                "{n} pieces' shear: {c} vs {}",
                finest.1
            );
        }
        let (coarse, fine, finest) = (coarse.0, fine.0, finest.0);
        // The pieces' shares of one solved film add up to it at any cut: every piece of
        // the wetted stretch solves the same film on the same grid, so the sums differ
        // by the rounding of adding up the shares.
        for (n, c) in [(3, coarse), (24, fine)] {
            assert!(
                (c / finest - 1.0).abs() < 1e-12,
                "{n} pieces: {c} vs {finest}"
            );
        }
    }

    /// The contact points share the film so that it acts at its centre of pressure: two
    /// points at the same place share it equally, corners at both ends of a piece in the
    /// ratio that puts the centre where the pressure is.
    #[test]
    fn points_share_the_film_about_its_centre() {
        let share = FilmShare {
            damping_n_s_per_m: 1.0,
            centre_m: 0.1e-3,
            shear_n_s_per_m: 0.0,
        };
        assert_eq!(share.point_weights(&[0.2e-3, 0.2e-3]), vec![0.5, 0.5]);
        let ends = share.point_weights(&[-0.2e-3, -0.2e-3, 0.2e-3, 0.2e-3]);
        let centre: f64 = ends
            .iter()
            .zip([-0.2e-3, -0.2e-3, 0.2e-3, 0.2e-3])
            .map(|(w, s)| w * s)
            .sum();
        assert!((centre - 0.1e-3).abs() < 1e-18 && (ends.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // A centre beyond the points puts all the film on the nearest.
        let far = FilmShare {
            centre_m: 0.5e-3,
            ..share
        };
        assert_eq!(far.point_weights(&[-0.2e-3, 0.2e-3]), vec![0.0, 1.0]);
    }
}
