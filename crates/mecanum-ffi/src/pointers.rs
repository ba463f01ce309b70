//! The caller's pointers: null checks, then reads and writes of fixed-size arrays, handles and
//! C strings. The only module besides the exported functions' that uses `unsafe`, each block
//! with its reason; every function here is `unsafe` and states what its caller (an exported
//! function, passing on its own C caller's promise) guarantees.

// The ABI needs it: the caller's raw pointers are dereferenced here, after a null check.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char};

use crate::status::{Failure, MecanumStatus};

fn null(name: &str) -> Failure {
    Failure::new(
        MecanumStatus::NullPointer,
        format!("`{name}` is a null pointer"),
    )
}

/// Reads `N` values from `ptr`.
///
/// # Safety
/// `ptr` is null or points to `N` readable, initialized values of `T`.
pub(crate) unsafe fn read<T: Copy, const N: usize>(
    ptr: *const T,
    name: &str,
) -> Result<[T; N], Failure> {
    if ptr.is_null() {
        return Err(null(name));
    }
    // SAFETY: not null, and the caller guarantees N readable values; unaligned reads are
    // allowed so that a packed buffer works too.
    Ok(unsafe { ptr.cast::<[T; N]>().read_unaligned() })
}

/// Writes `values` to `ptr`.
///
/// # Safety
/// `ptr` is null or points to room for `N` values of `T`.
pub(crate) unsafe fn write<T: Copy, const N: usize>(
    ptr: *mut T,
    values: [T; N],
    name: &str,
) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(null(name));
    }
    // SAFETY: not null, and the caller guarantees room for N values.
    unsafe { ptr.cast::<[T; N]>().write_unaligned(values) };
    Ok(())
}

/// Writes one value to `ptr`.
///
/// # Safety
/// `ptr` is null or points to room for a `T`.
pub(crate) unsafe fn write_one<T>(ptr: *mut T, value: T, name: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(null(name));
    }
    // SAFETY: not null, and the caller guarantees room for a T.
    unsafe { ptr.write_unaligned(value) };
    Ok(())
}

/// The object behind a handle.
///
/// # Safety
/// `ptr` is null or a handle this library returned and that was not freed, not used by
/// another thread during the call.
pub(crate) unsafe fn handle<'a, T>(ptr: *const T, name: &str) -> Result<&'a T, Failure> {
    // SAFETY: a live handle is a valid, aligned `Box<T>` allocation (from `into_handle`).
    unsafe { ptr.as_ref() }.ok_or_else(|| null(name))
}

/// The object behind a handle, mutably.
///
/// # Safety
/// As [`handle`], and no other reference to it is alive during the call.
pub(crate) unsafe fn handle_mut<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: as `handle`; the caller does not share it during the call.
    unsafe { ptr.as_mut() }.ok_or_else(|| null(name))
}

/// Stores `value` in a new handle written to `out` (checked for null first, so that nothing
/// leaks).
///
/// # Safety
/// `out` is null or points to room for a pointer.
pub(crate) unsafe fn into_handle<T>(out: *mut *mut T, value: T, name: &str) -> Result<(), Failure> {
    if out.is_null() {
        return Err(null(name));
    }
    let raw = Box::into_raw(Box::new(value));
    // SAFETY: not null, and the caller guarantees room for a pointer.
    unsafe { out.write_unaligned(raw) };
    Ok(())
}

/// Frees a handle (null is ignored).
///
/// # Safety
/// `ptr` is null or a handle this library returned, not freed before and not used after.
pub(crate) unsafe fn free_handle<T>(ptr: *mut T) {
    if !ptr.is_null() {
        // SAFETY: a live handle is a `Box<T>` from `into_handle`, freed once.
        drop(unsafe { Box::from_raw(ptr) });
    }
}

/// A NUL-terminated UTF-8 string.
///
/// # Safety
/// `ptr` is null or points to a NUL-terminated string that stays alive during the call.
pub(crate) unsafe fn c_str<'a>(ptr: *const c_char, name: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(null(name));
    }
    // SAFETY: not null, NUL-terminated by the caller's guarantee.
    let text = unsafe { CStr::from_ptr(ptr) };
    text.to_str()
        .map_err(|e| Failure::invalid(format!("`{name}` is not UTF-8: {e}")))
}
