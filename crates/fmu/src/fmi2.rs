//! The FMI 2.0 co-simulation functions (`fmi2Functions.h`), exported from the shared library.
//!
//! Every function checks its pointers, runs inside [`std::panic::catch_unwind`] (a panic becomes
//! `fmi2Error` with a logged message and the instance's error state, never an unwind into the
//! importer), and logs every refusal through the importer's logger callback. The types follow
//! `fmi2TypesPlatform.h` ("default" platform): `fmi2Real` is `double`, `fmi2Integer` and
//! `fmi2Boolean` are `int`, `fmi2ValueReference` is `unsigned int`.
#![allow(non_snake_case)]

use crate::instance::{Failure, Instance, Snapshot, Status, error, uri_to_path};
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

type Fmi2String = *const c_char;
type Env = *mut c_void;

/// `fmi2CallbackLogger`: `printf`-style, so the message is passed with every `%` doubled.
pub type Logger = Option<unsafe extern "C" fn(Env, Fmi2String, c_int, Fmi2String, Fmi2String, ...)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    /// The logger.
    pub logger: Logger,
    /// `allocateMemory` (unused: the library allocates with Rust's allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (unused: `fmi2DoStep` always completes synchronously).
    pub step_finished: Option<unsafe extern "C" fn(Env, c_int)>,
    /// Handed back to the logger.
    pub component_environment: Env,
}

/// What an `fmi2Component` points to.
pub struct Component {
    instance: Instance,
    name: CString,
    logger: Logger,
    env: Env,
    debug: bool,
}

/// Sends `message` to `logger` (category `logStatusError` for errors).
fn log(logger: Logger, env: Env, name: &CStr, status: Status, message: &str) {
    let Some(logger) = logger else { return };
    let category: &CStr = match status {
        Status::Ok => c"logAll",
        Status::Warning => c"logStatusWarning",
        Status::Discard => c"logStatusDiscard",
        Status::Error => c"logStatusError",
        Status::Fatal => c"logStatusFatal",
        Status::Pending => c"logStatusPending",
    };
    let text = CString::new(message.replace('%', "%%").replace('\0', " "))
        .unwrap_or_else(|_| c"(unprintable message)".into());
    // SAFETY: the importer's logger, called with valid NUL-terminated strings that outlive it.
    unsafe {
        logger(
            env,
            name.as_ptr(),
            status as c_int,
            category.as_ptr(),
            text.as_ptr(),
        )
    };
}

/// The message of a caught panic.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Runs `f` on the component `c` points to: a null pointer is `fmi2Error`; a failure is logged
/// and its status returned; a panic is caught, logged, and is `fmi2Error` (the instance goes to
/// its error state).
///
/// # Safety
/// `c` is null or a pointer `fmi2Instantiate` returned and `fmi2FreeInstance` has not freed.
pub(crate) unsafe fn guarded(
    c: *mut c_void, call: &str, f: impl FnOnce(&mut Component) -> Result<(), Failure>,
) -> c_int {
    if c.is_null() {
        return Status::Error as c_int;
    }
    // SAFETY: the caller's contract.
    let component = unsafe { &mut *c.cast::<Component>() };
    match catch_unwind(AssertUnwindSafe(|| f(component))) {
        Ok(Ok(())) => Status::Ok as c_int,
        Ok(Err(failure)) => {
            log(
                component.logger,
                component.env,
                &component.name,
                failure.status,
                &format!("{call}: {}", failure.message),
            );
            failure.status as c_int
        }
        Err(payload) => {
            let message = format!("{call}: internal error: {}", panic_message(&*payload));
            component.instance.reset();
            component.instance.poison();
            log(
                component.logger,
                component.env,
                &component.name,
                Status::Error,
                &message,
            );
            Status::Error as c_int
        }
    }
}

