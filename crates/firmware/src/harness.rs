//! The replay harness every firmware image shares: semihosting files in and out, the replay
//! loop, the instruction counts and the stack's high-water mark.
//!
//! An image is started as `qemu-system-arm ... -semihosting-config
//! enable=on,target=native,arg=IMAGE,arg=TRACE,arg=TORQUES -kernel IMAGE`: it reads the trace
//! file TRACE (`spacearm_flight_trace::format`), feeds each sample to its controller, writes
//! the torques to TORQUES, prints one `figures ...` line and exits with status 0 (any failure:
//! a message and status 1). Everything the harness keeps, the controller and its model included, lives in
//! statics, so the stack holds only the call frames.
//!
//! **Instruction counts.** SysTick counts the processor clock. Under `-icount shift=0` QEMU
//! advances virtual time by exactly 1 ns per executed instruction, and the mps2-an500's
//! processor clock is 25 MHz, so one tick is 40 instructions. Each update is timed by reading
//! the counter before and after it; a calibration loop of a known instruction count checks the
//! scale on every run, and the ticks of an empty measurement are subtracted.
//!
//! **Stack.** cortex-m-rt's `paint-stack` fills the whole stack region with `0xCCCC_CCCC`
//! before `main`. Before the replay loop the harness scans up from the region's bottom for the
//! first word that is no longer paint (start-up's high-water mark: building the controller and
//! the model), paints the free stack again, and scans once more after the loop: the loop's own
//! depth below its stack pointer (`update_stack_bytes`) and the whole program's
//! (`stack_bytes`, the deeper of the two).

use core::fmt::Write as _;
use core::sync::atomic::{Ordering, compiler_fence};

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_semihosting::{debug, hio, nr};
use spacearm_control::{BuildController, ControlError, ControlInput, Controller};
use spacearm_flight_trace::format::{
    FileKind, HEADER_BYTES, Header, decode_sample, encode_torque, sample_bytes, torque_bytes,
};
use spacearm_flight_trace::traced::{Traced, by_name};
use spacearm_model::{Dynamics, Vector};

/// Most coordinates of a traced controller (the 7-joint arm).
const MAX_N: usize = 7;
/// Samples read and torques written per semihosting call.
const CHUNK: usize = 64;
/// The value cortex-m-rt paints the stack with (`cortex_m_rt::STACK_PAINT_VALUE`).
const PAINT: u32 = cortex_m_rt::STACK_PAINT_VALUE;
/// SysTick's largest reload value (a 24-bit down counter).
const SYST_MAX: u32 = 0x00FF_FFFF;
/// Iterations of the calibration loop (two instructions each).
const CALIBRATION_LOOPS: u32 = 1_000_000;

/// Prints `message` on the host console and exits with status 1.
pub fn fail(message: core::fmt::Arguments<'_>) -> ! {
    if let Ok(mut out) = hio::hstdout() {
        let _ = writeln!(out, "firmware error: {message}");
    }
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)] // exit does not return under QEMU; on hardware, halt here
    loop {}
}

/// The traced controller called `name`.
pub fn traced(name: &str) -> &'static Traced {
    by_name(name).unwrap_or_else(|| fail(format_args!("no traced controller {name}")))
}

/// Builds the controller of `config` for `N` coordinates into `slot` in place (the images keep
/// it in a static that starts blank: see [`in_static`]), so that the controller, 9.5 KB for a
/// planar network controller, never passes through the stack.
pub fn build_into<const N: usize, B: BuildController<N>>(config: &B, slot: &mut B::Controller) {
    config
        .build_into(slot)
        .unwrap_or_else(|_| fail(format_args!("the configuration was rejected")))
}

/// What went wrong in an update, without its values: the firmware formats no floating-point
/// number, so core's float formatting (and the software double routines it calls: core is
/// prebuilt for the target's single-precision default) stays out of the image.
fn describe(e: &ControlError) -> (&'static str, &'static str, usize) {
    match *e {
        ControlError::NonFiniteInput { field, index, .. } => ("non-finite input", field, index),
        ControlError::NonFiniteOutput { field, index } => ("non-finite output", field, index),
        ControlError::NominalNotPositiveDefinite => ("nominal D0 not positive definite", "D0", 0),
        ControlError::InvalidPeriod(_) => ("invalid control period", "period", 0),
        _ => ("controller error", "", 0),
    }
}

