//! Soak run: 1,000 headless frames at 128×128, light counts of every type and the mode changing
//! every frame; process memory stays flat (within 10 % after warm-up) and no validation error is
//! raised. (It found lavapipe re-specialising the lighting shaders on uniform loop bounds at every
//! dispatch, which the shaders now read from storage buffers.)

use ltc_render::{wgpu, GpuContext, LightMix, LightType};
use viewer::{DisplayMode, ViewCore, ViewSettings};

/// Resident set size in KiB (Linux).
fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

#[test]
fn thousand_frames_keep_memory_flat() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let mut core = ViewCore::new(
        &gpu.device,
        &gpu.queue,
        wgpu::TextureFormat::Rgba8UnormSrgb,
        (128, 128),
        ViewSettings::default(),
    )
    .expect("core");
    let modes = [DisplayMode::Ltc, DisplayMode::Brdf, DisplayMode::LightCount, DisplayMode::Ltc];
    let mut after_warmup = 0;
    let mut peak = 0;
    for i in 0..1000usize {
        core.settings.display = modes[i % modes.len()];
        core.settings.light_counts =
            LightMix::of(LightType::Point, [0, 1, 17, 100, 250, 64][i % 6] + (i % 7))
                .with(LightType::Spot, [0, 3, 40][i % 3])
                .with(LightType::Directional, i % 2);
        core.settings.animate = true;
        core.frame(&gpu.device, &gpu.queue, (128, 128), 1.0 / 60.0).expect("frame");
        if i % 50 == 0 {
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        }
        if i == 200 {
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            after_warmup = rss_kib();
        }
        if i > 200 {
            peak = peak.max(rss_kib());
        }
    }
    let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
    let end = rss_kib();
    println!("RSS after warm-up {after_warmup} KiB, peak {peak} KiB, end {end} KiB");
    assert!(after_warmup > 0);
    assert!(end as f64 <= after_warmup as f64 * 1.10, "memory grew from {after_warmup} to {end} KiB");
    gpu.check().expect("no validation error");
}
