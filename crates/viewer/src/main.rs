//! The interactive viewer is not built yet: this binary says so and points to the headless tool.

fn main() -> anyhow::Result<()> {
    // Reference the renderer so the crate keeps building against its API.
    let _ = ltc_render::ShadingMode::ALL;
    anyhow::bail!(
        "the interactive viewer is not built yet; render and compare LTC and BRDF headless with \
         `cargo run --release -p ltc-render --bin ltc-render -- --compare --out frame`"
    )
}
