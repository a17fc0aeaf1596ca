//! [`ArticularContact`]: elastic-foundation contact between a rigid surface (the femoral
//! component) and a compliant one (an insert compartment, a patellar button).

use kneesim_mesh::SurfaceMesh;
use kneesim_trajectory::{
    BodyState, ContactPatch, ContactPoint, ContactSet, MAX_SLIDING_NODES, PressureElement,
    SlidingDeposit, SlidingField,
};
use nalgebra::{Isometry3, Point3, Vector3, Vector6};

use crate::active_set::{ActiveSet, straddle_span};
use crate::centre_of_pressure_motion::CentreSums;
use crate::stiffness_sum::StiffnessSum;
use crate::{CentreOfPressureMotion, ContactLoad};
use crate::{
    ContactError, CoulombFriction, CoveredPart, CullStatistics, ElasticFoundation,
    ElasticFoundationSettings, HeightField, SurfaceElements,
};

/// Sums of one evaluation, all in the compliant surface's grid frame
/// ([`HeightField::grid_frame`]); [`ArticularContact::finish`] takes them to the world once.
#[derive(Default)]
struct Accumulator {
    /// `Σ kᵢ` (N/m).
    stiffness: f64,
    /// `Σ kᵢ·gᵢ·gᵢᵀ`.
    tensor: StiffnessSum,
    /// `Σ pᵢAᵢ·gᵢ·gᵢᵀ`.
    pressure_tensor: StiffnessSum,
    /// `Σ kᵢ·gᵢ` and `Σ kᵢ·xᵢ·gᵢᵀ`.
    centre: CentreSums,
    /// `Σ pᵢAᵢ·nᵢ` (N).
    force: Vector3<f64>,
    /// `Σ pᵢAᵢ·(xᵢ × nᵢ)` about the grid origin (N·m).
    moment: Vector3<f64>,
    /// `Σ pᵢAᵢ` (N).
    weight: f64,
    /// `Σ pᵢAᵢ·xᵢ`: the elements' positions.
    position: Vector3<f64>,
    /// `Σ pᵢAᵢ·(uᵢ, vᵢ, hᵢ)`: the points of the compliant surface above them.
    on_surface: Vector3<f64>,
    depth_sum: f64,
    area: f64,
    peak: f64,
    loaded: usize,
    depth: f64,
}

impl Accumulator {
    /// Adds a loaded element at `x` (grid frame) under surface normal `n` (grid frame),
    /// pressed by `depth` over footprint `area` at pressure `pressure`, of stiffness `k`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        x: &Vector3<f64>,
        n: &Vector3<f64>,
        height_m: f64,
        depth: f64,
        area: f64,
        pressure: f64,
        k: f64,
    ) {
        let w = pressure * area;
        let m = x.cross(n);
        self.stiffness += k;
        self.tensor.add(k, n, &m);
        self.pressure_tensor.add(w, n, &m);
        self.centre.add(k, depth, x, n, &m);
        self.force += n * w;
        self.moment += m * w;
        self.weight += w;
        self.position += x * w;
        self.on_surface += Vector3::new(x.x, x.y, height_m) * w;
        self.depth_sum += depth * w;
        self.area += area;
        self.peak = self.peak.max(pressure);
        self.loaded += 1;
        self.depth = self.depth.max(depth);
    }

    /// The sums that carry the centre of pressure, with the rigid body at `rigid_in_grid`
    /// (its pose in the grid frame at this evaluation).
    fn centre_of_pressure_motion(&self, rigid_in_grid: Isometry3<f64>) -> CentreOfPressureMotion {
        let (stiffness_sum, stiffness_depth_sum, stiffness_first_moment) = self.centre.finish();
        let (f, m) = (self.force, self.moment);
        CentreOfPressureMotion {
            rigid_in_grid,
            weight_n: self.weight,
            first_moment: self.position,
            mean_depth_m: self.depth_sum / self.weight,
            normal: f.normalize(),
            pressure_sum: Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z),
            stiffness_depth_sum,
            stiffness_sum,
            stiffness_first_moment,
        }
    }
}

