//! A run ten times longer does ten times the steps and window shifts with
//! the same memory (heap measured by a counting allocator), apart from what
//! is recorded. (Wall times are benchmarks: `cargo bench`, the user guide.)
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(l.size(), Ordering::Relaxed) + l.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        CURRENT.fetch_sub(l.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Peak heap (bytes) above the start, steps and shifts of a window run.
fn run(distance: f64) -> (usize, usize, usize) {
    let sim = common::load(
        "rough-track-fra4",
        &[
            &format!("run.distance_m={distance}"),
            "output.record_every=1000000",
        ],
    )
    .build()
    .unwrap();
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let mut nm = sim.integrator().unwrap();
    let steps = sim.settings.steps;
    nm.run(steps, &mut []).unwrap();
    let shifts = nm.window().unwrap().shifts();
    (PEAK.load(Ordering::Relaxed) - base, steps, shifts)
}

#[test]
fn ten_times_longer_same_memory() {
    let (m1, s1, k1) = run(10.0);
    let (m10, s10, k10) = run(100.0);
    eprintln!(
        "10 m: {s1} steps, {k1} shifts, peak heap {:.1} kB; 100 m: {s10} steps, {k10} shifts, peak heap {:.1} kB",
        m1 as f64 / 1e3,
        m10 as f64 / 1e3
    );
    assert!((s10 as f64 / s1 as f64 - 10.0).abs() < 1e-9);
    // One shift per bay travelled (0.685 m), ±1 at the ends.
    assert!(
        (k10 as f64 - 10.0 * k1 as f64).abs() <= 11.0,
        "{k1} → {k10}"
    );
    assert!(k10 >= 140);
    // The heap the integration uses does not grow with the run.
    assert!(m10 <= m1 + m1 / 10, "{m1} → {m10} bytes");
}
