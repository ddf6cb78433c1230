//! The C heap's trimming, which a CPU adapter turns into a cost of every frame.
//!
//! Mesa's lavapipe (llvmpipe) takes the memory it bins a frame's triangles and vertices into from
//! the C heap and frees it when the frame is done. glibc hands freed memory at the top of a heap
//! back to the system as soon as it exceeds the heap's trim threshold (128 KiB by default), so
//! the next frame gets it back page by page through page faults, each page zeroed by the kernel:
//! on lavapipe that was about half of a frame of the built-in scene ([`keep_freed_memory`];
//! docs/measurements.md). A GPU driver keeps its memory on the device: there it changes nothing.

/// How much freed memory [`keep_freed_memory`] lets each heap keep at its top: 256 MiB.
pub const TRIM_THRESHOLD: usize = 256 << 20;

/// Lets the C allocator keep up to [`TRIM_THRESHOLD`] bytes of freed memory at the top of each
/// heap instead of returning it to the system, unless the environment sets
/// `MALLOC_TRIM_THRESHOLD_` (which glibc then reads itself). Process-wide, so a binary's choice,
/// not a library's: call it first in `main`. The crate's binaries (the viewer, the `ltc-render`
/// CLI, the light-count sweep) do. Returns whether the setting was applied: `false` where the C
/// library is not glibc, or where the variable is set.
///
/// ```
/// // First in `main`, before the device is made:
/// let applied = ltc_render::heap::keep_freed_memory();
/// let glibc = cfg!(all(target_os = "linux", target_env = "gnu"));
/// assert_eq!(applied, glibc && std::env::var_os("MALLOC_TRIM_THRESHOLD_").is_none());
/// ```
pub fn keep_freed_memory() -> bool {
    if std::env::var_os("MALLOC_TRIM_THRESHOLD_").is_some() {
        return false;
    }
    set_trim_threshold(TRIM_THRESHOLD)
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn set_trim_threshold(bytes: usize) -> bool {
    let Ok(value) = libc::c_int::try_from(bytes) else {
        return false;
    };
    // SAFETY: mallopt sets one of glibc's allocator parameters under the allocator's own lock; it
    // touches no memory of the caller's.
    unsafe { libc::mallopt(libc::M_TRIM_THRESHOLD, value) == 1 }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn set_trim_threshold(_bytes: usize) -> bool {
    false
}
