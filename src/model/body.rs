//! Topology and section properties of the reduced rod network (DESIGN.md §4.4).
//!
//! A body is a tree of rigid pieces: flexible segments (short rod pieces of a limb) and
//! optionally a rigid hub, connected by elastic joints (bending about both axes, twist,
//! stretch and shear). Segment frames: x along the limb (root → tip), y across the width,
//! z the normal of the top face. Geometry is stored in the flat reference state; the
//! rest shape that light imposes enters through [`RestShapeState`].

use super::anisotropy::uniaxial_modulus_pa;
use super::eigenstrain::RestShapeState;
use super::material::Material;
use super::so3;
use nalgebra::{UnitQuaternion, Vector3};

/// Shear correction of a rectangular section (Timoshenko), dimensionless.
const SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// One rigid piece of the body.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Reference (dark) length along x, m.
    pub length_m: f64,
    /// Width along y, m.
    pub width_m: f64,
    /// Thickness along z, m.
    pub thickness_m: f64,
    /// Mass, kg (conserved when the gel swells).
    pub mass_kg: f64,
    /// Magnetic moment in the segment frame, A·m² (m = M V along the wires, eq. 4.4).
    pub moment_body_am2: Vector3<f64>,
    /// Young's modulus along x, Pa (eq. 4.2 via [`uniaxial_modulus_pa`]).
    pub axial_modulus_pa: f64,
    /// Shear modulus, Pa.
    pub shear_modulus_pa: f64,
    /// Whether light changes this piece's rest shape (false for the rigid hub, whose
    /// light sets only the water it gives off, [`super::expelled_water`]).
    pub photoactive: bool,
    /// cos² of the angle between the piece's x axis and the nanowires (1: along them),
    /// which sets the swelling strain along the piece (eq. 4.2, [`FreeSwellingStrains`]).
    ///
    /// [`FreeSwellingStrains`]: super::swelling::FreeSwellingStrains
    pub wire_alignment: f64,
}

impl Segment {
    /// Current length along x, m: the reference length stretched by the rest axial strain.
    pub fn current_length_m(&self, rest: &RestShapeState) -> f64 {
        if self.photoactive {
            self.length_m * rest.axial_strain.exp()
        } else {
            self.length_m
        }
    }

    /// Principal moments of inertia of the cuboid in the segment frame, kg·m².
    pub fn principal_inertia(&self, length_m: f64) -> Vector3<f64> {
        let (l, b, h) = (length_m, self.width_m, self.thickness_m);
        self.mass_kg / 12.0 * Vector3::new(b * b + h * h, l * l + h * h, l * l + b * b)
    }

    /// Section stiffnesses for the rest state: (twist GJ, out-of-plane EI_y, in-plane EI_z)
    /// in N·m², and (axial EA, shear κGA, κGA) in N.
    fn section(&self, rest: &RestShapeState) -> (Vector3<f64>, Vector3<f64>) {
        let (b, h) = (self.width_m, self.thickness_m);
        let (e, g) = (self.axial_modulus_pa, self.shear_modulus_pa);
        let (fb, fa) = if self.photoactive {
            (rest.bending_stiffness_factor, rest.axial_stiffness_factor)
        } else {
            (1.0, 1.0)
        };
        let (thin, thick) = (b.min(h), b.max(h));
        // Torsion constant of a rectangle (Roark): J ≈ thick·thin³ (1/3 − 0.21 t/w (1 − t⁴/12w⁴)).
        let r = thin / thick;
        let torsion = thick * thin.powi(3) * (1.0 / 3.0 - 0.21 * r * (1.0 - r.powi(4) / 12.0));
        let rot = Vector3::new(
            g * torsion * fa,
            e * b * h.powi(3) / 12.0 * fb,
            e * h * b.powi(3) / 12.0 * fa,
        );
        let shear = SHEAR_CORRECTION * g * b * h * fa;
        (rot, Vector3::new(e * b * h * fa, shear, shear))
    }
}

/// Where a joint attaches on its parent side.
#[derive(Debug, Clone, PartialEq)]
pub enum Attachment {
    /// A fixed world frame (a clamp).
    World {
        /// Clamp point, m.
        position_m: Vector3<f64>,
        /// Clamp frame (its x is the tangent the child leaves along).
        frame: UnitQuaternion<f64>,
    },
    /// The tip end (+x) of a flexible segment, in that segment's frame.
    SegmentTip(usize),
    /// A point on a rigid piece (the hub), with the joint frame relative to it.
    Rigid {
        /// Index of the rigid piece.
        body: usize,
        /// Attachment point in the piece frame, m.
        offset_m: Vector3<f64>,
        /// Joint frame in the piece frame.
        frame: UnitQuaternion<f64>,
    },
}

