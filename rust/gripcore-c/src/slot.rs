//! A Rust value kept in a fixed-size, caller-provided C struct: a tag word that says the
//! struct was initialised, then the value. The C side sees only the storage's size.

use crate::GripcoreStatus;
use core::mem::{align_of, size_of};

/// The tag of an initialised slot (a random constant: zeroed or stale memory is not one).
const LIVE: u64 = 0x6772_6970_636f_7265; // "gripcore"

#[repr(C)]
struct Slot<T> {
    tag: u64,
    value: T,
}

/// Whether a `T` fits in `words` 8-byte words of storage, with the tag.
pub(crate) const fn fits<T>(words: usize) -> bool {
    size_of::<Slot<T>>() <= words * 8 && align_of::<Slot<T>>() <= 8
}

/// Writes `value` into the storage at `p` (any previous content is overwritten).
///
/// # Safety
/// `p` points to writable storage of at least `size_of::<Slot<T>>()` bytes, 8-aligned.
pub(crate) unsafe fn put<T>(p: *mut u64, value: T) {
    // SAFETY: the caller gives storage that `fits` checked at compile time.
    unsafe { p.cast::<Slot<T>>().write(Slot { tag: LIVE, value }) }
}

/// The value in the storage at `p`, if `p` is not null and was initialised by [`put`].
///
/// # Safety
/// `p` is null or points to storage of the slot's size that C owns and no one else uses
/// during the call.
pub(crate) unsafe fn get<'a, T>(p: *mut u64) -> Result<&'a mut T, GripcoreStatus> {
    if p.is_null() {
        return Err(GripcoreStatus::NullPointer);
    }
    // SAFETY: non-null and of the slot's size (the caller's contract); the tag is read
    // before the value is trusted.
    let slot = unsafe { &mut *p.cast::<Slot<T>>() };
    if slot.tag != LIVE {
        return Err(GripcoreStatus::NotInitialised);
    }
    Ok(&mut slot.value)
}

/// Marks the storage at `p` as no longer initialised.
///
/// # Safety
/// As [`get`].
pub(crate) unsafe fn clear(p: *mut u64) {
    if !p.is_null() {
        // SAFETY: the tag is the first word of the storage.
        unsafe { p.write(0) }
    }
}
