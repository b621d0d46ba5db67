//! The heap in use, from glibc's mallinfo2: it counts every allocation of the process,
//! the FMU libraries' included. Shared by crates/fmu/tests/long_run.rs and the step-cost benchmark.

#[repr(C)]
struct MallInfo2 {
    arena: usize,
    ordblks: usize,
    smblks: usize,
    hblks: usize,
    hblkhd: usize,
    usmblks: usize,
    fsmblks: usize,
    uordblks: usize,
    fordblks: usize,
    keepcost: usize,
}

unsafe extern "C" {
    fn mallinfo2() -> MallInfo2;
}

/// Bytes of heap allocated and not freed.
pub fn heap_in_use() -> usize {
    // SAFETY: glibc's mallinfo2 takes no arguments and returns a struct by value.
    let m = unsafe { mallinfo2() };
    m.uordblks + m.hblkhd
}
