//! One sequence's instance and what the test knows of it, and its calls by concern: the
//! life cycle, values and steps, Model Exchange (FMU states: `fmu_states.rs`). Each call
//! says what it answered, what the test expects of a legal call, and the state it leads to.

use super::*;

mod fmu_states;

/// What a call answered, and what the test knows of it.
pub(super) struct Answer {
    status: fmi2Status,
    /// What a legal call must answer, where the test knows it exactly (None: any of OK,
    /// Warning, Error or, for evaluations in Model Exchange, Discard).
    expected: Option<fmi2Status>,
    /// The state a successful call leads to.
    after: St,
}

/// A sequence's instance and what the test knows of it.
pub(super) struct Sequence<'a> {
    pub(super) fmu: &'a Fmu,
    me: bool,
    pub(super) name: String,
    guid: String,
    pub(super) c: fmi2Component,
    pub(super) st: St,
    time: f64,
    /// The stop time and the start time it was set with.
    stop: Option<(f64, f64)>,
    /// The instance's live FMU states, and the instance each describes.
    own: Vec<(fmi2FMUstate, Saved)>,
    /// The last state freed (its memory may serve a new one).
    freed: Option<fmi2FMUstate>,
    /// The blobs serialised, and the instance each describes.
    blobs: Vec<(Vec<u8>, Saved)>,
    pub(super) others: Others,
    /// The sibling's and deserialised sibling blobs' state: just initialised, at t = 0.
    sibling_saved: Saved,
}

