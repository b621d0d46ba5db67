//! fmi2FreeInstance frees all memory the FMU allocated, the FMU states the importer did not
//! free included (FMI 2.0, section 2.1.5). Its own test binary: the heap is measured for the
//! whole process (glibc's mallinfo2), so nothing else may run beside it.

use ewb::ModelId;
use ewb_test_support::fmi2::*;
use ewb_test_support::heap::heap_in_use;

#[test]
fn states_left_unfreed_are_freed_with_their_instance() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let cycle = |k: usize| {
        let name = format!("leaky-{k}");
        let c = fmu.instantiate(&name);
        fmu.initialize(c);
        for step in 0..20 {
            assert_eq!(fmu.set(c, &[vr("V_m")], &[12.0]), OK);
            assert_eq!(fmu.step(c, f64::from(step) * 1e-3, 1e-3), OK);
            let _left_unfreed = fmu.new_state(c);
        }
        fmu.free(c);
        forget(&name);
    };
    (0..50).for_each(cycle); // warm up the allocator and the test's log
    let before = heap_in_use();
    (0..2000).for_each(cycle);
    let grown = heap_in_use() as i64 - before as i64;
    // Before the fix: about 100 MB (40,000 states of about 2.5 kB).
    assert!(
        grown.abs() < 256 * 1024,
        "2000 instances with 20 unfreed states each grew the heap by {grown} bytes"
    );
}