/// Elastic joint between a parent attachment and the root end (−x) of a child segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Parent side.
    pub parent: Attachment,
    /// Child segment index.
    pub child: usize,
}

impl Joint {
    /// Body index of the parent, if it has degrees of freedom.
    pub fn parent_body(&self) -> Option<usize> {
        match self.parent {
            Attachment::World { .. } => None,
            Attachment::SegmentTip(i) | Attachment::Rigid { body: i, .. } => Some(i),
        }
    }
}

/// A named chain of segments from the root outwards.
#[derive(Debug, Clone, PartialEq)]
pub struct Limb {
    /// Name used in observations ("leg_front", "arm_left", "strip").
    pub name: String,
    /// Segment indices from root to tip.
    pub segments: Vec<usize>,
}

/// Stiffness and rest configuration of one joint for the current rest shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointParams {
    /// Rest relative rotation θ₀ in the joint frame, rad (bending about y from κ₀).
    pub rest_rotation: Vector3<f64>,
    /// Rotational stiffness (twist, bend about y, bend about z), N·m/rad.
    pub rotational_stiffness: Vector3<f64>,
    /// Gap stiffness (axial, shear y, shear z), N/m.
    pub gap_stiffness: Vector3<f64>,
    /// Parent lever arm in the parent frame, m.
    pub parent_offset_m: Vector3<f64>,
    /// Child lever arm in the child frame, m (its root end).
    pub child_offset_m: Vector3<f64>,
}

/// The rod network.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Rigid pieces; index = degree-of-freedom node.
    pub segments: Vec<Segment>,
    /// Joints; together they form a forest over the segments.
    pub joints: Vec<Joint>,
    /// Named limbs for observations.
    pub limbs: Vec<Limb>,
}

/// Flat-state pose of every piece.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Centre of each piece, m.
    pub position_m: Vec<Vector3<f64>>,
    /// Orientation of each piece.
    pub orientation: Vec<UnitQuaternion<f64>>,
}

/// Sheet properties shared by every piece of a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sheet {
    /// Thickness, m.
    pub thickness_m: f64,
    /// Nanowire direction in the sheet plane, measured from the body x axis, rad.
    pub wire_angle_rad: f64,
}

impl Body {
    /// Parent node of each piece in the joint forest (for the tree solver).
    pub fn parents(&self) -> Vec<Option<usize>> {
        let mut parent = vec![None; self.segments.len()];
        for j in &self.joints {
            parent[j.child] = j.parent_body();
        }
        parent
    }

