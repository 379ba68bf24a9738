//! Contact detection with rapier: one cuboid collider per body piece, static floors,
//! inclines and boxes; rapier's broad and narrow phases give the contact points that the
//! implicit step then resolves ([`super::contact`]).
//!
//! rapier only detects here: the pieces are parentless colliders moved to the gel
//! solver's poses each step, so there are no rapier rigid bodies and nothing can fall
//! asleep at mm/s. Tolerances follow `length_unit` (DESIGN.md §4.7): at the default of 1
//! rapier would predict contacts 20 mm ahead, forty sheet thicknesses.
//!
//! The detection step is rapier's `PhysicsPipeline` with `dt = 0` (it returns after the
//! broad and narrow phases), not its `CollisionPipeline`: the latter runs the broad phase
//! at `length_unit` 1 whatever the scene says, so every tree leaf was fattened by 40 mm
//! (0.04 length units) and every pair of pieces of a 30 mm robot stayed a narrow-phase
//! pair: O(N²) pairs each step, each one a box–box separating-axis test and a pass of
//! rapier's pair bookkeeping (83 % of the 120-segment swimmer's step). The broad phase
//! now runs at a length unit whose leaf margin is at most one piece long
//! ([`broad_phase_length_unit`]), with the prediction distance unchanged, so only pieces
//! that come near each other pair up.

use super::body::{Attachment, Body, Chains};
use super::contact::{ContactLaw, ContactPoint, Partner};
use super::integrator::Configuration;
use super::squeeze_film::{FilmProfile, film_share};
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::{
    ActiveCollisionTypes, ActiveHooks, BroadPhaseBvh, BvhOptimizationStrategy, CCDSolver, Collider,
    ColliderBuilder, ColliderHandle, ColliderSet, Group, ImpulseJointSet, IntegrationParameters,
    InteractionGroups, InteractionTestMode, IslandManager, MultibodyJointSet, NarrowPhase,
    PairContacts, PairFilterContext, PhysicsHooks, PhysicsPipeline, Pose, RigidBodySet,
    SharedShape, SoftBodySet, SolverFlags,
};

/// A static obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    /// An infinite plane (floor or incline) with the solid below it.
    Plane {
        /// A point on the surface, m.
        point_m: Vector3<f64>,
        /// Outward unit normal.
        normal: Vector3<f64>,
        /// Coulomb friction coefficient against the gel.
        friction: f64,
    },
    /// A box.
    Box {
        /// Centre, m.
        center_m: Vector3<f64>,
        /// Half extents along the box axes, m.
        half_extents_m: Vector3<f64>,
        /// Box axes in the world.
        orientation: UnitQuaternion<f64>,
        /// Coulomb friction coefficient against the gel.
        friction: f64,
    },
}

impl Obstacle {
    fn friction(&self) -> f64 {
        match self {
            Obstacle::Plane { friction, .. } | Obstacle::Box { friction, .. } => *friction,
        }
    }
}

/// How contacts are detected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionSettings {
    /// rapier's length unit: the robot's scale, m (≈ 0.01 for a cm-sized walker).
    pub length_unit_m: f64,
    /// Whether non-neighbouring pieces of the body collide with each other (curling).
    pub self_contact: bool,
}

/// Friction between two pieces of gel: an estimate (wet hydrogel on itself; not in the
/// thesis), used only for self-contact.
pub const GEL_ON_GEL_FRICTION: f64 = 1.0;

/// Pieces within this many joints of each other never collide: they overlap by
/// construction at their shared joint (and the next one for sharply curved limbs).
const NEIGHBOUR_EXCLUSION_JOINTS: usize = 2;

/// Pieces closer than this many sheet thicknesses along the body never collide either:
/// the two faces of a sheet can only meet across a fold whose inner face has closed, and
/// the mid-surface of such a fold (radius h/2) is π h/2 long. Closer pieces that touch
/// are the rigid boxes' corners on the concave side of a bend, an artefact of pieces
/// shorter than the sheet is thick: counted as contacts they made every step of a finely
/// resolved, bent strip a piece–piece contact solve.
const FOLD_ARC_THICKNESSES: f64 = 0.5 * std::f64::consts::PI;

