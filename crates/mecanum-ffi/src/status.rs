//! Status codes, the thread's last error message, and the guard every exported function runs
//! its body in (a panic is caught there and becomes [`MecanumStatus::Internal`]: none crosses
//! the boundary).

use std::cell::RefCell;
use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What a call did. Every function that can fail returns one; on anything but
/// `MECANUM_STATUS_OK` it has written nothing to its outputs and `mecanum_last_error()` says
/// why.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MecanumStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument was null (the message names it).
    NullPointer = 1,
    /// An argument is out of its domain: a non-finite number, a limit ≤ 0, an unknown enum
    /// value, robot parameters that the model refuses (the message names the argument and,
    /// for arrays, the index).
    InvalidArgument = 2,
    /// The gains are unusable: malformed JSON, a missing or unknown key, a wrong
    /// `wheel_order` or `format`, a non-finite gain (the message names the key).
    InvalidGains = 3,
    /// The gains have the feed-forward on, which runs in double precision only: there is no
    /// single-precision controller for them.
    FeedforwardNeedsF64 = 4,
    /// A bug in this library, caught at the boundary (the message says where).
    Internal = 5,
}

/// A failed call: its status and message.
#[derive(Debug)]
pub(crate) struct Failure {
    pub(crate) status: MecanumStatus,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(status: MecanumStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        Self::new(MecanumStatus::InvalidArgument, message)
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

pub(crate) fn set_last_error(message: &str) {
    // A message with an interior NUL (from a key in the caller's JSON) is cut there.
    let text = message.split('\0').next().unwrap_or_default();
    let text = CString::new(text).unwrap_or_default();
    // `try_with`: during the thread's teardown the slot is gone, and the message with it.
    let _ = LAST_ERROR.try_with(|cell| *cell.borrow_mut() = text);
}

/// The thread's last error message, as a pointer that stays valid until the next failing
/// call on the same thread (an empty static string while the thread is being torn down).
pub(crate) fn last_error_ptr() -> *const std::ffi::c_char {
    LAST_ERROR
        .try_with(|cell| cell.borrow().as_ptr())
        .unwrap_or(c"".as_ptr())
}

/// Runs `body`, turning its failure or its panic into a status and the thread's message.
pub(crate) fn guard(body: impl FnOnce() -> Result<(), Failure>) -> MecanumStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => MecanumStatus::Ok,
        Ok(Err(failure)) => {
            set_last_error(&failure.message);
            failure.status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_owned());
            set_last_error(&format!(
                "internal error in mecanum-ffi (caught at the boundary; please report it): {what}"
            ));
            MecanumStatus::Internal
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message() -> String {
        LAST_ERROR.with(|cell| cell.borrow().to_str().unwrap_or_default().to_owned())
    }

    /// A panic inside an exported function's body becomes `MECANUM_STATUS_INTERNAL` with its
    /// message, instead of unwinding into C (which aborts the process).
    #[test]
    fn a_panic_is_caught_at_the_boundary() {
        let status = guard(|| {
            let index = std::hint::black_box(1_usize);
            if index > 0 {
                panic!("index {index} out of range");
            }
            Ok(())
        });
        assert_eq!(status, MecanumStatus::Internal);
        assert!(message().contains("index 1 out of range"), "{}", message());
        assert!(
            message().contains("caught at the boundary"),
            "{}",
            message()
        );
    }

    #[test]
    fn failures_set_the_message_and_successes_keep_it() {
        let status = guard(|| Err(Failure::invalid("`x` = 2: expected 1")));
        assert_eq!(status, MecanumStatus::InvalidArgument);
        assert_eq!(guard(|| Ok(())), MecanumStatus::Ok);
        assert_eq!(message(), "`x` = 2: expected 1");
        // A NUL inside a message (from the caller's JSON) cuts it there.
        let _ = guard(|| Err(Failure::invalid("key `a\0b`")));
        assert_eq!(message(), "key `a");
    }
}