    /// Corners of every piece in `placement` (lengths from `rest`), m.
    pub fn corners_m(&self, placement: &Placement, rest: &[RestShapeState]) -> Vec<Vector3<f64>> {
        let mut corners = Vec::with_capacity(8 * self.segments.len());
        for (i, seg) in self.segments.iter().enumerate() {
            let half =
                0.5 * Vector3::new(seg.current_length_m(&rest[i]), seg.width_m, seg.thickness_m);
            for k in 0..8 {
                let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                let local = Vector3::new(sign(1) * half.x, sign(2) * half.y, sign(4) * half.z);
                corners.push(placement.position_m[i] + placement.orientation[i] * local);
            }
        }
        corners
    }

    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.segments.iter().map(|s| s.mass_kg).sum()
    }

    /// The mass-weighted mean of a vector given per piece (of the centres, m: the
    /// centroid; of their velocities, m/s: the centroid's velocity).
    pub fn mass_weighted_mean(&self, per_piece: &[Vector3<f64>]) -> Vector3<f64> {
        self.segments
            .iter()
            .zip(per_piece)
            .fold(Vector3::zeros(), |acc, (s, x)| acc + s.mass_kg * x)
            / self.mass_kg()
    }

    /// Joint stiffness and rest rotation for the given per-piece rest shapes.
    ///
    /// Compliance of a joint is the sum over the adjacent half-segments of (ℓ/2)/(section
    /// stiffness): the Voronoi rule, 2EI/ℓ at a clamp or hub (DESIGN.md §4.4). The rest
    /// bend is Σ asin(κ₀ℓ/2) over the adjacent half-segments, which puts the joints of a
    /// uniformly curved limb exactly on a circle of radius 1/κ₀.
    pub fn joint_params(&self, rest: &[RestShapeState]) -> Vec<JointParams> {
        self.joints
            .iter()
            .map(|joint| {
                let child = &self.segments[joint.child];
                let child_rest = &rest[joint.child];
                let child_len = child.current_length_m(child_rest);
                let mut rot_compliance = Vector3::zeros();
                let mut gap_compliance = Vector3::zeros();
                let mut half_turn = 0.0;
                let mut add_half = |seg: &Segment, r: &RestShapeState, len: f64| {
                    let (rot, gap) = seg.section(r);
                    rot_compliance += Vector3::repeat(0.5 * len).component_div(&rot);
                    gap_compliance += Vector3::repeat(0.5 * len).component_div(&gap);
                    if seg.photoactive {
                        half_turn += (0.5 * r.curvature_per_m * len).clamp(-1.0, 1.0).asin();
                    }
                };
                add_half(child, child_rest, child_len);
                let parent_offset_m = match &joint.parent {
                    Attachment::World { .. } => Vector3::zeros(),
                    Attachment::Rigid { offset_m, .. } => *offset_m,
                    Attachment::SegmentTip(p) => {
                        let parent = &self.segments[*p];
                        let len = parent.current_length_m(&rest[*p]);
                        add_half(parent, &rest[*p], len);
                        Vector3::new(0.5 * len, 0.0, 0.0)
                    }
                };
                JointParams {
                    rest_rotation: Vector3::new(0.0, -half_turn, 0.0),
                    rotational_stiffness: rot_compliance.map(|c| 1.0 / c),
                    gap_stiffness: gap_compliance.map(|c| 1.0 / c),
                    parent_offset_m,
                    child_offset_m: Vector3::new(-0.5 * child_len, 0.0, 0.0),
                }
            })
            .collect()
    }

    /// A straight strip of `segments` equal pieces along +x of `frame`, root end at
    /// `root_m`; clamped there when `clamped`.
    pub fn strip(
        material: &Material,
        sheet: Sheet,
        length_m: f64,
        width_m: f64,
        segments: usize,
        clamped: bool,
    ) -> Body {
        let ds = length_m / segments as f64;
        let piece = flexible_segment(material, sheet, ds, width_m, sheet.wire_angle_rad);
        let segs = vec![piece; segments];
        let mut joints = Vec::with_capacity(segments);
        if clamped {
            joints.push(Joint {
                parent: Attachment::World {
                    position_m: Vector3::zeros(),
                    frame: UnitQuaternion::identity(),
                },
                child: 0,
            });
        }
        joints.extend((1..segments).map(|i| Joint {
            parent: Attachment::SegmentTip(i - 1),
            child: i,
        }));
        Body {
            segments: segs,
            joints,
            limbs: vec![Limb {
                name: "strip".into(),
                segments: (0..segments).collect(),
            }],
        }
    }

    /// Magnetize the two halves of a strip in opposite directions, pointing away from its
    /// middle (the swimmer of thesis fig. 5.1a: a uniform field then flaps both wings
    /// alike). With an odd count the middle piece straddles both halves and carries none.
    pub fn mirror_strip_magnetization(&mut self) {
        let n = self.segments.len();
        for (i, seg) in self.segments.iter_mut().enumerate() {
            if 2 * i + 1 < n {
                seg.moment_body_am2 = -seg.moment_body_am2;
            } else if 2 * i + 1 == n {
                seg.moment_body_am2 = Vector3::zeros();
            }
        }
    }

    /// Scale the elastic moduli of a strip's second half (root to tip) by `factor`, e.g.
    /// one stiffer wing of the swimmer (thesis fig. 5.7c). With an odd count the middle
    /// piece straddles both halves and takes the mean factor.
    pub fn scale_second_half_moduli(&mut self, factor: f64) {
        let n = self.segments.len();
        for (i, seg) in self.segments.iter_mut().enumerate() {
            let f = match (2 * i + 1).cmp(&n) {
                std::cmp::Ordering::Less => continue,
                std::cmp::Ordering::Equal => 0.5 * (1.0 + factor),
                std::cmp::Ordering::Greater => factor,
            };
            seg.axial_modulus_pa *= f;
            seg.shear_modulus_pa *= f;
        }
    }

    /// The chapter-4 cross walker: a rigid square-ish hub with two walking legs along ±x
    /// and two side arms along ±y, each limb `segments_per_limb` pieces.
    pub fn walker(material: &Material, sheet: Sheet, geometry: &WalkerGeometry) -> Body {
        let g = geometry;
        let hub = Segment {
            photoactive: false,
            ..flexible_segment(
                material,
                sheet,
                g.hub_length_m,
                g.hub_width_m,
                sheet.wire_angle_rad,
            )
        };
        let mut segments = vec![hub];
        let mut joints = Vec::new();
        let mut limbs = Vec::new();
        let limb_specs = [
            ("leg_front", 0.0, g.leg_length_m, 0.5 * g.hub_length_m),
            ("arm_left", 0.5, g.arm_length_m, 0.5 * g.hub_width_m),
            ("leg_back", 1.0, g.leg_length_m, 0.5 * g.hub_length_m),
            ("arm_right", 1.5, g.arm_length_m, 0.5 * g.hub_width_m),
        ];
        for (name, quarter_turns, length, reach) in limb_specs {
            let yaw = quarter_turns * std::f64::consts::PI;
            let frame = so3::exp(&Vector3::new(0.0, 0.0, yaw));
            let ds = length / g.segments_per_limb as f64;
            // Wires keep their world (hub-frame) direction, so each limb sees them at
            // the body wire angle minus its own yaw.
            let piece = flexible_segment(
                material,
                sheet,
                ds,
                g.limb_width_m,
                sheet.wire_angle_rad - yaw,
            );
            let first = segments.len();
            for k in 0..g.segments_per_limb {
                segments.push(piece.clone());
                joints.push(Joint {
                    parent: if k == 0 {
                        Attachment::Rigid {
                            body: 0,
                            offset_m: frame * Vector3::new(reach, 0.0, 0.0),
                            frame,
                        }
                    } else {
                        Attachment::SegmentTip(first + k - 1)
                    },
                    child: first + k,
                });
            }
            limbs.push(Limb {
                name: name.into(),
                segments: (first..first + g.segments_per_limb).collect(),
            });
        }
        Body {
            segments,
            joints,
            limbs,
        }
    }

    /// Placement in the rest shape `rest`: every joint at its rest rotation, roots (the
    /// hub, or the first piece of a free strip) at the origin, clamps where they are.
    pub fn rest_placement(&self, rest: &[RestShapeState]) -> Placement {
        let n = self.segments.len();
        let mut position_m = vec![Vector3::zeros(); n];
        let mut orientation = vec![UnitQuaternion::identity(); n];
        // Joints are listed parents-first, so one pass places every child.
        for (joint, params) in self.joints.iter().zip(self.joint_params(rest)) {
            let (point, frame) = match &joint.parent {
                Attachment::World { position_m, frame } => (*position_m, *frame),
                Attachment::SegmentTip(p) => (
                    position_m[*p] + orientation[*p] * params.parent_offset_m,
                    orientation[*p],
                ),
                Attachment::Rigid {
                    body,
                    offset_m,
                    frame,
                } => (
                    position_m[*body] + orientation[*body] * offset_m,
                    orientation[*body] * frame,
                ),
            };
            let q = frame * so3::exp(&params.rest_rotation);
            orientation[joint.child] = q;
            position_m[joint.child] = point - q * params.child_offset_m;
        }
        Placement {
            position_m,
            orientation,
        }
    }
}