const PIECES: Group = Group::GROUP_1;
const OBSTACLES: Group = Group::GROUP_2;
/// user_data tag of obstacle colliders (pieces carry their index).
const OBSTACLE_TAG: u128 = 1 << 64;

/// Rejects contacts between neighbours along the body.
#[derive(Debug, Clone)]
struct NeighbourFilter {
    /// Pieces each piece never collides with, sorted (short lists: memory linear in the
    /// pieces, where a pieces × pieces table would take 64 MB at 2000 per limb).
    excluded: Vec<Vec<usize>>,
}

impl NeighbourFilter {
    /// Whether the pieces tagged `a` and `b` never collide (obstacles carry the tag bit
    /// and are never excluded).
    fn excludes(&self, a: u128, b: u128) -> bool {
        a < OBSTACLE_TAG
            && b < OBSTACLE_TAG
            && self.excluded[a as usize]
                .binary_search(&(b as usize))
                .is_ok()
    }
}

impl PhysicsHooks for NeighbourFilter {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let a = context.colliders[context.collider1].user_data;
        let b = context.colliders[context.collider2].user_data;
        (!self.excludes(a, b)).then(SolverFlags::default)
    }
}

/// Skips far piece–plane pairs. A plane's box is unbounded, so the broad phase pairs
/// every piece with every plane, and rapier would build an empty manifold each step for
/// each piece that is nowhere near it (most of a rocking walker's limbs). A piece whose
/// lowest corner is more than twice the prediction distance above a plane can have no
/// contact point with it.
#[derive(Debug, Clone)]
struct PlaneReach {
    /// A point and the outward unit normal of each obstacle that is a plane, by index.
    planes: Vec<Option<(Vector3<f64>, Vector3<f64>)>>,
    /// Height of a piece's lowest corner above a plane beyond which the pair is skipped, m.
    reach_m: f64,
}

impl PlaneReach {
    /// Whether the pair of `first` and `second` is a piece far above a plane.
    fn out_of_reach(&self, first: &Collider, second: &Collider) -> bool {
        let (piece, obstacle) = if first.user_data < OBSTACLE_TAG {
            (first, second)
        } else {
            (second, first)
        };
        if obstacle.user_data < OBSTACLE_TAG {
            return false;
        }
        let Some((point, normal)) = self.planes[(obstacle.user_data - OBSTACLE_TAG) as usize]
        else {
            return false;
        };
        let Some(cuboid) = piece.shape().as_cuboid() else {
            return false;
        };
        let pose = piece.position();
        // How far the box reaches below its centre along the normal: Σ h_k |n·R e_k|.
        let n = pose.rotation.inverse() * to_glam(&normal);
        let h = cuboid.half_extents;
        let depth = h.x * n.x.abs() + h.y * n.y.abs() + h.z * n.z.abs();
        normal.dot(&(from_glam(pose.translation) - point)) - depth > self.reach_m
    }
}

/// The contact filter of detection: far piece–plane pairs and neighbours are skipped.
#[derive(Debug, Clone)]
struct PairFilter {
    neighbours: NeighbourFilter,
    planes: PlaneReach,
}

impl PhysicsHooks for PairFilter {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let first = &context.colliders[context.collider1];
        let second = &context.colliders[context.collider2];
        let skipped = self.planes.out_of_reach(first, second)
            || self.neighbours.excludes(first.user_data, second.user_data);
        (!skipped).then(SolverFlags::default)
    }
}