/// A slice from a C array, empty when `n` is 0 (whatever the pointer).
///
/// # Safety
/// `p` points to `n` valid values when `n > 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(error("a null array with a non-zero length"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array.
///
/// # Safety
/// `p` points to `n` writable values when `n > 0`.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(error("a null array with a non-zero length"));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string, or `None` for a null pointer.
///
/// # Safety
/// `p` is null or a NUL-terminated string.
unsafe fn text<'a>(p: Fmi2String) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> Fmi2String {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> Fmi2String {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: reads `resources/fmu.toml` and `resources/scenario.toml` from
/// `fmuResourceLocation` and checks `fmuGUID`. Returns null (with a logged message) on any
/// refusal: another FMU type than co-simulation, a wrong GUID, unreadable resources.
///
/// # Safety
/// The strings are null or NUL-terminated; `functions` is null or a valid callback struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: Fmi2String, fmuType: c_int, fmuGUID: Fmi2String, fmuResourceLocation: Fmi2String,
    functions: *const CallbackFunctions, _visible: c_int, loggingOn: c_int,
) -> *mut c_void {
    let result = catch_unwind(|| {
        // SAFETY: the caller's contract.
        let (logger, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.component_environment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: the caller's contract.
        let name = unsafe { text(instanceName) }.unwrap_or("spacearm");
        let name = CString::new(name).unwrap_or_else(|_| c"spacearm".into());
        let refuse = |message: String| {
            log(
                logger,
                env,
                &name,
                Status::Error,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        if fmuType != 1 {
            return refuse(format!(
                "fmuType = {fmuType}: this FMU supports co-simulation (fmi2CoSimulation = 1) only"
            ));
        }
        // SAFETY: the caller's contract.
        let (Some(guid), Some(location)) = (unsafe { text(fmuGUID) }, unsafe {
            text(fmuResourceLocation)
        }) else {
            return refuse("fmuGUID and fmuResourceLocation must be given (UTF-8)".into());
        };
        let dir = match uri_to_path(location) {
            Ok(dir) => dir,
            Err(message) => return refuse(message),
        };
        match Instance::new(&dir, guid) {
            Ok(instance) => Box::into_raw(Box::new(Component {
                instance,
                name,
                logger,
                env,
                debug: loggingOn != 0,
            }))
            .cast(),
            Err(failure) => refuse(failure.message),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or a live instance; it is not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: the caller's contract: a pointer from `fmi2Instantiate`, freed once.
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c.cast::<Component>()) }));
    }
}

/// `fmi2SetDebugLogging`: turns the debug messages (every call's outcome) on or off.
///
/// # Safety
/// `c` is null or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void, loggingOn: c_int, _nCategories: usize, _categories: *const Fmi2String,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SetDebugLogging", |comp| {
            comp.debug = loggingOn != 0;
            Ok(())
        })
    }
}

/// `fmi2SetupExperiment`: the start time must be 0; tolerance and stop time are ignored.
///
/// # Safety
/// `c` is null or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void, _toleranceDefined: c_int, _tolerance: f64, startTime: f64,
    _stopTimeDefined: c_int, _stopTime: f64,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SetupExperiment", |comp| {
            comp.instance.setup_experiment(startTime)
        })
    }
}

/// Exports the functions that take only the instance.
macro_rules! simple {
    ($($(#[$doc:meta])* $name:ident => $method:ident;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is null or a live instance.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: *mut c_void) -> c_int {
            // SAFETY: the caller's contract.
            unsafe { guarded(c, stringify!($name), |comp| comp.instance.$method()) }
        }
    )*};
}

simple! {
    /// `fmi2EnterInitializationMode`.
    fmi2EnterInitializationMode => enter_initialization;
    /// `fmi2ExitInitializationMode`: builds the unit with the parameters as set.
    fmi2ExitInitializationMode => exit_initialization;
    /// `fmi2Terminate`.
    fmi2Terminate => terminate;
    /// `fmi2Reset`: back to the instantiated state with the start values.
    fmi2Reset => reset_ok;
    /// `fmi2CancelStep`: steps are synchronous, so there is nothing to cancel (`fmi2Error`).
    fmi2CancelStep => unsupported_cancel;
}

impl Instance {
    fn reset_ok(&mut self) -> Result<(), Failure> {
        self.reset();
        Ok(())
    }
    fn unsupported_cancel(&mut self) -> Result<(), Failure> {
        Err(error(
            "fmi2DoStep never returns fmi2Pending, so there is no step to cancel",
        ))
    }
}

/// `fmi2GetReal`: inputs and parameters as set, outputs at the current communication point.
///
/// # Safety
/// `c` is null or a live instance; `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void, vr: *const c_uint, nvr: usize, value: *mut f64,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2GetReal", |comp| {
            let (vr, out) = (slice(vr, nvr)?, slice_mut(value, nvr)?);
            comp.instance.get_real(vr, out)
        })
    }
}

