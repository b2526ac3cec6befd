//! A spatial model as constants, for targets without the (`std`-only) URDF reader.
//!
//! A [`ModelSpec`] lists what [`SpatialModel`]'s constructors take, body by body, with each body's
//! final inertia (links on fixed joints already merged in), so that [`ModelSpec::build`] replays
//! [`SpatialModel::new`], [`SpatialModel::add_body`] and [`SpatialModel::add_frame`] and the model
//! crate computes its own cached forms. `flight-trace model FILE.urdf` writes a spec as Rust
//! source with every number in its shortest round-trip form; a test rebuilds the shipped arm from
//! its generated constants and checks it against the URDF reader's model bit for bit.

use spacearm_model::spatial::{
    Frame, JointKind, Pose, SpatialError, SpatialInertia, SpatialModel, Vec3,
};

/// One moving body: the arguments of [`SpatialModel::add_body`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodySpec {
    /// The parent body's index (the base is 0).
    pub parent: usize,
    /// The joint frame at `q = 0` in the parent's frame.
    pub placement: Pose,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The joint axis in the child frame (unit).
    pub axis: Vec3,
    /// The joint's coordinate index.
    pub coordinate: usize,
    /// The body's spatial inertia about its origin, everything rigidly fixed to it included.
    pub inertia: SpatialInertia,
}

/// A whole free-floating tree: base inertia, bodies (parents first) and named frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSpec {
    /// The base's spatial inertia (links fixed to it merged in).
    pub base: SpatialInertia,
    /// The moving bodies, in model order.
    pub bodies: &'static [BodySpec],
    /// The named frames, in model order.
    pub frames: &'static [Frame],
}

impl ModelSpec {
    /// Builds the model through the model crate's constructors.
    pub fn build(&self) -> Result<SpatialModel, SpatialError> {
        let mut model = SpatialModel::new(self.base);
        for b in self.bodies {
            model.add_body(
                b.parent,
                b.placement,
                b.kind,
                b.axis,
                b.coordinate,
                b.inertia,
            )?;
        }
        for f in self.frames {
            model.add_frame(f.body, f.placement)?;
        }
        model.finish()
    }
}
