//! Controllers from typed parameter structs, for flight code without a text parser: the nominal
//! model as a [`SpacearmModel`] (a planar chain or a spatial free-floating tree), a kind's
//! parameters as its struct ([`crate::params`]), and the handle built in the caller's
//! [`SpacearmStorage`] with no allocation. Every value is checked by the model and control
//! crates' own constructors; an error names the field by its path (`nftsmc.reaching.eps`,
//! `model.spatial.bodies[2].axis`), the value and what was expected.

use crate::Sized as Inline;
use crate::params::{
    KindParams, SpacearmComputedTorquePdParams, SpacearmFastTsmcParams, SpacearmHosmcParams,
    SpacearmNftsmcDoParams, SpacearmNftsmcParams, SpacearmNftsmcRbfParams, SpacearmNftsmcWnnParams,
    SpacearmNonsingularTsmcParams, SpacearmTsmcParams,
};
use crate::{
    Failure, Held, Holder, Nominal, SPACEARM_ERROR_INPUT, SPACEARM_MAX_COORDINATES,
    SpacearmController, guarded,
};
use spacearm_control::{AnyController, ValidConfig};
use spacearm_model::spatial::{
    AttitudeControlled, FreeFloating, JointKind, MAX_JOINTS, Mat3, Pose, Quat, ReducedData,
    SpatialInertia, SpatialModel, Vec3, rigid_inertia,
};
use spacearm_model::{
    ChainParams, Dynamics, PlanarChain, ScaledModel, TwoLinkClosedForm, Vector, check_chain_values,
};

/// A planar chain (docs/SPEC.md §1).
pub const SPACEARM_MODEL_PLANAR: u32 = 0;
/// A spatial tree on a free-floating base (docs/SPEC.md §7).
pub const SPACEARM_MODEL_SPATIAL: u32 = 1;

/// Only the joints are actuated; the controlled coordinates are the joints.
pub const SPACEARM_BASE_FREE_FLOATING: u32 = 0;
/// The base is torqued too; the controlled coordinates are the base attitude's rotation vector
/// (3, relative to the world frame) and then the joints.
pub const SPACEARM_BASE_ATTITUDE_CONTROLLED: u32 = 1;

/// A revolute joint (rad, N·m).
pub const SPACEARM_JOINT_REVOLUTE: u32 = 0;
/// A prismatic joint (m, N).
pub const SPACEARM_JOINT_PRISMATIC: u32 = 1;

/// The most joints (moving bodies after the base) of a spatial tree.
pub const SPACEARM_MAX_JOINTS: usize = 16;
const _: () = assert!(SPACEARM_MAX_JOINTS == MAX_JOINTS);

/// A planar chain's physical parameters, base first (docs/SPEC.md §1; `ChainParams`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmPlanarChain {
    /// Bodies, the base included: the coordinates (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// Masses (kg), positive.
    pub masses: [f64; SPACEARM_MAX_COORDINATES],
    /// Inertias about each body's centre of mass (kg·m²), positive.
    pub inertias: [f64; SPACEARM_MAX_COORDINATES],
    /// `lengths[0]`: base centre of mass to joint 1; `lengths[i]`: link i (m), positive.
    pub lengths: [f64; SPACEARM_MAX_COORDINATES],
    /// `com_offsets[0] = 0`; `com_offsets[i]`: joint i to link i's centre of mass (m), in
    /// `[0, lengths[i]]`.
    pub com_offsets: [f64; SPACEARM_MAX_COORDINATES],
}

/// A body's spatial inertia about its frame origin, in its frame.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmSpatialInertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// First moment `m c` (kg·m), `c` the centre of mass.
    pub first_moment: [f64; 3],
    /// Rotational inertia about the origin (kg·m²), row-major, symmetric.
    pub rotational: [f64; 9],
}

