//! Early return at the exact lift-off, and serialised states continuing bit for bit in Event Mode.

use crate::*;
use ewb::ModelId;
use ewb_test_support::fmi3::*;

#[test]
fn a_step_returns_early_exactly_where_the_pads_leave_the_disc() {
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(3000 + id.index(), true, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
        let (mut t, mut last_x) = (0.0, 0.0);
        let mut early = None;
        for _ in 0..1000 {
            assert_eq!(fmu.set(c, "V_m", lift_off_voltage(t)), OK);
            let end = (t * 1e3 + 1.0).round() * 1e-3;
            let s = fmu.do_step(c, t, end - t);
            assert_eq!(s.status, OK);
            let x = fmu.get(c, &["X_w", "contact_indicator", "time"]).1;
            assert_eq!(x[2], s.time, "{id}: time is the instance's");
            if s.early {
                assert!(s.event && s.time < end && s.time > t, "{id}: {s:?}");
                early = Some((s.time, x[0], last_x));
                break;
            }
            assert!(!s.event, "{id}: no event without an early return");
            last_x = x[0];
            t = s.time;
        }
        let (at, x_w, before) = early.unwrap_or_else(|| panic!("{id}: the pads never lifted"));
        // Just past the root, on the lifted side: X_w < 0, by no more than the rate times a
        // few ulps of time (|V_w| < 1 m/s); the communication point before was in contact.
        assert!(x_w < 0.0 && x_w > -1e-15, "{id}: X_w = {x_w:e} at {at}");
        assert!(before > 0.0, "{id}");
        let f_c = fmu.get(c, &["F_c"]).1[0];
        assert_eq!(f_c, 0.0, "{id}: lifted, no force");
        fmu.handle_event(c);
        // On from the event to the next communication point, as a master does.
        let end = (at * 1e3).ceil() * 1e-3;
        let s = fmu.do_step(c, at, end - at);
        assert_eq!((s.status, s.early, s.time), (OK, false, end), "{id}");
        fmu.free(c);
    }
}

#[test]
fn a_serialised_state_continues_bit_for_bit_in_event_mode() {
    for id in [ModelId::Benchmark, ModelId::Rom3, ModelId::Rom6] {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(4000 + id.index(), true, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
        let mut t = 0.0;
        loop {
            assert_eq!(fmu.set(c, "V_m", lift_off_voltage(t)), OK);
            let s = fmu.do_step(c, t, 1e-3);
            t = s.time;
            if s.event {
                break;
            }
        }
        assert_eq!(fmu.one(c, "fmi3EnterEventMode"), OK);
        let blob = fmu.serialize(c);
        let go_on = |c: Instance| -> Vec<String> {
            assert_eq!(fmu.update(c).0, OK);
            assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
            let mut now = t;
            (0..200)
                .map(|_| {
                    assert_eq!(fmu.set(c, "V_m", if now < 0.35 { -12.0 } else { 12.0 }), OK);
                    let s = fmu.do_step(c, now, 2e-3);
                    now = s.time;
                    if s.event {
                        fmu.handle_event(c);
                    }
                    bits(&fmu.get(c, &OUTPUTS).1)
                })
                .collect()
        };
        let first = go_on(c);
        // Into a fresh instance that uses Event Mode; one that does not refuses it.
        let other = fmu.cs(4100 + id.index(), true, None);
        assert_eq!(fmu.restore(other, &blob), OK);
        assert_eq!(go_on(other), first, "{id}");
        let plain = fmu.cs(4200 + id.index(), false, None);
        assert_eq!(fmu.restore(plain, &blob), ERROR);
        for i in [c, other, plain] {
            fmu.free(i);
        }
    }
}