/// rapier's detection state for one body and its surroundings.
#[derive(Clone)]
pub struct CollisionWorld {
    colliders: ColliderSet,
    bodies: RigidBodySet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    /// The empty joint, soft-body and CCD sets the physics pipeline takes.
    unused: UnusedSets,
    pipeline: DetectionPipeline,
    /// Detection only (`dt = 0`); the prediction distance of the robot's scale, the
    /// broad-phase margin of its pieces ([`broad_phase_length_unit`]).
    params: IntegrationParameters,
    pieces: Vec<ColliderHandle>,
    piece_lengths_m: Vec<f64>,
    /// The body's limbs, along which a squeeze film extends past a piece.
    chains: Chains,
    obstacles: Vec<Obstacle>,
    filter: PairFilter,
    prediction_m: f64,
    /// Pairs with contact points, (lower tag, higher tag, handles), reused every step.
    touching: Vec<(u128, u128, ColliderHandle, ColliderHandle)>,
}

/// Sets rapier's physics pipeline needs besides colliders; always empty here.
#[derive(Clone, Default)]
struct UnusedSets {
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

/// rapier's physics pipeline used for detection only. With `dt = 0` it keeps nothing
/// between steps (the broad phase never lends it its tree: see [`CollisionWorld::new`]),
/// so a clone of the world takes a fresh one.
struct DetectionPipeline(PhysicsPipeline);

impl DetectionPipeline {
    fn new() -> Self {
        let mut pipeline = PhysicsPipeline::new();
        // Its timers would read the clock some twenty times a step.
        pipeline.counters.disable();
        DetectionPipeline(pipeline)
    }
}

impl Clone for DetectionPipeline {
    fn clone(&self) -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for CollisionWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionWorld")
            .field("pieces", &self.pieces.len())
            .field("obstacles", &self.obstacles)
            .field("prediction_m", &self.prediction_m)
            .finish()
    }
}

