//! Node hierarchies at the sizes glTF allows and hostile files use: a 100,000-deep chain and a
//! 1,000,000-node wide tree load without recursion on the call stack, within a stated time and
//! a stated peak of heap memory (counted by this test binary's allocator).
//!
//! The bounds, with a wide margin over what the 2-core CI machine measures (docs/measurements.md:
//! ~37 ms and 43 MiB for the chain, ~0.33 s and 376 MiB for the tree, release build):
//! - chain of 100,000 nodes (a 4.6 MB file): under 10 s and 512 MiB of peak heap;
//! - wide tree of 1,000,000 nodes (a 9.9 MB file): under 30 s and 2 GiB of peak heap.
//!
//! They run one after the other in one test, so that the peak of one is not the other's.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

#[path = "common/hierarchy.rs"]
mod hierarchy;
use hierarchy::{chain, wide};

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Loads `json` on a thread with a small call stack (256 KiB: a recursive walk overflows it
/// within a few thousand levels), returning the scene, the time and the peak heap in bytes.
fn load_measured(json: String, name: &'static str) -> (ltc_render::Scene, Duration, usize) {
    std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || {
            PEAK.store(IN_USE.load(Ordering::Relaxed), Ordering::Relaxed);
            let before = IN_USE.load(Ordering::Relaxed);
            let start = Instant::now();
            let loaded = ltc_render::gltf::load_slice(json.as_bytes(), None, name)
                .unwrap_or_else(|e| panic!("{name} does not load: {e}"));
            let took = start.elapsed();
            drop(json);
            (loaded.scene, took, PEAK.load(Ordering::Relaxed) - before)
        })
        .expect("thread")
        .join()
        .expect("the load did not panic")
}

#[test]
fn deep_chains_and_wide_trees_load_in_bounded_time_and_memory() {
    const MIB: usize = 1 << 20;

    let (scene, took, peak) = load_measured(chain(100_000), "chain.gltf");
    eprintln!("100,000-deep chain: {took:.2?}, peak heap {} MiB", peak / MIB);
    assert_eq!(scene.instances.len(), 1, "the deepest node's quad is drawn");
    assert_eq!(scene.lights.len(), 1, "and its light");
    // 100,000 steps of 1e-5 m: the light sits 1 m along +x (f32 sums, so to 1e-3).
    assert!((scene.lights[0].position.x - 1.0).abs() < 1e-3, "{:?}", scene.lights[0].position);
    assert!(took < Duration::from_secs(10), "the chain took {took:?}");
    assert!(peak < 512 * MIB, "the chain peaked at {} MiB", peak / MIB);

    let (scene, took, peak) = load_measured(wide(1_000_000), "wide.gltf");
    eprintln!("1,000,000-node wide tree: {took:.2?}, peak heap {} MiB", peak / MIB);
    assert_eq!(scene.instances.len(), 1);
    assert!(took < Duration::from_secs(30), "the wide tree took {took:?}");
    assert!(peak < 2048 * MIB, "the wide tree peaked at {} MiB", peak / MIB);
}

#[test]
fn a_cycle_deep_in_a_chain_is_an_error() {
    // The deepest node names the root as its child: a cycle 10,000 nodes long.
    let json = chain(10_000).replace(
        r#""mesh":0,"extensions":{"KHR_lights_punctual":{"light":0}}}"#,
        r#""mesh":0,"children":[0]}"#,
    );
    let e = std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || ltc_render::gltf::load_slice(json.as_bytes(), None, "cycle.gltf").map(|_| ()))
        .expect("thread")
        .join()
        .expect("no panic")
        .expect_err("a cycle is refused");
    assert!(e.to_string().contains("node 0 is its own ancestor"), "{e}");
}
