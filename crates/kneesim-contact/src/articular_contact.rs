//! [`ArticularContact`]: elastic-foundation contact between a rigid surface (the femoral
//! component) and a compliant one (an insert compartment, a patellar button).

use kneesim_mesh::SurfaceMesh;
use kneesim_trajectory::{BodyState, ContactPatch, ContactPoint, ContactSet, PressureElement};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::{
    ContactError, ContactStiffness, CoulombFriction, ElasticFoundation, ElasticFoundationSettings,
    HeightField, SurfaceElement, SurfaceElements,
};

/// The candidate set is rebuilt once the relative motion since the last rebuild could have
/// closed this fraction of the search margin.
const RECULL_FRACTION: f64 = 1.0 / 3.0;

/// The contact's load on the rigid body, its linearisation, and its record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactLoad {
    /// Force on the rigid body, elastic pressure plus friction (N, world); the compliant body
    /// carries its opposite.
    pub force_n: Vector3<f64>,
    /// Moment of that force about the world origin (N·m).
    pub moment_nm: Vector3<f64>,
    /// The resultant of the elastic pressure alone (N, world).
    pub pressure_force_n: Vector3<f64>,
    /// The friction force at the centre of pressure (N, world).
    pub friction_n: Vector3<f64>,
    /// Centre of pressure (m, world).
    pub centre_of_pressure: Point3<f64>,
    /// Normal stiffness `Σ (dp/dδ)·A` of the loaded elements (N/m): the force's growth per
    /// metre of approach along the normal.
    pub normal_stiffness_n_per_m: f64,
    /// The loaded elements' material stiffness for small translations and rotations of the
    /// rigid body (world). Its translation block's normal part is
    /// [`normal_stiffness_n_per_m`](Self::normal_stiffness_n_per_m) for a flat patch; on a
    /// conforming one its tangential part is what centres the rigid body in the dish.
    pub stiffness: ContactStiffness,
    /// The same sums weighted by each element's pressure force `pᵢ·Aᵢ` instead of its
    /// stiffness (N, N·m, N·m²; world): per-element Hunt–Crossley damping `pᵢ·(1 + β·δ̇ᵢ)`
    /// resists a relative velocity `[v; ω]` of the rigid body with `β` times this tensor's
    /// `K(o)·[v; ω]`. Its normal part is the pressure resultant's magnitude for a flat patch.
    pub pressure_tensor: ContactStiffness,
    /// The record: one point at the centre of pressure carrying the whole load, and the patch.
    pub contact: ContactSet,
}

/// Sums of one evaluation.
#[derive(Default)]
struct Accumulator {
    stiffness: f64,
    tensor: ContactStiffness,
    pressure_tensor: ContactStiffness,
    force: Vector3<f64>,
    moment: Vector3<f64>,
    weight: f64,
    world: Vector3<f64>,
    on_surface: Vector3<f64>,
    grid: nalgebra::Vector2<f64>,
    depth_sum: f64,
    area: f64,
    peak: f64,
    loaded: usize,
    depth: f64,
}