/// An element straddling the patch's edge: the part pressed in, with the depth linear across
/// it (the surface's tangent plane under the centroid): its fraction of the element, its mean
/// depth and its centroid (grid frame); `None` if no part is pressed in. `x` is the element's
/// centroid and `depth` its depth there, both in the grid frame of `to_grid`.
#[inline]
fn straddling_part(
    e: &crate::SurfaceElement,
    s: &crate::GridSample,
    to_grid: &nalgebra::Matrix3<f64>,
    x: &Vector3<f64>,
    depth: f64,
) -> Option<(f64, f64, Vector3<f64>)> {
    let nz = s.normal().z;
    let corners = e.corners.map(|c| to_grid * c);
    let vertex_depth = corners.map(|c| depth + nz * (s.slope[0] * c.x + s.slope[1] * c.y - c.z));
    let part = CoveredPart::of_triangle(corners.map(|c| x + c), vertex_depth)?;
    Some((part.fraction, part.mean_depth_m, part.centroid))
}

/// The rigid body's velocity field relative to the compliant body's, in the compliant
/// surface's grid frame: `v(x) = a + w × x` for grid coordinates `x`.
struct RelativeTwist {
    a: Vector3<f64>,
    w: Vector3<f64>,
}

impl RelativeTwist {
    /// From the world velocities: the difference of the two material velocities at a world
    /// point `p`, `Δv(p) = (v_r − ω_r × c_r) − (v_c − ω_c × c_c) + (ω_r − ω_c) × p`, rotated into
    /// the grid frame with `p` written in grid coordinates.
    fn in_grid(rigid: &BodyState, compliant: &BodyState, surface: &HeightField) -> Self {
        let grid_in_world = compliant.pose * surface.grid_frame();
        let omega = rigid.angvel - compliant.angvel;
        let offset = (rigid.linvel - rigid.angvel.cross(&rigid.com.coords))
            - (compliant.linvel - compliant.angvel.cross(&compliant.com.coords));
        let t = grid_in_world.translation.vector;
        let r_inv = grid_in_world.rotation.inverse();
        Self {
            a: r_inv * (offset + omega.cross(&t)),
            w: r_inv * omega,
        }
    }

    #[inline]
    fn velocity_at(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.a + self.w.cross(x)
    }

    /// Deposits an element's sliding at grid point `at` (on the compliant surface, normal `n`)
    /// into `field`: the tangential part of the relative velocity there, with the element's
    /// footprint, pressure and the friction coefficient at that speed, over `dt_s`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn deposit(
        &self,
        field: &mut SlidingField,
        friction: &CoulombFriction,
        at: &Vector3<f64>,
        n: &Vector3<f64>,
        area: f64,
        pressure: f64,
        dt_s: f64,
    ) {
        let v = self.velocity_at(at);
        let tangential = v - n * n.dot(&v);
        field.deposit(&SlidingDeposit {
            grid_uv: [at.x, at.y],
            area_m2: area,
            pressure_pa: pressure,
            sliding_m_s: tangential,
            friction_coefficient: friction.coefficient(tangential.norm()),
            dt_s,
        });
    }
}

/// Elastic-foundation contact of a rigid surface on a compliant layer (Bei & Fregly 2004;
/// OpenSim-JAM's `Smith2018ArticularContactForce`): every element of the rigid surface
/// ([`SurfaceElements`]) that lies below the compliant surface ([`HeightField`]) is pressed in
/// by `δ` along the surface normal and carries `p(δ)·A` on its footprint `A` on that surface
/// (its area times the cosine between the normals; [`ElasticFoundation`]); friction
/// ([`CoulombFriction`]) acts at the centre of pressure against the slip velocity there. The
/// load comes with its linearisation (the normal stiffness and the material
/// [`ContactStiffness`](crate::ContactStiffness) for translations and rotations), so that a caller can integrate it implicitly. Only elements within the search
/// margin are evaluated at each evaluation.
#[derive(Debug, Clone)]
pub struct ArticularContact {
    elements: SurfaceElements,
    surface: HeightField,
    foundation: ElasticFoundation,
    friction: CoulombFriction,
    min_facing_cos: f64,
    active: ActiveSet,
    leaving: Vec<(u32, Option<f64>)>,
}