impl<'a> Sequence<'a> {
    /// A new instance of `fmu`, with donors of the same model, the other interface and
    /// `other_model`.
    pub(super) fn new(fmu: &'a Fmu, other_model: &Fmu, me: bool) -> Sequence<'a> {
        let name = format!(
            "fuzz-{}-{}-{}",
            fmu.id.name(),
            if me { "me" } else { "cs" },
            NAMES.fetch_add(1, Ordering::Relaxed)
        );
        let others = Others {
            sibling: donor(fmu, &format!("{name}-sibling"), me),
            other_interface: donor(fmu, &format!("{name}-interface"), !me),
            other_library: donor(other_model, &format!("{name}-library"), me),
        };
        let c = if me {
            fmu.instantiate_me(&name)
        } else {
            fmu.instantiate(&name)
        };
        Sequence {
            fmu,
            me,
            guid: info(fmu.id).guid,
            name,
            c,
            st: St::Instantiated,
            time: 0.0,
            stop: None,
            own: Vec::new(),
            freed: None,
            blobs: Vec::new(),
            others,
            sibling_saved: Saved {
                st: if me { St::EventMode } else { St::StepComplete },
                time: 0.0,
                stop: None,
            },
        }
    }

    /// fmi2Instantiate with a good or wrong GUID and name, after the sequence freed its
    /// instance (a second instance is not this test's subject).
    pub(super) fn instantiate(
        &mut self,
        good_guid: bool,
        good_name: bool,
    ) -> Result<(), TestCaseError> {
        if self.st != St::None {
            return Ok(());
        }
        CALLS.fetch_add(1, Ordering::Relaxed);
        let g = if good_guid {
            self.guid.as_str()
        } else {
            "{wrong}"
        };
        let n = if good_name { self.name.as_str() } else { "  " };
        let interface = if self.me {
            fmi2Type_fmi2ModelExchange
        } else {
            fmi2Type_fmi2CoSimulation
        };
        self.c = self
            .fmu
            .instantiate_with(Some(n), interface, g, Some(&callbacks()));
        prop_assert_eq!(self.c.is_null(), !(good_guid && good_name));
        if !self.c.is_null() {
            // The states of the freed instance went with it; the blobs are bytes.
            (self.st, self.time, self.stop, self.freed) = (St::Instantiated, 0.0, None, None);
            self.own.clear();
        }
        Ok(())
    }

    /// One call on the live instance, checked against the oracle.
    pub(super) fn call(&mut self, op: &Op) -> Result<(), TestCaseError> {
        let logged_before = message_count(&self.name);
        let legal = allowed(self.st, op, self.me);
        CALLS.fetch_add(1, Ordering::Relaxed);
        let answer = match op {
            Op::Setup { .. } | Op::Enter | Op::Exit | Op::Terminate | Op::Reset => {
                self.lifecycle(op, legal)
            }
            Op::SetReal { .. }
            | Op::SetInteger { .. }
            | Op::GetReal { .. }
            | Op::DebugLogging { .. }
            | Op::DoStep { .. }
            | Op::LastSuccessfulTime => self.values(op)?,
            Op::GetState { .. }
            | Op::SetState(_)
            | Op::FreeState(_)
            | Op::Serialize(_)
            | Op::Deserialize { .. } => self.fmu_states(op)?,
            _ => self.model_exchange(op, legal)?,
        };
        self.st = match check_answer(
            &self.name,
            op,
            self.st,
            self.me,
            legal,
            answer.expected,
            answer.status,
            logged_before,
        )? {
            Some(error_or_same) => error_or_same,
            None => answer.after,
        };
        Ok(())
    }

    /// Setup, initialization and its end, termination and reset.
    fn lifecycle(&mut self, op: &Op, legal: bool) -> Answer {
        let (mut expected, mut after): (Option<fmi2Status>, St) = (None, self.st);
        let status: fmi2Status = match op {
            Op::Setup { start, stop: s } => {
                let status = self.fmu.setup_with(self.c, *start, *s);
                if status == OK {
                    self.time = *start;
                    self.stop = s.map(|s| (s, *start));
                }
                if legal {
                    let valid = start.is_finite() && s.is_none_or(|s| s >= *start);
                    expected = Some(if valid { OK } else { ERROR });
                }
                status
            }
            Op::Enter => {
                after = St::Init;
                expected = Some(OK);
                self.fmu.one("fmi2EnterInitializationMode", self.c)
            }
            Op::Exit => {
                after = if self.me {
                    St::EventMode
                } else {
                    St::StepComplete
                };
                self.fmu.one("fmi2ExitInitializationMode", self.c)
            }
            Op::Terminate => {
                after = St::Terminated;
                expected = Some(OK);
                self.fmu.one("fmi2Terminate", self.c)
            }
            Op::Reset => {
                let s = self.fmu.one("fmi2Reset", self.c);
                if s == OK {
                    (self.time, self.stop, after) = (0.0, None, St::Instantiated);
                }
                expected = Some(OK);
                s
            }
            _ => unreachable!("{op:?} is not a lifecycle call"),
        };
        Answer {
            status,
            expected,
            after,
        }
    }

    /// Getting and setting values, logging, and Co-Simulation's steps and status.
    fn values(&mut self, op: &Op) -> Result<Answer, TestCaseError> {
        let (mut expected, after): (Option<fmi2Status>, St) = (None, self.st);
        let status: fmi2Status = match op {
            Op::SetReal { vrs, values, null } => {
                if *null {
                    // SAFETY: NULL arrays with n > 0 must be refused, not read.
                    unsafe {
                        self.fmu.sym::<Set>("fmi2SetReal")(
                            self.c,
                            std::ptr::null(),
                            vrs.len().max(1),
                            std::ptr::null(),
                        )
                    }
                } else {
                    self.fmu.set(self.c, vrs, &values[..vrs.len()])
                }
            }
            Op::SetInteger { vrs, values } => self.fmu.set_int(self.c, vrs, &values[..vrs.len()]),
            Op::GetReal { vrs, null } => {
                if *null {
                    // SAFETY: as above.
                    unsafe {
                        self.fmu.sym::<Get>("fmi2GetReal")(
                            self.c,
                            std::ptr::null(),
                            vrs.len().max(1),
                            std::ptr::null_mut(),
                        )
                    }
                } else {
                    let (s, v) = self.fmu.get(self.c, vrs);
                    if s == OK {
                        for (vr, x) in vrs.iter().zip(&v) {
                            prop_assert!(
                                (*vr as usize) < info(self.fmu.id).variables.len(),
                                "unknown vr {} read",
                                vr
                            );
                            prop_assert!(x.is_finite(), "vr {} = {} with fmi2OK", vr, x);
                        }
                    }
                    s
                }
            }
            Op::DebugLogging { on, categories } => {
                let f: DebugLogging = self.fmu.sym("fmi2SetDebugLogging");
                let c_strings: Vec<std::ffi::CString> = categories
                    .iter()
                    .map(|s| std::ffi::CString::new(*s).unwrap())
                    .collect();
                let ptrs: Vec<fmi2String> = c_strings.iter().map(|s| s.as_ptr()).collect();
                // SAFETY: valid strings for the call's duration.
                unsafe { f(self.c, i32::from(*on), ptrs.len(), ptrs.as_ptr()) }
            }
            Op::DoStep { t_offset, h } => {
                let s = self.fmu.step(self.c, self.time + t_offset, *h);
                if s == OK {
                    prop_assert!(
                        self.stop.is_none_or(|(end, _)| self.time + t_offset + h
                            <= end + 1e-12 * end.abs() + 1e-9 * h),
                        "a step past stopTime {:?} was taken",
                        self.stop
                    );
                    self.time = self.time + t_offset + h;
                }
                s
            }
            Op::LastSuccessfulTime => {
                let f: RealStatus = self.fmu.sym("fmi2GetRealStatus");
                let mut t = f64::NAN;
                // SAFETY: a valid pointer.
                let s = unsafe { f(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
                if s == OK {
                    prop_assert_eq!(t.to_bits(), self.time.to_bits(), "FMU self.time");
                }
                expected = Some(OK);
                s
            }
            _ => unreachable!("{op:?} is not a values call"),
        };
        Ok(Answer {
            status,
            expected,
            after,
        })
    }

    /// Model Exchange's modes, time, states and derivatives.
    fn model_exchange(&mut self, op: &Op, legal: bool) -> Result<Answer, TestCaseError> {
        let (mut expected, mut after): (Option<fmi2Status>, St) = (None, self.st);
        let status: fmi2Status = match op {
            Op::EnterEventMode => {
                after = St::EventMode;
                expected = Some(OK);
                self.fmu.one("fmi2EnterEventMode", self.c)
            }
            Op::NewDiscreteStates => {
                let nds: NewDiscrete = self.fmu.sym("fmi2NewDiscreteStates");
                let mut event = fmi2EventInfo::default();
                expected = Some(OK);
                // SAFETY: a valid pointer.
                unsafe { nds(self.c, &mut event) }
            }
            Op::EnterContinuousTime => {
                after = St::ContinuousTime;
                expected = Some(OK);
                self.fmu.one("fmi2EnterContinuousTimeMode", self.c)
            }
            Op::CompletedIntegratorStep => {
                let f: CompletedIntegratorStep = self.fmu.sym("fmi2CompletedIntegratorStep");
                let (mut event, mut terminate) = (1, 1);
                expected = Some(OK);
                // SAFETY: valid pointers.
                let s = unsafe { f(self.c, 1, &mut event, &mut terminate) };
                if s == OK {
                    prop_assert_eq!((event, terminate), (0, 0));
                }
                s
            }
            Op::SetTime { t_offset } => {
                let t = self.time + t_offset;
                let s = self.fmu.set_time(self.c, t);
                if s == OK {
                    self.time = t;
                }
                if legal {
                    // Past stopTime by more than the integrator's margin, 5 % of the
                    // experiment, is refused (rounding at the limit is left open).
                    let limit = self
                        .stop
                        .map_or(f64::INFINITY, |(end, start)| end + 0.05 * (end - start));
                    let near = (t - limit).abs() <= 1e-9 * limit.abs().max(1.0);
                    if !t.is_finite() || t > limit && !near {
                        expected = Some(ERROR);
                    } else if !near {
                        expected = Some(OK);
                    }
                }
                s
            }
            Op::SetStates { value } => {
                if legal {
                    expected = Some(if value.is_finite() { OK } else { ERROR });
                }
                self.fmu
                    .set_states(self.c, &vec![*value; self.fmu.id.order()])
            }
            Op::GetDerivatives => {
                let (s, dx) = self.fmu.derivatives(self.c);
                if s == OK {
                    prop_assert!(dx.iter().all(|v| v.is_finite()), "{:?} with fmi2OK", dx);
                }
                s
            }
            _ => unreachable!("{op:?} is not a model_exchange call"),
        };
        Ok(Answer {
            status,
            expected,
            after,
        })
    }
}