/// One moving body of a spatial tree and the joint it hangs from (URDF's conventions).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmBody {
    /// The parent body's index: 0 is the base, body `k` of `bodies` is `k + 1`; a parent comes
    /// before its children.
    pub parent: usize,
    /// The joint frame's rotation at `q = 0` in the parent's frame, row-major (a rotation).
    pub rotation: [f64; 9],
    /// The joint frame's origin at `q = 0` in the parent's frame (m).
    pub translation: [f64; 3],
    /// `SPACEARM_JOINT_REVOLUTE` or `SPACEARM_JOINT_PRISMATIC`.
    pub kind: u32,
    /// The joint axis in the body's (joint) frame, non-zero (normalised).
    pub axis: [f64; 3],
    /// The joint's coordinate index in `q` (each of `0..joints` once).
    pub coordinate: usize,
    /// The body's spatial inertia, everything rigidly fixed to it included.
    pub inertia: SpacearmSpatialInertia,
}

/// A spatial free-floating tree: the base, then `joints` bodies.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmSpatialTree {
    /// `SPACEARM_BASE_FREE_FLOATING` or `SPACEARM_BASE_ATTITUDE_CONTROLLED`.
    pub base_mode: u32,
    /// The base's spatial inertia (links fixed to it included).
    pub base: SpacearmSpatialInertia,
    /// The moving bodies used (1 to `SPACEARM_MAX_JOINTS`).
    pub joints: usize,
    /// The moving bodies, parents first.
    pub bodies: [SpacearmBody; SPACEARM_MAX_JOINTS],
}

/// A controller's nominal model: `D0 = kappa D`, `H0 = kappa H` of the model `kind` chooses.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmModel {
    /// `SPACEARM_MODEL_PLANAR` (reads `planar`) or `SPACEARM_MODEL_SPATIAL` (reads `spatial`).
    pub kind: u32,
    /// The scale `kappa`, positive (1 is the model itself; the paper's Cases 3–4: 0.8).
    pub kappa: f64,
    /// The planar chain.
    pub planar: SpacearmPlanarChain,
    /// The spatial tree.
    pub spatial: SpacearmSpatialTree,
}

impl SpacearmPlanarChain {
    /// The C form of `params` (for Rust callers that hand a model to C code).
    pub fn from_params<const N: usize>(params: &ChainParams<N>) -> Self {
        let a = |v: &[f64; N]| core::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0));
        Self {
            n: N,
            masses: a(params.masses()),
            inertias: a(params.inertias()),
            lengths: a(params.lengths()),
            com_offsets: a(params.com_offsets()),
        }
    }
}

impl SpacearmSpatialInertia {
    /// The C form of `inertia`.
    pub fn from_inertia(inertia: &SpatialInertia) -> Self {
        Self {
            mass: inertia.mass,
            first_moment: inertia.first_moment.into(),
            rotational: row_major(&inertia.rotational),
        }
    }
}

/// A 3 × 3 matrix's entries row by row.
fn row_major(m: &Mat3) -> [f64; 9] {
    core::array::from_fn(|k| m[(k / 3, k % 3)])
}

impl SpacearmSpatialTree {
    /// The C form of `model`'s bodies (its frames are not part of a nominal model) with the base
    /// mode `base_mode` (for Rust callers that hand a model to C code).
    pub fn from_model(model: &SpatialModel, base_mode: u32) -> Self {
        let zero = SpacearmSpatialInertia {
            mass: 0.0,
            first_moment: [0.0; 3],
            rotational: [0.0; 9],
        };
        let mut bodies = [SpacearmBody {
            parent: 0,
            rotation: [0.0; 9],
            translation: [0.0; 3],
            kind: SPACEARM_JOINT_REVOLUTE,
            axis: [0.0; 3],
            coordinate: 0,
            inertia: zero,
        }; SPACEARM_MAX_JOINTS];
        let all = model.bodies();
        for (slot, b) in bodies.iter_mut().zip(&all[1..]) {
            *slot = SpacearmBody {
                parent: b.parent,
                rotation: row_major(&b.placement.rotation),
                translation: b.placement.translation.into(),
                kind: match b.joint.kind {
                    JointKind::Revolute => SPACEARM_JOINT_REVOLUTE,
                    JointKind::Prismatic => SPACEARM_JOINT_PRISMATIC,
                },
                axis: b.joint.axis.into(),
                coordinate: b.coordinate,
                inertia: SpacearmSpatialInertia::from_inertia(&b.inertia),
            };
        }
        Self {
            base_mode,
            base: SpacearmSpatialInertia::from_inertia(&all[0].inertia),
            joints: model.joint_count(),
            bodies,
        }
    }
}