/// `fmi2SetReal`: inputs (any time before `fmi2Terminate`) and parameters (before
/// `fmi2ExitInitializationMode`); a value that is not finite is refused.
///
/// # Safety
/// `c` is null or a live instance; `vr` and `value` hold `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void, vr: *const c_uint, nvr: usize, value: *const f64,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SetReal", |comp| {
            let (vr, values) = (slice(vr, nvr)?, slice(value, nvr)?);
            comp.instance.set_real(vr, values)
        })
    }
}

/// Exports the accessors of a type the FMU has no variables of: empty requests succeed, any
/// other is `fmi2Error`.
macro_rules! no_variables {
    ($($(#[$doc:meta])* $name:ident($ptr:ty);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is null or a live instance.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: *mut c_void, _vr: *const c_uint, nvr: usize, _value: $ptr,
        ) -> c_int {
            // SAFETY: the caller's contract.
            unsafe {
                guarded(c, stringify!($name), |_| {
                    if nvr == 0 {
                        Ok(())
                    } else {
                        Err(error("this FMU has only Real variables"))
                    }
                })
            }
        }
    )*};
}

no_variables! {
    /// `fmi2GetInteger`.
    fmi2GetInteger(*mut c_int);
    /// `fmi2GetBoolean`.
    fmi2GetBoolean(*mut c_int);
    /// `fmi2GetString`.
    fmi2GetString(*mut Fmi2String);
    /// `fmi2SetInteger`.
    fmi2SetInteger(*const c_int);
    /// `fmi2SetBoolean`.
    fmi2SetBoolean(*const c_int);
    /// `fmi2SetString`.
    fmi2SetString(*const Fmi2String);
}

/// `fmi2DoStep`: a controller steps one control period, a plant a whole multiple of it; the
/// communication point must be the FMU's own time.
///
/// # Safety
/// `c` is null or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void, currentCommunicationPoint: f64, communicationStepSize: f64,
    _noSetFMUStatePriorToCurrentPoint: c_int,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2DoStep", |comp| {
            comp.instance
                .do_step(currentCommunicationPoint, communicationStepSize)?;
            if comp.debug {
                let message = format!(
                    "fmi2DoStep({currentCommunicationPoint:?}, {communicationStepSize:?}) done"
                );
                log(comp.logger, comp.env, &comp.name, Status::Ok, &message);
            }
            Ok(())
        })
    }
}

/// `fmi2GetFMUstate`: a copy of the instance's state (`*state` is allocated, or overwritten
/// if it already holds one).
///
/// # Safety
/// `c` is null or a live instance; `state` is null or writable, holding null or a state from
/// this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2GetFMUstate", |comp| {
            let slot = state.as_mut().ok_or_else(|| error("FMUstate is null"))?;
            let snapshot = comp.instance.snapshot()?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snapshot)).cast();
            } else {
                *slot.cast::<Snapshot>() = snapshot;
            }
            Ok(())
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` is null or a live instance; `state` is null or a state from this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SetFMUstate", |comp| {
            let snapshot = state
                .cast::<Snapshot>()
                .as_ref()
                .ok_or_else(|| error("FMUstate is null"))?;
            comp.instance.restore(snapshot)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to null.
///
/// # Safety
/// `c` is null or a live instance; `state` is null or holds null or a state from this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2FreeFMUstate", |_| {
            if let Some(slot) = state.as_mut() {
                if !slot.is_null() {
                    drop(Box::from_raw(slot.cast::<Snapshot>()));
                    *slot = std::ptr::null_mut();
                }
            }
            Ok(())
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` is null or a live instance; `state` is a state from this library; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void, state: *mut c_void, size: *mut usize,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SerializedFMUstateSize", |_| {
            let snapshot = state
                .cast::<Snapshot>()
                .as_ref()
                .ok_or_else(|| error("FMUstate is null"))?;
            let size = size.as_mut().ok_or_else(|| error("size is null"))?;
            *size = Instance::serialize(snapshot).len();
            Ok(())
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be [`fmi2SerializedFMUstateSize`]'s.
///
/// # Safety
/// `c` is null or a live instance; `state` is a state from this library; `bytes` holds `size`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void, state: *mut c_void, bytes: *mut c_char, size: usize,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2SerializeFMUstate", |_| {
            let snapshot = state
                .cast::<Snapshot>()
                .as_ref()
                .ok_or_else(|| error("FMUstate is null"))?;
            let data = Instance::serialize(snapshot);
            if data.len() != size {
                return Err(error(format!(
                    "size = {size}, but the state serialises to {} bytes",
                    data.len()
                )));
            }
            slice_mut(bytes.cast::<u8>(), size)?.copy_from_slice(&data);
            Ok(())
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a state from bytes [`fmi2SerializeFMUstate`] wrote, rebuilt by
/// replaying its steps.
///
/// # Safety
/// `c` is null or a live instance; `bytes` holds `size`; `state` as in [`fmi2GetFMUstate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void, bytes: *const c_char, size: usize, state: *mut *mut c_void,
) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2DeSerializeFMUstate", |comp| {
            let slot = state.as_mut().ok_or_else(|| error("FMUstate is null"))?;
            let snapshot = comp
                .instance
                .deserialize(slice(bytes.cast::<u8>(), size)?)?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snapshot)).cast();
            } else {
                *slot.cast::<Snapshot>() = snapshot;
            }
            Ok(())
        })
    }
}

