//! What a call tells its caller: a [`Status`] of the standards' common scale and, for anything but plain
//! success, a [`Notice`] with the message that explains it. Each standard maps [`Status`] to its own C
//! type (fmi2/types.rs).

/// The outcome classes FMI 2.0 and 3.0 share, ordered by severity (the discriminants are FMI 2.0's and
/// FMI 3.0's codes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u8)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// A call's outcome other than plain success: the status to return and the message that explains it.
/// A `Warning` means the call did its work; anything worse means it changed nothing.
#[derive(Debug)]
pub struct Notice(Box<Explained>);

/// What a [`Notice`] holds, boxed so that an [`Outcome`] is one pointer: the common `Ok` comes back in a
/// register, not through memory.
#[derive(Debug)]
pub struct Explained {
    pub status: Status,
    pub message: String,
}

impl Notice {
    #[cold]
    pub fn new(status: Status, message: String) -> Notice {
        Notice(Box::new(Explained { status, message }))
    }
    pub fn status(&self) -> Status {
        self.0.status
    }
    pub fn into_parts(self) -> (Status, String) {
        let Explained { status, message } = *self.0;
        (status, message)
    }
}

pub type Outcome = Result<(), Notice>;

pub fn error(message: impl Into<String>) -> Notice {
    Notice::new(Status::Error, message.into())
}