/// Room for one controller handle made from parameter structs: declare one (a static, say) per
/// controller and pass it to a `spacearm_controller_init_*` function.
#[repr(C)]
pub struct SpacearmStorage {
    /// Opaque.
    pub words: [u64; SPACEARM_STORAGE_WORDS],
}

/// The size of [`SpacearmStorage`] in 8-byte words.
pub const SPACEARM_STORAGE_WORDS: usize = 14336;
const _: () = assert!(
    size_of::<SpacearmController>() <= size_of::<SpacearmStorage>()
        && align_of::<SpacearmController>() <= align_of::<SpacearmStorage>()
);

/// The chart's reference attitude of the attitude-controlled mode: the world frame.
const IDENTITY: Quat = [1.0, 0.0, 0.0, 0.0];

/// A spatial model with its workspace: the free-floating or attitude-controlled reduced model,
/// scaled by `kappa`, evaluated on a workspace of its own.
pub(crate) struct SpatialNominal {
    model: SpatialModel,
    attitude: bool,
    kappa: f64,
    workspace: ReducedData,
}

impl<const N: usize> Nominal<N> for SpatialNominal {
    fn with<R>(&mut self, f: impl FnOnce(&mut dyn Dynamics<N>) -> R) -> Result<R, String> {
        let (model, workspace, kappa) = (&self.model, &mut self.workspace, self.kappa);
        let wrong = |e| format!("the nominal model does not have {N} coordinates: {e}");
        Ok(if self.attitude {
            let model = AttitudeControlled::<N, _>::with_workspace(model, IDENTITY, workspace)
                .map_err(wrong)?;
            f(&mut ScaledModel { model, kappa })
        } else {
            let model = FreeFloating::<N, _>::with_workspace(model, workspace).map_err(wrong)?;
            f(&mut ScaledModel { model, kappa })
        })
    }
}

/// A checked [`SpacearmModel`], size-free.
#[allow(clippy::large_enum_variant)] // built once per creation, on the stack: no allocation
enum CheckedModel<'a> {
    Planar(&'a SpacearmPlanarChain),
    Spatial { model: SpatialModel, attitude: bool },
}

impl<'a> CheckedModel<'a> {
    /// Checks `m` by the model crate's rules (errors name the field under `model.`).
    fn new(m: &'a SpacearmModel) -> Result<Self, String> {
        if !(m.kappa.is_finite() && m.kappa > 0.0) {
            return Err(format!(
                "`model.kappa` = {}: expected a positive number",
                m.kappa
            ));
        }
        match m.kind {
            SPACEARM_MODEL_PLANAR => {
                let p = &m.planar;
                if !(2..=SPACEARM_MAX_COORDINATES).contains(&p.n) {
                    return Err(format!(
                        "`model.planar.n` = {}: expected 2 to {SPACEARM_MAX_COORDINATES} bodies",
                        p.n
                    ));
                }
                let n = p.n;
                check_chain_values(
                    &p.masses[..n],
                    &p.inertias[..n],
                    &p.lengths[..n],
                    &p.com_offsets[..n],
                )
                .map_err(|e| format!("model.planar.{e}"))?;
                Ok(CheckedModel::Planar(p))
            }
            SPACEARM_MODEL_SPATIAL => spatial(&m.spatial),
            other => Err(format!(
                "`model.kind` = {other}: expected {SPACEARM_MODEL_PLANAR} (planar) or \
                 {SPACEARM_MODEL_SPATIAL} (spatial)"
            )),
        }
    }