fn to_glam(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

fn from_glam(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn pose(position_m: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Pose {
    let c = q.quaternion().coords;
    Pose::from_parts(to_glam(position_m), DQuat::from_xyzw(c.x, c.y, c.z, c.w))
}

fn piece_shape(length_m: f64, width_m: f64, thickness_m: f64) -> SharedShape {
    SharedShape::cuboid(0.5 * length_m, 0.5 * width_m, 0.5 * thickness_m)
}

impl CollisionWorld {
    /// Colliders for every piece of `body` (at `config`, lengths `lengths_m`) and every
    /// obstacle.
    pub fn new(
        body: &Body,
        config: &Configuration,
        lengths_m: &[f64],
        obstacles: &[Obstacle],
        settings: &CollisionSettings,
    ) -> Self {
        let mut colliders = ColliderSet::new();
        let piece_filter = if settings.self_contact {
            PIECES | OBSTACLES
        } else {
            OBSTACLES
        };
        let pieces = body
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let collider =
                    ColliderBuilder::new(piece_shape(lengths_m[i], s.width_m, s.thickness_m))
                        .position(pose(&config.position_m[i], &config.orientation[i]))
                        .user_data(i as u128)
                        .collision_groups(InteractionGroups::new(
                            PIECES,
                            piece_filter,
                            InteractionTestMode::And,
                        ))
                        .active_collision_types(ActiveCollisionTypes::all())
                        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS);
                colliders.insert(collider)
            })
            .collect();
        for (k, obstacle) in obstacles.iter().enumerate() {
            let builder = match obstacle {
                Obstacle::Plane {
                    point_m, normal, ..
                } => ColliderBuilder::new(SharedShape::halfspace(to_glam(normal)))
                    .position(Pose::from_translation(to_glam(point_m))),
                Obstacle::Box {
                    center_m,
                    half_extents_m,
                    orientation,
                    ..
                } => ColliderBuilder::new(SharedShape::cuboid(
                    half_extents_m.x,
                    half_extents_m.y,
                    half_extents_m.z,
                ))
                .position(pose(center_m, orientation)),
            };
            colliders.insert(
                builder
                    .user_data(OBSTACLE_TAG + k as u128)
                    .collision_groups(InteractionGroups::new(
                        OBSTACLES,
                        PIECES,
                        InteractionTestMode::And,
                    ))
                    .active_collision_types(ActiveCollisionTypes::all()),
            );
        }
        let (length_unit, normalized_prediction_distance) =
            broad_phase_length_unit(settings.length_unit_m, lengths_m);
        let params = IntegrationParameters {
            length_unit,
            normalized_prediction_distance,
            // Detection only: the pipeline returns after the narrow phase.
            dt: 0.0,
            // What rapier's CollisionPipeline passes its narrow phase: no clustering of
            // manifolds for its solver, no recycling of a pair's contacts from the last
            // step (the manifold points read below are the same either way).
            contact_clustering: false,
            contact_recycling: false,
            ..IntegrationParameters::default()
        };
        CollisionWorld {
            colliders,
            bodies: RigidBodySet::new(),
            islands: IslandManager::new(),
            // Without incremental optimisation the broad phase never hands its tree to
            // the pipeline to optimise between steps (which would leave a clone of the
            // world, a snapshot of the simulation, without one). The tree of a body's
            // pieces keeps its quality anyway: rapier re-inserts the leaves of a step that
            // moves few of them out of their margins, and the chain's pieces stay next to
            // their neighbours along it.
            broad_phase: BroadPhaseBvh::with_optimization_strategy(BvhOptimizationStrategy::None),
            narrow_phase: NarrowPhase::new(),
            unused: UnusedSets::default(),
            pipeline: DetectionPipeline::new(),
            pieces,
            piece_lengths_m: lengths_m.to_vec(),
            chains: Chains::of(body, lengths_m),
            obstacles: obstacles.to_vec(),
            filter: PairFilter {
                neighbours: NeighbourFilter {
                    excluded: excluded_neighbours(body, lengths_m),
                },
                planes: PlaneReach {
                    planes: obstacles
                        .iter()
                        .map(|obstacle| match obstacle {
                            Obstacle::Plane {
                                point_m, normal, ..
                            } => Some((*point_m, *normal)),
                            Obstacle::Box { .. } => None,
                        })
                        .collect(),
                    reach_m: 2.0 * params.prediction_distance(),
                },
            },
            prediction_m: params.prediction_distance(),
            params,
            touching: Vec::new(),
        }
    }

    /// Distance ahead at which contacts are reported, m (rapier's prediction distance).
    pub fn prediction_m(&self) -> f64 {
        self.prediction_m
    }

    /// Move the colliders to `config` (resizing pieces whose length changed) and list the
    /// contact points, with their normal force at this configuration under `law`.
    pub fn detect(
        &mut self,
        body: &Body,
        config: &Configuration,
        lengths_m: &[f64],
        law: &ContactLaw,
        out: &mut Vec<ContactPoint>,
    ) {
        self.place_pieces(body, config, lengths_m);
        let unused = &mut self.unused;
        self.pipeline.0.step(
            DVec3::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut unused.impulse_joints,
            &mut unused.multibody_joints,
            &mut unused.soft_bodies,
            &mut unused.ccd,
            &self.filter,
            &(),
        );
        self.collect_points(body, config, lengths_m, law, out);
    }

    /// Move the colliders to `config`, resizing pieces whose length changed.
    fn place_pieces(&mut self, body: &Body, config: &Configuration, lengths_m: &[f64]) {
        let mut resized = false;
        for (i, handle) in self.pieces.iter().enumerate() {
            let collider = &mut self.colliders[*handle];
            if lengths_m[i] != self.piece_lengths_m[i] {
                let s = &body.segments[i];
                collider.set_shape(piece_shape(lengths_m[i], s.width_m, s.thickness_m));
                self.piece_lengths_m[i] = lengths_m[i];
                resized = true;
            }
            collider.set_position(pose(&config.position_m[i], &config.orientation[i]));
        }
        if resized {
            self.chains.update_reach(lengths_m);
        }
    }

    /// [`CollisionWorld::detect`] as it was before issue 7, through rapier's
    /// `CollisionPipeline` (its broad phase at length unit 1, every pair of pieces a
    /// narrow-phase pair) and without [`PlaneReach`]: the reference that the pruned
    /// detection must reproduce.
    #[cfg(test)]
    pub(crate) fn detect_through_collision_pipeline(
        &mut self,
        body: &Body,
        config: &Configuration,
        lengths_m: &[f64],
        law: &ContactLaw,
        out: &mut Vec<ContactPoint>,
    ) {
        self.place_pieces(body, config, lengths_m);
        rapier3d_f64::prelude::CollisionPipeline::new().step(
            self.prediction_m,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            // Unpruned: every piece–plane pair gets its manifold.
            &self.filter.neighbours,
            &(),
        );
        self.collect_points(body, config, lengths_m, law, out);
    }

    /// Number of pairs in rapier's narrow phase (the work it does each step).
    #[cfg(test)]
    pub(crate) fn narrow_phase_pairs(&self) -> usize {
        self.narrow_phase.contact_pairs().count()
    }

    /// Number of contact manifolds, points or not, that rapier built in its last
    /// detection between a piece and an obstacle (a pair the filter skipped has none).
    #[cfg(test)]
    pub(crate) fn obstacle_manifolds(&self) -> usize {
        self.narrow_phase
            .contact_pairs()
            .filter(|pair| {
                let tag = |handle: ColliderHandle| self.colliders[handle].user_data;
                tag(pair.collider1).max(tag(pair.collider2)) >= OBSTACLE_TAG
            })
            .map(|pair| match &pair.contacts {
                PairContacts::Rigid(rigid) => rigid.manifolds.len(),
                _ => 0,
            })
            .sum()
    }

    /// The contact points of the narrow phase's pairs, ordered by piece and partner (not
    /// by rapier's pair bookkeeping, which depends on when pairs came near), each pair's
    /// points in its manifolds' order.
    fn collect_points(
        &mut self,
        body: &Body,
        config: &Configuration,
        lengths_m: &[f64],
        law: &ContactLaw,
        out: &mut Vec<ContactPoint>,
    ) {
        self.touching.clear();
        for pair in self.narrow_phase.contact_pairs() {
            let PairContacts::Rigid(rigid) = &pair.contacts else {
                continue;
            };
            if rigid.manifolds.iter().all(|m| m.points.is_empty()) {
                continue;
            }
            let tag1 = self.colliders[pair.collider1].user_data;
            let tag2 = self.colliders[pair.collider2].user_data;
            self.touching.push((
                tag1.min(tag2),
                tag1.max(tag2),
                pair.collider1,
                pair.collider2,
            ));
        }
        // A pair's tags are unique to it.
        self.touching
            .sort_unstable_by_key(|&(low, high, ..)| (low, high));
        out.clear();
        for &(_, _, collider1, collider2) in &self.touching {
            let Some(pair) = self.narrow_phase.contact_pair(collider1, collider2) else {
                continue;
            };
            let PairContacts::Rigid(rigid) = &pair.contacts else {
                continue;
            };
            let tag1 = self.colliders[pair.collider1].user_data;
            let tag2 = self.colliders[pair.collider2].user_data;
            // Put a piece first: obstacles carry the tag bit.
            let (piece_tag, other_tag, flipped) = if tag1 < OBSTACLE_TAG {
                (tag1, tag2, false)
            } else {
                (tag2, tag1, true)
            };
            let piece = piece_tag as usize;
            let (friction, obstacle_pose) = if other_tag >= OBSTACLE_TAG {
                let k = (other_tag - OBSTACLE_TAG) as usize;
                let handle = if flipped {
                    pair.collider1
                } else {
                    pair.collider2
                };
                (
                    self.obstacles[k].friction(),
                    Some(*self.colliders[handle].position()),
                )
            } else {
                (GEL_ON_GEL_FRICTION, None)
            };
            // The smaller of the two faces bounds the area that can touch.
            let face_area = |i: usize| lengths_m[i] * body.segments[i].width_m;
            let contact_area_m2 = if other_tag >= OBSTACLE_TAG {
                face_area(piece)
            } else {
                face_area(piece).min(face_area(other_tag as usize))
            };
            for manifold in &rigid.manifolds {
                let stiffness_n_per_m =
                    law.point_stiffness_n_per_m(contact_area_m2, manifold.points.len());
                // rapier's local_n1 points from collider 1 towards collider 2.
                let n1 = from_glam(manifold.local_n1);
                let frame1 = if flipped {
                    self.colliders[pair.collider1].position().rotation
                } else {
                    pose(&config.position_m[piece], &config.orientation[piece]).rotation
                };
                let n1_world = from_glam(frame1 * to_glam(&n1));
                let normal = if flipped { n1_world } else { -n1_world };
                let normal = normal.normalize();
                let first = out.len();
                for contact in &manifold.points {
                    let (local_piece, local_other) = if flipped {
                        (contact.local_p2, contact.local_p1)
                    } else {
                        (contact.local_p1, contact.local_p2)
                    };
                    let partner = match obstacle_pose {
                        Some(p) => Partner::Fixed(from_glam(p * local_other)),
                        None => Partner::Piece {
                            index: other_tag as usize,
                            local_m: from_glam(local_other),
                        },
                    };
                    let mut point = ContactPoint {
                        piece,
                        local_m: from_glam(local_piece),
                        partner,
                        normal,
                        friction,
                        stiffness_n_per_m,
                        lagged_normal_force_n: 0.0,
                        squeeze_n_s_per_m: 0.0,
                        film_shear_n_s_per_m: 0.0,
                        film_inflow_m_per_s: 0.0,
                    };
                    let gap = point.gap_m(&config.position_m, &config.orientation);
                    point.lagged_normal_force_n = stiffness_n_per_m * (-gap).max(0.0);
                    out.push(point);
                }
                if let (Some(mu), Some(surface)) = (
                    law.film_viscosity_pa_s,
                    out.get(first).map(|p| p.partner_world_m(config)),
                ) {
                    // The manifold's points share the face's film (the face it meets is
                    // flat, so any of its points gives the surface), leaning toward where
                    // its pressure acts.
                    let seg = &body.segments[piece];
                    let profile = FilmProfile::of_piece(
                        piece,
                        config,
                        lengths_m,
                        (seg.width_m, seg.thickness_m),
                        &self.chains,
                        (&normal, &surface),
                        self.prediction_m,
                    );
                    let share = film_share(mu, lengths_m[piece], seg.width_m, &profile);
                    let along: Vec<f64> = out[first..].iter().map(|p| p.local_m.x).collect();
                    for (point, w) in out[first..].iter_mut().zip(share.point_weights(&along)) {
                        point.squeeze_n_s_per_m = w * share.damping_n_s_per_m;
                        point.film_shear_n_s_per_m = w * share.shear_n_s_per_m;
                    }
                }
            }
        }
    }
}

