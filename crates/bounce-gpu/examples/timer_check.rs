//! Prints what bounce finds of this device's timestamp queries: what `Gpu::pass_timers` decides,
//! and the known-work check it runs on hardware devices (run here whatever the device).
//!
//! `cargo run -p bounce-gpu --example timer_check` (WGPU_BACKEND picks the backend).

fn main() -> Result<(), bounce_gpu::GpuError> {
    let gpu = bounce_gpu::Gpu::new(&Default::default())?;
    println!("device: {}", gpu.description());
    let decided = gpu.pass_timers();
    println!(
        "decided:    compute {:?}, render {:?}",
        decided.compute, decided.render
    );
    let known = bounce_gpu::timer_check::check_known_work(&gpu);
    println!(
        "known work: compute {:?}, render {:?}",
        known.compute, known.render
    );
    Ok(())
}