/// Dimensions of the cross walker, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkerGeometry {
    /// Hub extent along the legs (x), m.
    pub hub_length_m: f64,
    /// Hub extent along the arms (y), m.
    pub hub_width_m: f64,
    /// Length of each walking leg beyond the hub, m.
    pub leg_length_m: f64,
    /// Length of each side arm beyond the hub, m.
    pub arm_length_m: f64,
    /// Width of every limb, m.
    pub limb_width_m: f64,
    /// Segments in each limb.
    pub segments_per_limb: usize,
}

/// A flexible rod piece of the given size with wires at `wire_angle_rad` to its x axis.
fn flexible_segment(
    material: &Material,
    sheet: Sheet,
    length_m: f64,
    width_m: f64,
    wire_angle_rad: f64,
) -> Segment {
    let volume = length_m * width_m * sheet.thickness_m;
    let g = material.dark_shear_modulus_pa();
    let (s, c) = wire_angle_rad.sin_cos();
    Segment {
        length_m,
        width_m,
        thickness_m: sheet.thickness_m,
        mass_kg: material.density_kg_per_m3 * volume,
        moment_body_am2: material.magnetization_a_per_m * volume * Vector3::new(c, s, 0.0),
        axial_modulus_pa: uniaxial_modulus_pa(g, material.reinforcement_gamma, wire_angle_rad),
        shear_modulus_pa: g,
        photoactive: true,
        wire_alignment: c * c,
    }
}