/// Puts a value in a static of its own and returns it: the controller's state and the spatial
/// model live in statics, as a flight image would keep them. `in_static!(const T = value)` takes
/// a constant `value`, placed in the image by the compiler (an all-zero one in `.bss`) and never
/// built at run time: a controller's blank ([`spacearm_control::Blank`]), which [`build_into`]
/// then configures in place, and the spatial model's workspace. `in_static!(T = value)` writes
/// `value` straight into the static (not through a stack temporary, as `cortex_m::singleton!`
/// does): the spatial model, built at start-up. Each use site is a separate static; running one
/// twice fails.
macro_rules! in_static {
    (const $ty:ty = $value:expr) => {{
        static TAKEN: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(false);
        static mut SLOT: $ty = $value;
        if TAKEN.swap(true, core::sync::atomic::Ordering::SeqCst) {
            harness::fail(format_args!("a static initialised twice"));
        }
        #[allow(unsafe_code)]
        // SAFETY: TAKEN guards SLOT: this is its only access, once; the returned reference is the
        // only one.
        let slot: &'static mut $ty = unsafe { &mut *(&raw mut SLOT) };
        slot
    }};
    ($ty:ty = $value:expr) => {{
        static TAKEN: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(false);
        static mut SLOT: core::mem::MaybeUninit<$ty> = core::mem::MaybeUninit::uninit();
        if TAKEN.swap(true, core::sync::atomic::Ordering::SeqCst) {
            harness::fail(format_args!("a static initialised twice"));
        }
        #[allow(unsafe_code)]
        // SAFETY: TAKEN guards SLOT: this is its only access, once, before any reference to it
        // exists; the returned reference is the only one.
        let slot: &'static mut $ty = unsafe { (*(&raw mut SLOT)).write($value) };
        slot
    }};
}
pub(crate) use in_static;

/// The semihosting file `path` (NUL-terminated) opened in `mode`.
#[allow(unsafe_code)] // a semihosting call: the host reads `path` and returns a handle
fn open(path: &[u8], mode: usize) -> usize {
    // SAFETY: `path` is a valid NUL-terminated buffer for the duration of the call.
    let handle =
        unsafe { cortex_m_semihosting::syscall!(OPEN, path.as_ptr(), mode, path.len() - 1) };
    if handle == usize::MAX {
        let shown = core::str::from_utf8(&path[..path.len() - 1]).unwrap_or("?");
        fail(format_args!("cannot open {shown}"));
    }
    handle
}

/// Fills `buf` from the file `handle`.
#[allow(unsafe_code)] // a semihosting call: the host writes into `buf`
fn read_exact(handle: usize, buf: &mut [u8]) {
    // SAFETY: `buf` is valid for writes of its length for the duration of the call.
    let left = unsafe { cortex_m_semihosting::syscall!(READ, handle, buf.as_mut_ptr(), buf.len()) };
    if left != 0 {
        fail(format_args!("the trace ended {left} bytes early"));
    }
}

/// Writes `buf` to the file `handle`.
#[allow(unsafe_code)] // a semihosting call: the host reads `buf`
fn write_all(handle: usize, buf: &[u8]) {
    // SAFETY: `buf` is valid for reads of its length for the duration of the call.
    let left = unsafe { cortex_m_semihosting::syscall!(WRITE, handle, buf.as_ptr(), buf.len()) };
    if left != 0 {
        fail(format_args!("{left} bytes of the torques not written"));
    }
}

#[allow(unsafe_code)] // a semihosting call on a handle this harness opened
fn close(handle: usize) {
    // SAFETY: closing a handle returned by `open`.
    unsafe {
        cortex_m_semihosting::syscall!(CLOSE, handle);
    }
}

