//! The FMU-state calls of a sequence: get, set, free, serialise and deserialise, with the
//! instance's own live and freed states, states of other instances and libraries, and blobs
//! that are its own, foreign or corrupt.

use super::*;

impl Sequence<'_> {
    /// A state argument, and what setting it would make of the instance (None: refused).
    fn pick(&self, which: Which) -> (fmi2FMUstate, Option<Saved>) {
        match which {
            Which::Own(k) if !self.own.is_empty() => {
                let (s, saved) = self.own[k % self.own.len()];
                (s, Some(saved))
            }
            Which::Own(_) | Which::Null => (std::ptr::null_mut(), None),
            Which::Freed => (self.freed.unwrap_or(std::ptr::null_mut()), None),
            Which::Sibling => (self.others.sibling.1, Some(self.sibling_saved)),
            Which::OtherInterface => (self.others.other_interface.1, None),
            Which::OtherLibrary => (self.others.other_library.1, None),
        }
    }

    /// The FMU-state calls, with the instance's own, freed and foreign states and blobs.
    pub(super) fn fmu_states(&mut self, op: &Op) -> Result<Answer, TestCaseError> {
        // Every call here has an answer the test knows.
        let expected: Option<fmi2Status>;
        let mut after = self.st;
        let status: fmi2Status = match op {
            Op::GetState { reuse } => {
                let mut s: fmi2FMUstate = match (reuse, self.own.last()) {
                    (true, Some((s, _))) => *s,
                    _ => std::ptr::null_mut(),
                };
                let reused = !s.is_null();
                let status = self.fmu.get_state(self.c, &mut s);
                expected = Some(OK);
                if status == OK {
                    let saved = Saved {
                        st: self.st,
                        time: self.time,
                        stop: self.stop,
                    };
                    if reused {
                        prop_assert_eq!(s, self.own.last().unwrap().0, "a reused state moved");
                        self.own.last_mut().unwrap().1 = saved;
                    } else {
                        self.own.push((s, saved));
                        if self.freed == Some(s) {
                            self.freed = None; // the self.freed state's memory serves again
                        }
                    }
                }
                status
            }
            Op::SetState(which) => {
                let (s, saved) = self.pick(*which);
                let status = self.fmu.set_state(self.c, s);
                match saved {
                    Some(saved) => {
                        expected = Some(OK);
                        if status == OK {
                            (after, self.time, self.stop) = (saved.st, saved.time, saved.stop);
                        }
                    }
                    None => expected = Some(ERROR),
                }
                status
            }
            Op::FreeState(which) => {
                let (s, _) = self.pick(*which);
                let mine = self.own.iter().position(|(o, _)| *o == s);
                let mut arg = s;
                let status = self.fmu.free_state(self.c, &mut arg);
                // Only one's self.own live states are self.freed; a NULL *FMUstate is no state.
                expected = Some(if mine.is_some() || s.is_null() {
                    OK
                } else {
                    ERROR
                });
                if status == OK {
                    prop_assert!(arg.is_null());
                    if let Some(k) = mine {
                        self.own.remove(k);
                        self.freed = Some(s);
                    }
                }
                status
            }
            Op::Serialize(which) => {
                let (s, saved) = self.pick(*which);
                let result = self.fmu.serialize(self.c, s);
                // Any live state of this library serialises, the other interface's too.
                let live = saved.is_some() || matches!(which, Which::OtherInterface);
                expected = Some(if live { OK } else { ERROR });
                match result {
                    Ok(bytes) => {
                        if let Some(saved) = saved {
                            self.blobs.push((bytes, saved));
                        }
                        OK
                    }
                    Err(status) => status,
                }
            }
            Op::Deserialize { bytes, garbage_out } => {
                let (blob, saved): (Vec<u8>, Option<Saved>) = match bytes {
                    Bytes::Own(k) if !self.blobs.is_empty() => {
                        let (b, saved) = &self.blobs[k % self.blobs.len()];
                        (b.clone(), Some(*saved))
                    }
                    Bytes::Own(_) | Bytes::Sibling => {
                        (self.others.sibling.2.clone(), Some(self.sibling_saved))
                    }
                    Bytes::OtherInterface => (self.others.other_interface.2.clone(), None),
                    Bytes::OtherLibrary => (self.others.other_library.2.clone(), None),
                    Bytes::Corrupt => {
                        let mut b = self.others.sibling.2.clone();
                        let middle = b.len() / 2;
                        b[middle] ^= 0x40;
                        (b, None)
                    }
                };
                // An output argument: what it holds on entry must not matter.
                let mut out: fmi2FMUstate = if *garbage_out {
                    0x8 as fmi2FMUstate
                } else {
                    std::ptr::null_mut()
                };
                let status = self.fmu.deserialize(self.c, &blob, &mut out);
                expected = Some(if saved.is_some() { OK } else { ERROR });
                if status == OK {
                    prop_assert!(!out.is_null());
                    prop_assert!(
                        self.own.iter().all(|(o, _)| *o != out),
                        "a live state was reused"
                    );
                    self.own.push((out, saved.unwrap()));
                    if self.freed == Some(out) {
                        self.freed = None;
                    }
                }
                status
            }
            _ => unreachable!("{op:?} is not a fmu_states call"),
        };
        Ok(Answer {
            status,
            expected,
            after,
        })
    }
}