/// Elastic-foundation contact of a rigid surface on a compliant layer (Bei & Fregly 2004;
/// OpenSim-JAM's `Smith2018ArticularContactForce`): every element of the rigid surface
/// ([`SurfaceElements`]) that lies below the compliant surface ([`HeightField`]) is pressed in
/// by `δ` along the surface normal and carries `p(δ)·A` on its footprint `A` on that surface
/// (its area times the cosine between the normals; [`ElasticFoundation`]); friction
/// ([`CoulombFriction`]) acts at the centre of pressure against the slip velocity there. The
/// load comes with its linearisation (the normal stiffness and the material
/// [`ContactStiffness`] for translations and rotations), so that a caller can integrate it implicitly. Only elements within the search
/// margin are evaluated each step.
#[derive(Debug, Clone)]
pub struct ArticularContact {
    elements: SurfaceElements,
    surface: HeightField,
    foundation: ElasticFoundation,
    friction: CoulombFriction,
    settings: ElasticFoundationSettings,
    candidates: Vec<u32>,
    culled_at: Option<Isometry3<f64>>,
    active: Vec<u32>,
    activated_at: Option<Isometry3<f64>>,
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
            settings: *settings,
            candidates: Vec::new(),
            culled_at: None,
            active: Vec::new(),
            activated_at: None,
        })
    }

    /// Elements within the search margin at the last rebuild of the candidate set.
    pub fn candidate_count(&self) -> usize {
        self.candidates.len()
    }

    /// Elements currently evaluated every step: the candidates within the active margin.
    pub fn active_count(&self) -> usize {
        self.active.len()
    }

    /// The compliant surface's height field.
    pub fn surface(&self) -> &HeightField {
        &self.surface
    }

    /// Penetration `δ` (m, > 0 inside) of a point given in grid coordinates
    /// ([`HeightField::coordinates`]), with the surface sample above it; `None` beyond the rim.
    #[inline]
    fn depth(&self, c: &Vector3<f64>) -> Option<(f64, crate::SurfaceSample)> {
        let s = self.surface.sample(c.x, c.y)?;
        let depth = (s.height_m - c.z) * s.normal.dot(&self.surface.up());
        Some((depth, s))
    }

    /// The surface sample above element `e` if the element lies within `margin` of the surface
    /// (perpendicular depth > −margin); `grid` is the map from the rigid body's frame to grid
    /// coordinates at the bodies' relative pose. A height-only test rejects most elements first: the
    /// perpendicular depth is at most the vertical one.
    #[inline]
    fn within(
        &self,
        e: &SurfaceElement,
        grid: (&nalgebra::Matrix3<f64>, &Vector3<f64>),
        margin: f64,
    ) -> Option<crate::SurfaceSample> {
        let g = grid.0 * e.position.coords + grid.1;
        if !self
            .surface
            .height_m(g.x, g.y)
            .is_some_and(|h| h - g.z > -margin)
        {
            return None;
        }
        self.depth(&g)
            .and_then(|(depth, s)| (depth > -margin).then_some(s))
    }

    /// An upper bound on how far any element has moved relative to the compliant body between
    /// the relative poses `at` and `relative` (m).
    fn moved_since(&self, relative: &Isometry3<f64>, at: &Isometry3<f64>) -> f64 {
        let centre = self.elements.centre;
        let shift = (relative * centre - at * centre).norm();
        let turn = (relative.rotation * at.rotation.inverse()).angle();
        shift + turn * self.elements.radius_m
    }

    /// Rebuilds the candidate set if the bodies have moved enough since the last rebuild;
    /// `true` if it did.
    fn refresh_candidates(&mut self, relative: &Isometry3<f64>) -> bool {
        if let Some(at) = &self.culled_at
            && self.moved_since(relative, at) < RECULL_FRACTION * self.settings.search_margin_m
        {
            return false;
        }
        let margin = self.settings.search_margin_m;
        let facing = self.settings.min_facing_cos;
        self.candidates.clear();
        let (to_grid, offset) = self.surface.coordinates_map(relative);
        let rotation = relative.rotation.to_rotation_matrix();
        for (i, e) in self.elements.elements.iter().enumerate() {
            if let Some(s) = self.within(e, (&to_grid, &offset), margin)
                && (rotation * e.normal).dot(&s.normal) <= -facing
            {
                self.candidates.push(i as u32);
            }
        }
        self.culled_at = Some(*relative);
        true
    }

    /// Rebuilds the active set — the candidates within the active margin of the surface — if
    /// the candidate set was rebuilt or the bodies have moved a third of that margin since.
    /// An element left out was farther from the surface than the margin, so it cannot have
    /// reached it before the next rebuild: the loads are those of all candidates, element for
    /// element, at a fraction of the cost (most candidates of a conforming patch hover above
    /// it).
    fn refresh_active(&mut self, relative: &Isometry3<f64>, candidates_rebuilt: bool) {
        let margin = self
            .settings
            .active_margin_m
            .min(self.settings.search_margin_m);
        if !candidates_rebuilt
            && let Some(at) = &self.activated_at
            && self.moved_since(relative, at) < RECULL_FRACTION * margin
        {
            return;
        }
        self.active.clear();
        let (to_grid, offset) = self.surface.coordinates_map(relative);
        for &i in &self.candidates {
            let e = &self.elements.elements[i as usize];
            if self.within(e, (&to_grid, &offset), margin).is_some() {
                self.active.push(i);
            }
        }
        self.activated_at = Some(*relative);
    }

    /// The load of the contact at the bodies' current states; with `field`, every loaded
    /// element is also pushed there (for pressure maps).
    pub fn evaluate(
        &mut self,
        rigid: &BodyState,
        compliant: &BodyState,
        mut field: Option<&mut Vec<PressureElement>>,
    ) -> ContactLoad {
        let relative = compliant.pose.inverse() * rigid.pose;
        let rebuilt = self.refresh_candidates(&relative);
        self.refresh_active(&relative, rebuilt);
        let facing = self.settings.min_facing_cos;
        let mut acc = Accumulator::default();
        let (to_grid, offset) = self.surface.coordinates_map(&relative);
        for &i in &self.active {
            let e = &self.elements.elements[i as usize];
            // Cheap rejection of the many candidates above the surface: the height alone.
            let g = to_grid * e.position.coords + offset;
            if !self.surface.height_m(g.x, g.y).is_some_and(|h| h > g.z) {
                continue;
            }
            let Some((depth, s)) = self.depth(&g) else {
                continue;
            };
            let c = g;
            // The element's footprint on the compliant surface carries the pressure.
            let cos = -(relative.rotation * e.normal).dot(&s.normal);
            if !(depth > 0.0) || cos < facing {
                continue;
            }
            let area = e.area_m2 * cos;
            let normal = compliant.pose.rotation * s.normal;
            let world = rigid.pose * e.position;
            let elastic = self.foundation.pressure_pa(depth);
            let k = self.foundation.pressure_slope_pa_per_m(depth) * area;
            acc.stiffness += k;
            acc.tensor.add(k, &world.coords, &normal);
            let f = normal * (elastic * area);
            let w = elastic * area;
            acc.pressure_tensor.add(w, &world.coords, &normal);
            acc.force += f;
            acc.moment += world.coords.cross(&f);
            acc.weight += w;
            acc.world += world.coords * w;
            let on_surface = self.surface.point(&Vector3::new(c.x, c.y, s.height_m));
            acc.on_surface += on_surface.coords * w;
            acc.grid += nalgebra::Vector2::new(c.x, c.y) * w;
            acc.depth_sum += depth * w;
            acc.area += area;
            acc.peak = acc.peak.max(elastic);
            acc.loaded += 1;
            acc.depth = acc.depth.max(depth);
            if let Some(field) = field.as_deref_mut() {
                field.push(PressureElement {
                    on_surface,
                    pressure_pa: elastic,
                    area_m2: area,
                    normal: s.normal,
                    triangle: s.triangle,
                });
            }
        }
        self.finish(acc, rigid, compliant)
    }

    /// Adds friction at the centre of pressure and turns the sums into the load and record.
    fn finish(&self, acc: Accumulator, rigid: &BodyState, compliant: &BodyState) -> ContactLoad {
        if !(acc.weight > 0.0) {
            return ContactLoad::default();
        }
        // The contact point on each surface: the compliant surface's point under the centre of
        // pressure (its grid coordinates pressure-weighted), and the rigid surface's, pressed
        // in by the mean depth along that surface's normal below it — both on their surfaces,
        // where a mean of the elements' positions would lie inside them (the chord of a
        // curved patch: 0.3 mm for a ±5 mm patch on a 38 mm condyle).
        let grid = acc.grid / acc.weight;
        let (cop_on_surface, surface_normal) = match self.surface.sample(grid.x, grid.y) {
            Some(s) => (
                self.surface
                    .point(&Vector3::new(grid.x, grid.y, s.height_m)),
                s.normal,
            ),
            None => (
                Point3::from(acc.on_surface / acc.weight),
                compliant.pose.rotation.inverse() * acc.force.normalize(),
            ),
        };
        let pressed = cop_on_surface - surface_normal * (acc.depth_sum / acc.weight);
        let cop_on_rigid = rigid.pose.inverse() * (compliant.pose * pressed);
        let cop = Point3::from(acc.world / acc.weight);
        let normal_force = acc.force.norm();
        let normal = acc.force / normal_force;
        let slip = rigid.velocity_at(&cop) - compliant.velocity_at(&cop);
        let tangential = slip - normal * slip.dot(&normal);
        let speed = tangential.norm();
        let friction = if speed > 0.0 {
            -tangential / speed * (self.friction.coefficient(speed) * normal_force)
        } else {
            Vector3::zeros()
        };
        let world_on_surface = compliant.pose * cop_on_surface;
        ContactLoad {
            force_n: acc.force + friction,
            moment_nm: acc.moment + cop.coords.cross(&friction),
            pressure_force_n: acc.force,
            friction_n: friction,
            centre_of_pressure: cop,
            normal_stiffness_n_per_m: acc.stiffness,
            stiffness: acc.tensor,
            pressure_tensor: acc.pressure_tensor,
            contact: ContactSet {
                points: vec![ContactPoint {
                    world: nalgebra::center(&(rigid.pose * cop_on_rigid), &world_on_surface),
                    on_femur: cop_on_rigid,
                    on_other: cop_on_surface,
                    normal,
                    normal_force,
                    friction_force: friction,
                    penetration: acc.depth,
                }],
                patch: Some(ContactPatch {
                    area_m2: acc.area,
                    peak_pressure_pa: acc.peak,
                    mean_pressure_pa: normal_force / acc.area,
                    loaded_elements: acc.loaded,
                }),
            },
        }
    }
}