    /// The number of controlled coordinates.
    fn n(&self) -> usize {
        match self {
            CheckedModel::Planar(p) => p.n,
            CheckedModel::Spatial { model, attitude } => {
                model.joint_count() + if *attitude { 3 } else { 0 }
            }
        }
    }
}

/// A spatial inertia from C, checked by [`rigid_inertia`]'s rules (kept as given).
fn inertia(i: &SpacearmSpatialInertia) -> Result<SpatialInertia, String> {
    let given = SpatialInertia {
        mass: i.mass,
        first_moment: Vec3::from(i.first_moment),
        rotational: Mat3::from_row_slice(&i.rotational),
    };
    rigid_inertia(given.mass, given.com(), given.inertia_about_com())
        .map(|_| given)
        .map_err(|e| e.to_string())
}

/// The spatial tree, built by the model crate's constructors.
fn spatial(s: &SpacearmSpatialTree) -> Result<CheckedModel<'_>, String> {
    let attitude = match s.base_mode {
        SPACEARM_BASE_FREE_FLOATING => false,
        SPACEARM_BASE_ATTITUDE_CONTROLLED => true,
        other => {
            return Err(format!(
                "`model.spatial.base_mode` = {other}: expected {SPACEARM_BASE_FREE_FLOATING} \
                 (free-floating) or {SPACEARM_BASE_ATTITUDE_CONTROLLED} (attitude-controlled)"
            ));
        }
    };
    if !(1..=SPACEARM_MAX_JOINTS).contains(&s.joints) {
        return Err(format!(
            "`model.spatial.joints` = {}: expected 1 to {SPACEARM_MAX_JOINTS}",
            s.joints
        ));
    }
    let base = inertia(&s.base).map_err(|e| format!("`model.spatial.base`: {e}"))?;
    let mut model = SpatialModel::new(base);
    for (k, b) in s.bodies[..s.joints].iter().enumerate() {
        let at = |field: &str, e: &dyn core::fmt::Display| {
            format!("`model.spatial.bodies[{k}].{field}`: {e}")
        };
        let kind = match b.kind {
            SPACEARM_JOINT_REVOLUTE => JointKind::Revolute,
            SPACEARM_JOINT_PRISMATIC => JointKind::Prismatic,
            other => {
                let expected = format_args!(
                    "{other}: expected {SPACEARM_JOINT_REVOLUTE} (revolute) or \
                     {SPACEARM_JOINT_PRISMATIC} (prismatic)"
                );
                return Err(at("kind", &expected));
            }
        };
        let rotation = Mat3::from_row_slice(&b.rotation);
        let off = (rotation.transpose() * rotation - Mat3::identity()).amax();
        if !(off <= 1e-9 && rotation.determinant() > 0.0) {
            let found = format_args!(
                "|RᵀR - 1| = {off:e}, det R = {:e}: expected a rotation (orthonormal, det 1)",
                rotation.determinant()
            );
            return Err(at("rotation", &found));
        }
        let placement = Pose::new(rotation, Vec3::from(b.translation));
        let inertia = inertia(&b.inertia).map_err(|e| at("inertia", &e))?;
        let field = |e: &spacearm_model::spatial::SpatialError| {
            use spacearm_model::spatial::SpatialError as E;
            match e {
                E::UnknownParent { .. } => "parent",
                E::BadCoordinate { .. } => "coordinate",
                E::ZeroAxis { .. } => "axis",
                _ => "translation",
            }
        };
        model
            .add_body(
                b.parent,
                placement,
                kind,
                Vec3::from(b.axis),
                b.coordinate,
                inertia,
            )
            .map_err(|e| at(field(&e), &e))?;
    }
    let model = model
        .finish()
        .map_err(|e| format!("`model.spatial.bodies`: {e}"))?;
    let checked = CheckedModel::Spatial { model, attitude };
    let n = checked.n();
    if !(2..=SPACEARM_MAX_COORDINATES).contains(&n) {
        return Err(format!(
            "`model.spatial.joints` = {}: the model has {n} controlled coordinates, expected 2 \
             to {SPACEARM_MAX_COORDINATES}",
            s.joints
        ));
    }
    Ok(checked)
}