impl ArticularContact {
    /// The contact of `rigid` (rigid body frame) on `compliant` (compliant body frame), the
    /// compliant surface seen along `up` (its body frame: +y for an insert, the dome axis for a
    /// patellar button). `name` names the surface in errors.
    ///
    /// # Errors
    /// [`ContactError`] if the compliant surface has no triangle facing `up` or is too large.
    pub fn new(
        name: &str,
        rigid: &SurfaceMesh,
        compliant: &SurfaceMesh,
        up: Vector3<f64>,
        foundation: ElasticFoundation,
        friction: CoulombFriction,
        settings: &ElasticFoundationSettings,
    ) -> Result<Self, ContactError> {
        let surface = HeightField::new(
            name,
            compliant,
            up,
            settings.min_facing_cos,
            settings.grid_cell_m,
        )?;
        let elements = SurfaceElements::new(rigid, settings.max_element_area_m2);
        if elements.is_empty() {
            return Err(ContactError::EmptySurface(format!(
                "femoral side of the {name}"
            )));
        }
        Ok(Self {
            elements,
            surface,
            foundation,
            friction,
            min_facing_cos: settings.min_facing_cos,
            active: ActiveSet::new(settings),
            leaving: Vec::new(),
        })
    }

    /// Elements within the search margin at the last rebuild of the candidate set.
    pub fn candidate_count(&self) -> usize {
        self.active.candidate_count()
    }

    /// The work done since the contact was built.
    pub fn statistics(&self) -> CullStatistics {
        self.active.statistics()
    }

    /// Elements currently evaluated at every evaluation: the candidates within the active margin.
    pub fn active_count(&self) -> usize {
        self.active.active().len()
    }

    /// The compliant surface's height field.
    pub fn surface(&self) -> &HeightField {
        &self.surface
    }

    /// Lowers the compliant surface by `depth_m(u, v)` (m, grid coordinates of
    /// [`HeightField::grid_frame`]), as wear does ([`HeightField::lower`]); the candidate set
    /// is rebuilt at the next evaluation.
    pub fn lower_surface(&mut self, depth_m: impl Fn(f64, f64) -> f64) {
        self.surface.lower(depth_m);
        self.active.reset();
    }

    /// The load of the contact at the bodies' current states; with `field`, every loaded
    /// element is also pushed there (for pressure maps).
    pub fn evaluate(
        &mut self,
        rigid: &BodyState,
        compliant: &BodyState,
        field: Option<&mut Vec<PressureElement>>,
    ) -> ContactLoad {
        self.evaluate_recording(rigid, compliant, field, None)
    }

    /// An empty [`SlidingField`] on this contact's compliant surface: a grid of spacing
    /// `spacing_m` (coarser if it would pass [`MAX_SLIDING_NODES`]) in the height field's own grid frame ([`HeightField::grid_frame`]), each
    /// node at the surface's height there, for
    /// [`evaluate_recording`](Self::evaluate_recording) to fill. `name` names the surface.
    pub fn sliding_field(&self, name: &str, spacing_m: f64) -> SlidingField {
        let [eu, ev] = self.surface.extent_m();
        // Coarser than asked where the surface is so large that the grid would pass
        // MAX_SLIDING_NODES (a hostile or mis-scaled component).
        let fit = ((eu + spacing_m) * (ev + spacing_m) / MAX_SLIDING_NODES as f64).sqrt();
        let spacing_m = spacing_m.max(fit * 1.01);
        let nodes = [
            (eu / spacing_m).floor() as usize + 1,
            (ev / spacing_m).floor() as usize + 1,
        ];
        let heights = (0..nodes[1])
            .flat_map(|j| (0..nodes[0]).map(move |i| (i, j)))
            .map(|(i, j)| self.height_near(i as f64 * spacing_m, j as f64 * spacing_m))
            .collect();
        SlidingField::new(name, self.surface.grid_frame(), spacing_m, nodes, heights)
    }

    /// The surface's height at grid point (u, v), or a hair inside it where (u, v) is on the
    /// grid's last row or column or the rim of the surface; NaN off the surface.
    fn height_near(&self, u: f64, v: f64) -> f64 {
        let e = 1e-3 * self.surface.cell_m();
        [
            (0.0, 0.0),
            (-e, 0.0),
            (0.0, -e),
            (-e, -e),
            (e, 0.0),
            (0.0, e),
            (e, e),
        ]
        .iter()
        .find_map(|(du, dv)| self.surface.height_m(u + du, v + dv))
        .unwrap_or(f64::NAN)
    }