/// Exports a function the FMU does not provide: `fmi2Error` with a logged message.
macro_rules! unsupported {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*) $why:literal;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is null or a live instance.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: *mut c_void, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            // SAFETY: the caller's contract.
            unsafe { guarded(c, stringify!($name), |_| Err(error($why))) }
        }
    )*};
}

unsupported! {
    /// `fmi2GetDirectionalDerivative` (`providesDirectionalDerivative` is false).
    fmi2GetDirectionalDerivative(a: *const c_uint, b: usize, d: *const c_uint, e: usize, f: *const f64, g: *mut f64)
        "directional derivatives are not provided";
    /// `fmi2SetRealInputDerivatives` (`canInterpolateInputs` is false).
    fmi2SetRealInputDerivatives(a: *const c_uint, b: usize, d: *const c_int, e: *const f64)
        "inputs are held over a step; input derivatives are not used";
    /// `fmi2GetRealOutputDerivatives` (`maxOutputDerivativeOrder` is 0).
    fmi2GetRealOutputDerivatives(a: *const c_uint, b: usize, d: *const c_int, e: *mut f64)
        "output derivatives are not provided";
    /// `fmi2GetStatus` (no asynchronous steps).
    fmi2GetStatus(a: c_int, b: *mut c_int) "fmi2DoStep is synchronous: there is no status to ask for";
    /// `fmi2GetIntegerStatus`.
    fmi2GetIntegerStatus(a: c_int, b: *mut c_int) "there is no integer status";
    /// `fmi2GetBooleanStatus`.
    fmi2GetBooleanStatus(a: c_int, b: *mut c_int) "fmi2DoStep never terminates a simulation early";
    /// `fmi2GetStringStatus`.
    fmi2GetStringStatus(a: c_int, b: *mut Fmi2String) "fmi2DoStep is synchronous: there is no pending status";
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (2) is the FMU's communication point.
///
/// # Safety
/// `c` is null or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        guarded(c, "fmi2GetRealStatus", |comp| {
            let value = value.as_mut().ok_or_else(|| error("value is null"))?;
            match (kind, comp.instance.time()) {
                (2, Some(t)) => {
                    *value = t;
                    Ok(())
                }
                _ => Err(Failure {
                    status: Status::Discard,
                    message: format!("status kind {kind} is not available"),
                }),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_a_call_is_an_error_return_and_never_unwinds() {
        // The closure stands for any code an export runs: `guarded` is what every export
        // goes through.
        let dir = tempfile::tempdir().unwrap();
        let instance = crate::testing::instance(dir.path());
        let mut component = Component {
            instance,
            name: c"t".into(),
            logger: None,
            env: std::ptr::null_mut(),
            debug: false,
        };
        let c = (&raw mut component).cast::<c_void>();
        // SAFETY: `c` points to a live component.
        let status = unsafe { guarded(c, "test", |_| panic!("boom")) };
        assert_eq!(status, Status::Error as c_int);
        assert_eq!(component.instance.mode(), crate::instance::Mode::Error);
        // SAFETY: as above.
        let status = unsafe { guarded(std::ptr::null_mut(), "test", |_| Ok(())) };
        assert_eq!(status, Status::Error as c_int);
    }
}