/// A controller of `N` coordinates with no reference.
fn inline<const N: usize, M: Nominal<N>>(
    config: &ValidConfig, nominal: M, period: f64, kind: &str,
) -> Result<Inline<N, M>, String> {
    Ok(Inline {
        controller: AnyController::<N>::build(config)
            .map_err(|e| e.with_prefix(&format!("{kind}.")).to_string())?,
        nominal,
        reference: None,
        period,
        tau: Vector::zeros(),
    })
}

/// Declares the sizes a handle from structs holds: per size, a planar variant (its model type)
/// and a spatial one.
macro_rules! typed_sizes {
    ($(($n:literal, $planar:ident: $model:ty, $spatial:ident)),+ $(,)?) => {
        /// A controller made from parameter structs, one variant per size and model kind.
        #[allow(clippy::large_enum_variant)] // fixed size by design: it lives in the caller's storage
        pub(crate) enum Typed {
            $(
                $planar(Inline<$n, ScaledModel<$model>>),
                $spatial(Inline<$n, SpatialNominal>),
            )+
        }

        impl Typed {
            pub(crate) fn held(&self) -> &dyn Held {
                match self {
                    $(Typed::$planar(c) => c, Typed::$spatial(c) => c,)+
                }
            }

            pub(crate) fn held_mut(&mut self) -> &mut dyn Held {
                match self {
                    $(Typed::$planar(c) => c, Typed::$spatial(c) => c,)+
                }
            }

            fn build(
                model: CheckedModel<'_>, kappa: f64, config: &ValidConfig, period: f64,
                kind: &str,
            ) -> Result<Self, String> {
                let n = model.n();
                match model {
                    $(
                        CheckedModel::Planar(p) if n == $n => {
                            let a = |v: &[f64; SPACEARM_MAX_COORDINATES]| {
                                core::array::from_fn::<f64, $n, _>(|i| v[i])
                            };
                            let params = ChainParams::<$n>::new(
                                a(&p.masses), a(&p.inertias), a(&p.lengths), a(&p.com_offsets),
                            )
                            .map_err(|e| format!("model.planar.{e}"))?;
                            let nominal = ScaledModel { model: <$model>::new(params), kappa };
                            Ok(Typed::$planar(inline(config, nominal, period, kind)?))
                        }
                        CheckedModel::Spatial { model, attitude } if n == $n => {
                            let nominal = SpatialNominal {
                                model,
                                attitude,
                                kappa,
                                workspace: ReducedData::new(),
                            };
                            Ok(Typed::$spatial(inline(config, nominal, period, kind)?))
                        }
                    )+
                    _ => Err(format!("a model of {n} coordinates is not supported")),
                }
            }
        }
    };
}

typed_sizes!(
    (2, Planar2: PlanarChain<2>, Spatial2),
    (3, Planar3: TwoLinkClosedForm, Spatial3),
    (4, Planar4: PlanarChain<4>, Spatial4),
    (5, Planar5: PlanarChain<5>, Spatial5),
    (6, Planar6: PlanarChain<6>, Spatial6),
    (7, Planar7: PlanarChain<7>, Spatial7),
    (8, Planar8: PlanarChain<8>, Spatial8),
    (9, Planar9: PlanarChain<9>, Spatial9),
    (10, Planar10: PlanarChain<10>, Spatial10),
    (11, Planar11: PlanarChain<11>, Spatial11),
    (12, Planar12: PlanarChain<12>, Spatial12),
    (13, Planar13: PlanarChain<13>, Spatial13),
    (14, Planar14: PlanarChain<14>, Spatial14),
    (15, Planar15: PlanarChain<15>, Spatial15),
    (16, Planar16: PlanarChain<16>, Spatial16),
);