    /// [`evaluate`](Self::evaluate), also depositing every loaded element's sliding into
    /// `sliding` (a field made by [`sliding_field`](Self::sliding_field)) for the interval
    /// `dt_s` this evaluation stands for: at the element's point on the compliant surface, the
    /// rigid body's material velocity relative to the compliant body's, its tangential part
    /// (the femur sliding over the insert or button), with its pressure, footprint and the
    /// friction coefficient at that speed.
    pub fn evaluate_recording(
        &mut self,
        rigid: &BodyState,
        compliant: &BodyState,
        mut field: Option<&mut Vec<PressureElement>>,
        mut sliding: Option<(&mut SlidingField, f64)>,
    ) -> ContactLoad {
        let relative = compliant.pose.inverse() * rigid.pose;
        let (to_grid, offset) = self.surface.coordinates_map(&relative);
        self.active.update(
            &self.elements,
            &self.surface,
            &relative,
            (&to_grid, &offset),
        );
        let facing = self.min_facing_cos;
        let twist = sliding
            .as_ref()
            .map(|_| RelativeTwist::in_grid(rigid, compliant, &self.surface));
        let mut acc = Accumulator::default();
        self.leaving.clear();
        for &i in self.active.active() {
            let e = &self.elements.elements[i as usize];
            let x = to_grid * e.position.coords + offset;
            let Some(s) = self.surface.grid_sample(x.x, x.y) else {
                self.leaving.push((i, None));
                continue;
            };
            let n = s.normal();
            let depth = (s.height_m - x.z) * n.z;
            let ne = to_grid * e.normal;
            let span = straddle_span(&s, n.z, &ne, e.radius_m);
            if !(depth > -span) {
                if self.active.leaves(Some(-depth - span)) {
                    self.leaving.push((i, Some(-depth - span)));
                }
                continue;
            }
            // The element's footprint on the compliant surface carries the pressure.
            let cos = -ne.dot(&n);
            if cos < facing {
                continue;
            }
            let footprint = e.area_m2 * cos;
            let (fraction, depth, x) = if depth >= span {
                (1.0, depth, x)
            } else {
                let Some(part) = straddling_part(e, &s, &to_grid, &x, depth) else {
                    continue;
                };
                part
            };
            let area = footprint * fraction;
            let pressure = self.foundation.pressure_pa(depth);
            let k = self.foundation.pressure_slope_pa_per_m(depth) * area;
            acc.add(&x, &n, s.height_m, depth, area, pressure, k);
            if let (Some((field, dt_s)), Some(twist)) = (sliding.as_mut(), twist.as_ref()) {
                let at = Vector3::new(x.x, x.y, s.height_m);
                twist.deposit(field, &self.friction, &at, &n, area, pressure, *dt_s);
            }
            if let Some(field) = field.as_deref_mut() {
                field.push(PressureElement {
                    on_surface: self.surface.point(&Vector3::new(x.x, x.y, s.height_m)),
                    pressure_pa: pressure,
                    area_m2: area,
                    normal: self.surface.to_body(&n),
                    triangle: self.surface.triangle_at(&s),
                });
            }
        }
        if let Some((sliding, dt_s)) = sliding {
            sliding.advance(dt_s);
        }
        self.active.count_evaluation(acc.loaded);
        self.active.retire(&self.leaving);
        self.finish(acc, rigid, compliant)
    }