/// rapier's default prediction distance in length units (`IntegrationParameters`).
const PREDICTION_LENGTH_UNITS: f64 = 0.02;

/// The margin by which rapier 0.36's broad phase fattens every tree leaf, in length
/// units (`BroadPhaseBvh::CHANGE_DETECTION_FACTOR`): a leaf is re-fitted, and its pairs
/// re-checked, only when its box leaves the margin; pieces whose fattened boxes overlap
/// stay narrow-phase pairs.
const BROAD_PHASE_MARGIN_LENGTH_UNITS: f64 = 0.04;

/// Largest broad-phase margin as a fraction of the shortest piece.
const BROAD_PHASE_MARGIN_PIECE_FRACTION: f64 = 1.0;

/// rapier's `length_unit` and normalized prediction distance for a robot of scale
/// `scale_m` made of pieces `lengths_m` long: the prediction distance stays
/// [`PREDICTION_LENGTH_UNITS`] × `scale_m` (DESIGN.md §4.7), while the length unit is
/// `scale_m` halved until the broad-phase margin is at most
/// [`BROAD_PHASE_MARGIN_PIECE_FRACTION`] of the shortest piece. At the robot's scale the
/// margin would be 1.2 mm for the 30 mm swimmer, so a piece would pair with every piece
/// within 2.4 mm along the strip (13 pairs per piece at 120 segments, O(N²) in all).
/// Halving (by powers of two) keeps the prediction distance the same to the bit. The
/// margin does not decide which contact points are found (rapier keeps a pair while
/// the margins overlap, and finds points only within the prediction distance), only how
/// often a moving piece's leaf is re-fitted, with one exception: parry keeps a
/// manifold's points from step to step while they slide less than 1 mm (a fixed 1e-6 m²
/// in `ContactManifold::try_update_contacts`), however far apart the pieces move along
/// the normal, and such stale points now end when the two margins part. With a margin
/// of a quarter piece that happened on the curling 120-piece strip (points 0.7–1.1 mm
/// apart, beyond the 0.6 mm prediction distance); at one piece it did not
/// (`sim::tests::pruned_detection_finds_the_collision_pipelines_points`).
fn broad_phase_length_unit(scale_m: f64, lengths_m: &[f64]) -> (f64, f64) {
    let shortest_m = lengths_m.iter().copied().fold(f64::INFINITY, f64::min);
    let mut halvings = 0;
    while halvings < 20
        && BROAD_PHASE_MARGIN_LENGTH_UNITS * scale_m / f64::from(1u32 << halvings)
            > BROAD_PHASE_MARGIN_PIECE_FRACTION * shortest_m
    {
        halvings += 1;
    }
    let factor = f64::from(1u32 << halvings);
    (scale_m / factor, PREDICTION_LENGTH_UNITS * factor)
}

