//! Why a call failed: the one error type of the instance's calls, answered once at the C
//! boundary ([`crate::instance::Instance::run`]) as an fmi2Status and a log message.

/// A call that could not do what was asked. The message says why, naming the offending
/// value and what is allowed; the call's name is put in front of it when it is logged.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// fmi2Error: the call failed and the instance enters the Error state.
    Error(String),
    /// fmi2Discard: the call could not answer (a Model Exchange solver may retry with other
    /// states); the instance is unchanged.
    Discard(String),
}

impl Fault {
    /// A call that failed, with its message.
    pub fn error(message: impl Into<String>) -> Fault {
        Fault::Error(message.into())
    }

    /// The fault for an argument pointer that is NULL.
    pub fn null(what: &str) -> Fault {
        Fault::Error(format!("{what} is NULL"))
    }
}

/// A model's error message is an fmi2Error.
impl From<String> for Fault {
    fn from(message: String) -> Fault {
        Fault::Error(message)
    }
}

impl From<&str> for Fault {
    fn from(message: &str) -> Fault {
        Fault::Error(message.to_string())
    }
}

/// What a call of an instance answers: fmi2OK or fmi2Warning (with the warnings logged), or a
/// fault.
pub type Outcome = Result<crate::state::Status, Fault>;