/// The command line's words after the image name: the trace and torque paths, each copied into
/// `buf` NUL-terminated.
#[allow(unsafe_code)] // a semihosting call: the host writes the command line into `line`
fn arguments(buf: &mut [u8; 512]) -> (&[u8], &[u8]) {
    let mut line = [0u8; 256];
    let mut block = [line.as_mut_ptr() as usize, line.len()];
    // SAFETY: `block` describes `line`, valid for writes of its length; the host updates
    // `block[1]` to the length it wrote.
    let status =
        unsafe { cortex_m_semihosting::syscall1(nr::GET_CMDLINE, block.as_mut_ptr() as usize) };
    if status != 0 {
        fail(format_args!(
            "no command line (start QEMU with -semihosting-config ...,arg=...)"
        ));
    }
    let text = &line[..block[1].min(line.len())];
    let mut words = text.split(|&b| b == b' ').filter(|w| !w.is_empty()).skip(1);
    let (Some(trace), Some(out)) = (words.next(), words.next()) else {
        fail(format_args!("usage: IMAGE TRACE TORQUES"));
    };
    let (a, b) = buf.split_at_mut(256);
    a[..trace.len()].copy_from_slice(trace);
    a[trace.len()] = 0;
    b[..out.len()].copy_from_slice(out);
    b[out.len()] = 0;
    (&a[..=trace.len()], &b[..=out.len()])
}

/// Ticks between two readings of the down-counting SysTick.
#[inline(always)]
fn elapsed(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & SYST_MAX
}

#[inline(always)]
fn now() -> u32 {
    compiler_fence(Ordering::SeqCst);
    let t = SYST::get_current();
    compiler_fence(Ordering::SeqCst);
    t
}

/// Ticks of `CALIBRATION_LOOPS` iterations of a two-instruction loop.
#[allow(unsafe_code)] // inline assembly: a counted loop that touches only its register
fn calibration_ticks() -> u32 {
    let start = now();
    // SAFETY: the loop only decrements its own register.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, {n}, #1",
            "bne 2b",
            n = inout(reg) CALIBRATION_LOOPS => _,
            options(nomem, nostack),
        );
    }
    elapsed(start, now())
}

#[allow(unsafe_code)] // the linker's symbols; only their addresses are taken
unsafe extern "C" {
    /// The bottom of the stack region (cortex-m-rt's linker script).
    static _stack_end: u32;
    /// The top of the stack region: the initial stack pointer.
    static _stack_start: u32;
}

/// The stack region `[bottom, top)`.
fn stack_region() -> (usize, usize) {
    (
        &raw const _stack_end as usize,
        &raw const _stack_start as usize,
    )
}

/// The lowest stack address written since the region was painted (by cortex-m-rt before `main`,
/// or by [`repaint_below`]).
#[allow(unsafe_code)] // reads the stack region between the linker's symbols
fn lowest_written() -> usize {
    let (bottom, top) = stack_region();
    let mut at = bottom;
    // SAFETY: every word in [bottom, top) is RAM reserved for the stack; reading it is sound.
    while at < top && unsafe { core::ptr::read_volatile(at as *const u32) } == PAINT {
        at += 4;
    }
    at
}

/// Paints the free stack below `sp` (less a margin for this function's own frame) again, so
/// that the replay loop's high-water mark is measured apart from start-up's.
#[allow(unsafe_code)] // writes the unused part of the stack region
fn repaint_below(sp: usize) {
    let (bottom, _) = stack_region();
    let mut at = bottom;
    // SAFETY: nothing lives below the stack pointer (no interrupt is enabled), and the margin
    // keeps clear of this function's own frame.
    while at + 4 <= sp.saturating_sub(256) {
        unsafe { core::ptr::write_volatile(at as *mut u32, PAINT) };
        at += 4;
    }
}

/// One update, never inlined, so that the timer readings around it bracket all of its work.
#[inline(never)]
fn update<const N: usize, C: Controller<N>>(
    controller: &mut C, sample: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
    tau: &mut Vector<N>,
) -> Result<(), ControlError> {
    controller.update(sample, nominal, period, tau)
}

/// Statics the replay works in: the input and output chunks.
struct Buffers {
    samples: [u8; CHUNK * sample_bytes(MAX_N)],
    torques: [u8; CHUNK * torque_bytes(MAX_N)],
    paths: [u8; 512],
}