/// Checks `params` and `model` and builds the controller into `storage`; null on failure.
///
/// # Safety
/// `storage` is null or valid for writing a [`SpacearmStorage`] and holds no live handle;
/// `params` and `model` are null or valid.
unsafe fn init<P: KindParams>(
    storage: *mut SpacearmStorage, params: *const P, model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    let mut out = std::ptr::null_mut();
    guarded(|| {
        let input = |e: String| -> Failure { (SPACEARM_ERROR_INPUT, e) };
        if storage.is_null() {
            return Err(input("storage is null".into()));
        }
        // SAFETY: the caller's contract.
        let (params, model) = unsafe { (params.as_ref(), model.as_ref()) };
        let params = params.ok_or_else(|| input("params is null".into()))?;
        let model = model.ok_or_else(|| input("model is null".into()))?;
        let checked = CheckedModel::new(model).map_err(input)?;
        let n = checked.n();
        if params.n() != n {
            return Err(input(format!(
                "`{}.n` = {}: expected the model's {n} coordinates",
                P::KIND,
                params.n()
            )));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(input(format!(
                "`period` = {period}: expected a positive number (s)"
            )));
        }
        let config = params.config().map_err(input)?;
        let valid = config
            .checked()
            .map_err(|e| input(e.with_prefix(&format!("{}.", P::KIND)).to_string()))?;
        let typed = Typed::build(checked, model.kappa, &valid, period, P::KIND).map_err(input)?;
        let handle = storage.cast::<SpacearmController>();
        // SAFETY: the caller's contract; the storage is large and aligned enough (asserted).
        unsafe {
            handle.write(SpacearmController {
                held: Holder::Inline(typed),
            })
        };
        out = handle;
        Ok(())
    });
    out
}

/// Creates the model-based NFTSMC from `params` with the nominal model `model` and the control period `period`
/// (s) in `storage`, and returns the handle (a pointer into `storage`), or null on failure
/// ([`crate::spacearm_last_error`] names the field, its value and what was expected). Nothing is
/// allocated on success. The handle has no reference: [`crate::spacearm_controller_reference`]
/// refuses it, the caller gives `q_d`, `qdot_d`, `qddot_d` to every update. Every other function
/// takes it as any handle; [`crate::spacearm_controller_free`] ends it (and releases nothing).
///
/// # Safety
/// `storage` is null or a [`SpacearmStorage`] the caller owns, holding no live handle, not moved
/// while the handle lives; `params` and `model` are null or valid (read only during the call).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_nftsmc(
    storage: *mut SpacearmStorage, params: *const SpacearmNftsmcParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the NFTSMC-WNN (the paper's proposed controller) in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_nftsmc_wnn(
    storage: *mut SpacearmStorage, params: *const SpacearmNftsmcWnnParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the NFTSMC-RBF in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_nftsmc_rbf(
    storage: *mut SpacearmStorage, params: *const SpacearmNftsmcRbfParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the NFTSMC-DO in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_nftsmc_do(
    storage: *mut SpacearmStorage, params: *const SpacearmNftsmcDoParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the HOSMC (super-twisting) in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_hosmc(
    storage: *mut SpacearmStorage, params: *const SpacearmHosmcParams, model: *const SpacearmModel,
    period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the classic TSMC in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_tsmc(
    storage: *mut SpacearmStorage, params: *const SpacearmTsmcParams, model: *const SpacearmModel,
    period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the fast TSMC in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_fast_tsmc(
    storage: *mut SpacearmStorage, params: *const SpacearmFastTsmcParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the nonsingular TSMC in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_nonsingular_tsmc(
    storage: *mut SpacearmStorage, params: *const SpacearmNonsingularTsmcParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}

/// Creates the computed-torque PD baseline in `storage`, as [`spacearm_controller_init_nftsmc`].
///
/// # Safety
/// As [`spacearm_controller_init_nftsmc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn spacearm_controller_init_computed_torque_pd(
    storage: *mut SpacearmStorage, params: *const SpacearmComputedTorquePdParams,
    model: *const SpacearmModel, period: f64,
) -> *mut SpacearmController {
    // SAFETY: the caller's contract.
    unsafe { init(storage, params, model, period) }
}