/// For every piece, the pieces it never collides with (sorted): those at most
/// [`NEIGHBOUR_EXCLUSION_JOINTS`] joints away, and those whose material distance along
/// the body (through the pieces between them, at `lengths_m`) is shorter than
/// [`FOLD_ARC_THICKNESSES`] times the thinner sheet. A search from each piece stops at
/// that distance, so the lists stay short at any resolution.
fn excluded_neighbours(body: &Body, lengths_m: &[f64]) -> Vec<Vec<usize>> {
    let n = body.segments.len();
    // Each piece's neighbours with the point where they attach to it, in its frame.
    let mut adjacent: Vec<Vec<(usize, Vector3<f64>)>> = vec![Vec::new(); n];
    for joint in &body.joints {
        let Some(parent) = joint.parent_body() else {
            continue;
        };
        let on_parent = match joint.parent {
            Attachment::Rigid { offset_m, .. } => offset_m,
            _ => Vector3::x() * (0.5 * lengths_m[parent]),
        };
        adjacent[parent].push((joint.child, on_parent));
        adjacent[joint.child].push((parent, Vector3::x() * (-0.5 * lengths_m[joint.child])));
    }
    let mut excluded = vec![Vec::new(); n];
    for (start, list) in excluded.iter_mut().enumerate() {
        let fold_m = FOLD_ARC_THICKNESSES * body.segments[start].thickness_m;
        // (piece, the neighbour it was reached from, joints, distance from start's end).
        let mut frontier = vec![(start, usize::MAX, 0usize, 0.0_f64)];
        while let Some((piece, from, joints, distance_m)) = frontier.pop() {
            let entry = adjacent[piece]
                .iter()
                .find(|(q, _)| *q == from)
                .map(|(_, p)| *p);
            for &(next, exit) in &adjacent[piece] {
                if next == from {
                    continue;
                }
                // Crossing `piece` from where `from` attaches to where `next` does.
                let through_m = entry.map_or(0.0, |e| (exit - e).norm());
                let reach_m = distance_m + through_m;
                let fold = FOLD_ARC_THICKNESSES * body.segments[next].thickness_m;
                if joints < NEIGHBOUR_EXCLUSION_JOINTS || reach_m < fold.min(fold_m) {
                    list.push(next);
                    frontier.push((next, piece, joints + 1, reach_m));
                }
            }
        }
        list.sort_unstable();
    }
    excluded
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::model::material::Material;

    fn strip(segments: usize, length_m: f64) -> Body {
        let sheet = crate::model::body::Sheet {
            thickness_m: 0.5e-3,
            wire_angle_rad: 0.0,
        };
        Body::strip(&Material::sp1(), sheet, length_m, 5e-3, segments, false)
    }

    fn lengths(body: &Body) -> Vec<f64> {
        body.segments.iter().map(|s| s.length_m).collect()
    }

    #[test]
    fn broad_phase_margin_follows_the_pieces_and_prediction_stays() {
        // The 30 mm swimmer strip at 30 and 120 pieces, the 7.5 mm walker at 6 per limb.
        for (scale, piece) in [(0.03, 1e-3), (0.03, 0.25e-3), (7.5e-3, 2.5e-3 / 6.0)] {
            let (unit, normalized) = broad_phase_length_unit(scale, &[5e-3, piece]);
            let margin = BROAD_PHASE_MARGIN_LENGTH_UNITS * unit;
            assert!(margin <= BROAD_PHASE_MARGIN_PIECE_FRACTION * piece);
            assert!(2.0 * margin > BROAD_PHASE_MARGIN_PIECE_FRACTION * piece);
            let params = IntegrationParameters {
                length_unit: unit,
                normalized_prediction_distance: normalized,
                ..IntegrationParameters::default()
            };
            // Bit for bit the prediction distance of the robot's scale.
            let at_scale = IntegrationParameters {
                length_unit: scale,
                ..IntegrationParameters::default()
            };
            assert_eq!(params.prediction_distance(), at_scale.prediction_distance());
        }
    }

    #[test]
    fn coarse_pieces_exclude_two_joints() {
        // 1 mm pieces of a 0.5 mm sheet: the fold (0.785 mm) is shorter than a piece, so
        // the two-joint rule decides: piece 5 never meets 3, 4, 6, 7.
        let body = strip(30, 0.03);
        let excluded = excluded_neighbours(&body, &lengths(&body));
        assert_eq!(excluded[5], vec![3, 4, 6, 7]);
        assert_eq!(excluded[0], vec![1, 2]);
    }

    #[test]
    fn fine_pieces_exclude_a_fold_length() {
        // 0.25 mm pieces: pieces whose facing ends are closer than π h/2 = 0.785 mm
        // along the strip (at most 3 pieces between them) never collide.
        let body = strip(120, 0.03);
        let excluded = excluded_neighbours(&body, &lengths(&body));
        assert_eq!(excluded[60], vec![56, 57, 58, 59, 61, 62, 63, 64]);
        assert_eq!(excluded[119], vec![115, 116, 117, 118]);
    }

    #[test]
    fn walker_hub_and_limbs() {
        let geometry = crate::model::body::WalkerGeometry {
            hub_length_m: 2.5e-3,
            hub_width_m: 2.5e-3,
            leg_length_m: 2.5e-3,
            arm_length_m: 3e-3,
            limb_width_m: 1.5e-3,
            segments_per_limb: 2,
        };
        let sheet = crate::model::body::Sheet {
            thickness_m: 0.5e-3,
            wire_angle_rad: 0.0,
        };
        let body = Body::walker(&Material::sp1(), sheet, &geometry);
        let excluded = excluded_neighbours(&body, &lengths(&body));
        // Two pieces per limb: everything is within two joints of the hub, and jointed
        // pieces exclude each other both ways.
        let parents = body.parents();
        for (piece, parent) in parents.iter().enumerate() {
            if let Some(p) = parent {
                assert!(excluded[piece].contains(p) && excluded[*p].contains(&piece));
            }
        }
        for list in &excluded {
            assert!(list.windows(2).all(|w| w[0] < w[1]));
        }
        let hub = parents.iter().position(Option::is_none).unwrap();
        assert_eq!(excluded[hub].len(), body.segments.len() - 1);
    }
}