/// Replays the trace named on the command line through `controller` with its `nominal` model,
/// writes the torques, prints the figures and exits.
pub fn replay<const N: usize, C: Controller<N>>(
    traced: &Traced, controller: &mut C, nominal: &mut dyn Dynamics<N>,
) -> ! {
    let buffers = cortex_m::singleton!(: Buffers = Buffers {
        samples: [0; CHUNK * sample_bytes(MAX_N)],
        torques: [0; CHUNK * torque_bytes(MAX_N)],
        paths: [0; 512],
    })
    .unwrap_or_else(|| fail(format_args!("replay started twice")));
    let Some(mut peripherals) = cortex_m::Peripherals::take() else {
        fail(format_args!("peripherals taken twice"));
    };
    let syst = &mut peripherals.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(SYST_MAX);
    syst.clear_current();
    syst.enable_counter();

    let overhead = (0..8).map(|_| elapsed(now(), now())).min().unwrap_or(0);
    let calibration = calibration_ticks().saturating_sub(overhead);

    let (trace_path, out_path) = arguments(&mut buffers.paths);
    let input = open(trace_path, nr::open::R_BINARY);
    let mut head = [0u8; HEADER_BYTES];
    read_exact(input, &mut head);
    let header = Header::decode(&head).unwrap_or_else(|_| {
        fail(format_args!(
            "the trace's header is not a version-1 trace header"
        ))
    });
    if header.kind != FileKind::Trace || header.name() != traced.name || header.n as usize != N {
        fail(format_args!(
            "the trace is of {} ({} coordinates): this image replays {} ({N})",
            header.name(),
            header.n,
            traced.name
        ));
    }
    let output = open(out_path, nr::open::W_TRUNC_BINARY);
    write_all(output, &header.with_kind(FileKind::Torques).encode());

    let (in_size, out_size) = (sample_bytes(N), torque_bytes(N));
    let mut tau = Vector::<N>::zeros();
    let (mut ticks, mut ticks_min, mut ticks_max) = (0u64, u32::MAX, 0u32);
    let sp_at_loop = cortex_m::register::msp::read() as usize;
    let lowest_at_start = lowest_written();
    repaint_below(sp_at_loop);
    let samples = header.samples as usize;
    let mut done = 0;
    while done < samples {
        let count = CHUNK.min(samples - done);
        let chunk = &mut buffers.samples[..count * in_size];
        read_exact(input, chunk);
        for (k, bytes) in chunk.chunks_exact(in_size).enumerate() {
            let sample = decode_sample::<N>(bytes);
            let start = now();
            let result = update(controller, &sample, &mut *nominal, header.period, &mut tau);
            let spent = elapsed(start, now());
            if let Err(e) = result {
                let (what, field, index) = describe(&e);
                fail(format_args!(
                    "sample {}: {what}: {field}[{index}]",
                    done + k
                ));
            }
            ticks += u64::from(spent);
            ticks_min = ticks_min.min(spent);
            ticks_max = ticks_max.max(spent);
            encode_torque(&tau, &mut buffers.torques[k * out_size..]);
        }
        write_all(output, &buffers.torques[..count * out_size]);
        done += count;
    }
    close(input);
    close(output);

    let lowest_in_loop = lowest_written();
    let top = stack_region().1;
    if let Ok(mut out) = hio::hstdout() {
        let _ = writeln!(
            out,
            "figures name={} samples={samples} stack_bytes={} startup_stack_bytes={} \
             update_stack_bytes={} ticks={ticks} \
             ticks_min={ticks_min} ticks_max={ticks_max} overhead_ticks={overhead} \
             calibration_instructions={} calibration_ticks={calibration}",
            traced.name,
            top - lowest_at_start.min(lowest_in_loop),
            top - lowest_at_start,
            sp_at_loop - lowest_in_loop,
            2 * CALIBRATION_LOOPS,
        );
    }
    debug::exit(debug::EXIT_SUCCESS);
    #[allow(clippy::empty_loop)] // exit does not return under QEMU; on hardware, halt here
    loop {}
}
