//! Allocation-free stepping (issue 26), counted by a global allocator: every brake, linked
//! in-process through the same generic functions its FMI 2.0 library exports, touches the
//! heap in no fmi2SetReal, fmi2DoStep or fmi2GetReal after the first step at a step size.
//! `malloc_calls.rs` counts the shipped libraries' calls to malloc the same way.

#[path = "real_time/scenarios.rs"]
mod scenarios;

use ewb::ModelId;
use ewb::brake_fmu::BrakeFmu;
use ewb::fmi::fmi2::export as x;
use ewb::fmi::model::Model;
use ewb::fmi::state::Call;
use ewb::fmi::sys::*;
use ewb::fmi::variables::{BaseType, Value};
use scenarios::Calls;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations (alloc, alloc_zeroed, realloc) of the thread that asked for it.
struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static CALLS: Cell<u64> = const { Cell::new(0) };
}

fn note() {
    // try_with: a thread's allocations after its locals are gone are not counted.
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            let _ = CALLS.try_with(|n| n.set(n.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: the caller's layout, as GlobalAlloc requires.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: as for alloc.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: the caller's block and layout.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's block and layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Starts or stops counting on this thread; returns the allocations since the start.
fn count(on: bool) -> u64 {
    if on {
        CALLS.with(|n| n.set(0));
    }
    COUNTING.with(|c| c.set(on));
    CALLS.with(Cell::get)
}

unsafe extern "C" fn instantiate<S: Model>(
    name: fmi2String,
    ty: fmi2Type,
    guid: fmi2String,
    resources: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: the caller's arguments, as for fmi2Instantiate.
    unsafe { x::instantiate::<S>(name, ty, guid, resources, functions, visible, logging) }
}
unsafe extern "C" fn setup<S: Model>(
    c: fmi2Component,
    td: i32,
    tol: f64,
    start: f64,
    sd: i32,
    stop: f64,
) -> fmi2Status {
    // SAFETY: as for fmi2SetupExperiment.
    unsafe { x::setup_experiment::<S>(c, td, tol, start, sd, stop) }
}
unsafe extern "C" fn enter_init<S: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as for fmi2EnterInitializationMode.
    unsafe { x::enter_initialization_mode::<S>(c) }
}
unsafe extern "C" fn exit_init<S: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: as for fmi2ExitInitializationMode.
    unsafe { x::exit_initialization_mode::<S>(c) }
}
unsafe extern "C" fn set_real<S: Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const f64,
) -> fmi2Status {
    let call = Call::SetValues(BaseType::Real);
    // SAFETY: as for fmi2SetReal.
    unsafe { x::set_values::<S, f64>(c, call, BaseType::Real, vr, n, v, Value::Real) }
}
unsafe extern "C" fn set_integer<S: Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const i32,
) -> fmi2Status {
    let call = Call::SetValues(BaseType::Integer);
    // SAFETY: as for fmi2SetInteger.
    unsafe { x::set_values::<S, i32>(c, call, BaseType::Integer, vr, n, v, Value::Integer) }
}
unsafe extern "C" fn get_real<S: Model>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    v: *mut f64,
) -> fmi2Status {
    // SAFETY: as for fmi2GetReal.
    unsafe { x::get_reals::<S>(c, vr, n, v) }
}
unsafe extern "C" fn do_step<S: Model>(c: fmi2Component, t: f64, h: f64, np: i32) -> fmi2Status {
    // SAFETY: as for fmi2DoStep.
    unsafe { x::do_step::<S>(c, t, h, np) }
}
unsafe extern "C" fn free<S: Model>(c: fmi2Component) {
    // SAFETY: as for fmi2FreeInstance.
    unsafe { x::free_instance::<S>(c) }
}

fn calls<S: Model>() -> Calls {
    Calls {
        instantiate: instantiate::<S>,
        setup: setup::<S>,
        enter_init: enter_init::<S>,
        exit_init: exit_init::<S>,
        set_real: set_real::<S>,
        set_integer: set_integer::<S>,
        get_real: get_real::<S>,
        do_step: do_step::<S>,
        free: free::<S>,
    }
}

fn calls_of(id: ModelId) -> Calls {
    use ewb::brake::*;
    match id {
        ModelId::Benchmark => calls::<BrakeFmu<Benchmark>>(),
        ModelId::Rom1 => calls::<BrakeFmu<Rom1>>(),
        ModelId::Rom2 => calls::<BrakeFmu<Rom2>>(),
        ModelId::Rom3 => calls::<BrakeFmu<Rom3>>(),
        ModelId::Rom4 => calls::<BrakeFmu<Rom4>>(),
        ModelId::Rom5 => calls::<BrakeFmu<Rom5>>(),
        ModelId::Rom6 => calls::<BrakeFmu<Rom6>>(),
    }
}

/// The counter counts: a Vec made while counting is seen (the test cannot pass vacuously).
#[test]
fn the_counter_sees_an_allocation() {
    count(true);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert_eq!(count(false), 1);
    drop(v);
}

/// 7 brakes x 7 scenarios of 30 s each (about 1.2e6 counted steps): not one heap call after
/// each run's first step.
#[test]
fn no_step_touches_the_heap_after_the_first() {
    scenarios::assert_no_heap_calls(&calls_of, 30.0, 100_000, &count);
}

/// A thousand instances of one design share its ladders: none of their steps after the first
/// touches the heap, and every instance after the first is made with half the first one's
/// heap calls at most. (That the last instance's free releases them: ewb-models'
/// ladder_sharing test, and memcheck's 0 bytes lost.)
#[test]
fn a_thousand_instances_share_one_design() {
    scenarios::assert_fleet_shares(calls_of(ModelId::Benchmark), &count);
}