    /// Adds friction at the centre of pressure and turns the sums into the load and record.
    fn finish(&self, acc: Accumulator, rigid: &BodyState, compliant: &BodyState) -> ContactLoad {
        if !(acc.weight > 0.0) {
            return ContactLoad::default();
        }
        // The grid frame in the world: every sum is taken there once.
        let grid_in_body = self.surface.grid_frame();
        let grid_in_world = compliant.pose * grid_in_body;
        let pressure_force = grid_in_world.rotation * acc.force;
        let pressure_moment = grid_in_world.rotation * acc.moment
            + grid_in_world.translation.vector.cross(&pressure_force);
        // The contact point on each surface: the compliant surface's point under the centre of
        // pressure (its grid coordinates pressure-weighted), and the rigid surface's, pressed
        // in by the mean depth along that surface's normal below it — both on their surfaces,
        // where a mean of the elements' positions would lie inside them (the chord of a
        // curved patch: 0.3 mm for a ±5 mm patch on a 38 mm condyle).
        let grid = acc.on_surface.xy() / acc.weight;
        let (cop_on_surface, surface_normal) = match self.surface.sample(grid.x, grid.y) {
            Some(s) => (
                self.surface
                    .point(&Vector3::new(grid.x, grid.y, s.height_m)),
                s.normal,
            ),
            None => (
                grid_in_body * Point3::from(acc.on_surface / acc.weight),
                grid_in_body.rotation * acc.force.normalize(),
            ),
        };
        let pressed = cop_on_surface - surface_normal * (acc.depth_sum / acc.weight);
        let cop_on_rigid = rigid.pose.inverse() * (compliant.pose * pressed);
        let cop = grid_in_world * Point3::from(acc.position / acc.weight);
        let normal_force = pressure_force.norm();
        let normal = pressure_force / normal_force;
        let slip = rigid.velocity_at(&cop) - compliant.velocity_at(&cop);
        let tangential = slip - normal * slip.dot(&normal);
        let speed = tangential.norm();
        let friction = if speed > 0.0 {
            -tangential / speed * (self.friction.coefficient(speed) * normal_force)
        } else {
            Vector3::zeros()
        };
        let world_on_surface = compliant.pose * cop_on_surface;
        let centre_of_pressure_motion = acc.centre_of_pressure_motion(
            grid_in_body.inverse() * (compliant.pose.inverse() * rigid.pose),
        );
        ContactLoad {
            force_n: pressure_force + friction,
            moment_nm: pressure_moment + cop.coords.cross(&friction),
            pressure_force_n: pressure_force,
            friction_n: friction,
            centre_of_pressure: cop,
            normal_stiffness_n_per_m: acc.stiffness,
            stiffness: acc.tensor.stiffness().transformed(&grid_in_world),
            pressure_tensor: acc.pressure_tensor.stiffness().transformed(&grid_in_world),
            contact: ContactSet {
                points: vec![ContactPoint {
                    world: nalgebra::center(&(rigid.pose * cop_on_rigid), &world_on_surface),
                    on_femur: cop_on_rigid,
                    on_other: cop_on_surface,
                    normal,
                    normal_force_n: normal_force,
                    friction_force_n: friction,
                    penetration_m: acc.depth,
                }],
                patch: Some(ContactPatch {
                    area_m2: acc.area,
                    peak_pressure_pa: acc.peak,
                    mean_pressure_pa: normal_force / acc.area,
                    loaded_elements: acc.loaded,
                }),
            },
            centre_of_pressure_motion,
        }
    }

    /// The contact point of `load` (this contact's last evaluation) carried to the bodies'
    /// current states without visiting the elements: the centre of pressure moved to first
    /// order ([`CentreOfPressureMotion`]), the compliant surface's point under it, and the
    /// rigid surface's pressed in by the carried mean depth, and the penetration changed by
    /// the approach there (body frames as in [`ContactPoint`]). At the evaluation's own states it is the recorded point. The normal
    /// force and friction are the evaluation's. `None` for an unloaded evaluation or a
    /// centre carried off the surface.
    pub fn carried_point(
        &self,
        load: &ContactLoad,
        rigid: &BodyState,
        compliant: &BodyState,
    ) -> Option<ContactPoint> {
        let recorded = load.contact.points.first()?;
        let motion = &load.centre_of_pressure_motion;
        let grid_in_body = self.surface.grid_frame();
        let rigid_in_grid = grid_in_body.inverse() * (compliant.pose.inverse() * rigid.pose);
        let carried = motion.carried(&rigid_in_grid)?;
        let c = carried.centre;
        let s = self.surface.sample(c.x, c.y)?;
        let on_surface = self.surface.point(&Vector3::new(c.x, c.y, s.height_m));
        let pressed = on_surface - s.normal * carried.mean_depth_m;
        // The deepest element follows the approach there (moving along the normal relieves).
        let travel = grid_in_body.rotation * (carried.motion * c - c);
        let (world_pressed, world_on_surface) =
            (compliant.pose * pressed, compliant.pose * on_surface);
        Some(ContactPoint {
            world: nalgebra::center(&world_pressed, &world_on_surface),
            on_femur: rigid.pose.inverse() * world_pressed,
            on_other: on_surface,
            normal: compliant.pose.rotation * (grid_in_body.rotation * motion.normal),
            penetration_m: recorded.penetration_m - s.normal.dot(&travel),
            ..*recorded
        })
    }
}