/// The limbs (or strips) of a body as chains of flexible pieces: for every piece, the
/// piece before it in its [`Limb`] (toward its −x end) and the one after it (`None` at a
/// limb's ends: the rigid hub, in no limb, ends every limb), and how much of its limb lies
/// past each end.
#[derive(Debug, Clone, PartialEq)]
pub struct Chains {
    /// (−x neighbour, +x neighbour) of every piece.
    pub neighbours: Vec<(Option<usize>, Option<usize>)>,
    /// Length of the chain past the piece's −x and +x ends, m ([`Chains::update_reach`]).
    pub reach_m: Vec<(f64, f64)>,
}

impl Chains {
    /// The chains of `body`'s limbs, their reach at `lengths_m`.
    pub fn of(body: &Body, lengths_m: &[f64]) -> Self {
        let mut neighbours = vec![(None, None); body.segments.len()];
        for limb in &body.limbs {
            for pair in limb.segments.windows(2) {
                neighbours[pair[1]].0 = Some(pair[0]);
                neighbours[pair[0]].1 = Some(pair[1]);
            }
        }
        let mut chains = Chains {
            neighbours,
            reach_m: vec![(0.0, 0.0); body.segments.len()],
        };
        chains.update_reach(lengths_m);
        chains
    }

    /// Recompute the reach for pieces `lengths_m` long.
    pub fn update_reach(&mut self, lengths_m: &[f64]) {
        for root in 0..self.neighbours.len() {
            if self.neighbours[root].0.is_some() {
                continue;
            }
            let mut total = lengths_m[root];
            let mut piece = root;
            while let Some(next) = self.neighbours[piece].1 {
                total += lengths_m[next];
                piece = next;
            }
            let (mut before, mut piece) = (0.0, Some(root));
            while let Some(i) = piece {
                self.reach_m[i] = (before, total - before - lengths_m[i]);
                before += lengths_m[i];
                piece = self.neighbours[i].1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::material::Material;

    /// The walker's four limbs are four chains that end at the hub; a piece's reach adds
    /// up to its limb's length with it.
    #[test]
    fn limbs_are_chains_that_end_at_the_hub() {
        let material = Material::preset("sp1_walker").unwrap();
        let sheet = Sheet {
            thickness_m: 0.5e-3,
            wire_angle_rad: 0.0,
        };
        let geometry = WalkerGeometry {
            hub_length_m: 2.5e-3,
            hub_width_m: 2.5e-3,
            leg_length_m: 2.5e-3,
            arm_length_m: 3e-3,
            limb_width_m: 1.5e-3,
            segments_per_limb: 4,
        };
        let body = Body::walker(&material, sheet, &geometry);
        let lengths: Vec<f64> = body.segments.iter().map(|s| s.length_m).collect();
        let chains = Chains::of(&body, &lengths);
        assert_eq!(
            chains.neighbours[0],
            (None, None),
            "the hub ends every limb"
        );
        let roots: Vec<usize> = (1..body.segments.len())
            .filter(|&i| chains.neighbours[i].0.is_none())
            .collect();
        assert_eq!(roots.len(), 4);
        for root in roots {
            let mut piece = root;
            let mut count = 1;
            while let Some(next) = chains.neighbours[piece].1 {
                assert_eq!(chains.neighbours[next].0, Some(piece));
                piece = next;
                count += 1;
            }
            assert_eq!(count, 4);
            let limb: f64 = chains.reach_m[root].1 + lengths[root];
            let (before, after) = chains.reach_m[piece];
            // Sums of a few mm-long pieces: rounding at 1e-19 m.
            assert!((before + lengths[piece] - limb).abs() < 1e-15 && after.abs() < 1e-15);
        }
    }
}
