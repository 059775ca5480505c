//! The adapter the GPU tests run on, and the one thread every in-process GPU call of a test binary
//! runs on.
//!
//! - Adapter: Mesa's lavapipe (Vulkan) when wgpu sees a Vulkan adapter, otherwise llvmpipe on GL
//!   (what a machine without a Vulkan driver has), otherwise none: the GPU tests then print one
//!   line and skip. `SLOSHSPH_REQUIRE_VULKAN=1` (set by `.ci/run` after it installs lavapipe)
//!   makes a missing Vulkan adapter a failure, so CI proves the twins on Vulkan.
//! - Thread: the GL backend goes through EGL, and libglvnd keeps per-thread EGL state that it
//!   frees when the thread exits. A thread that exits while the process exits races the library's
//!   own teardown (`double free or corruption`, upstream wgpu #4285). So no test thread calls wgpu
//!   itself: the calls run on one thread that is never joined and never exits, and the device
//!   lives in a static that is never dropped.

use std::sync::OnceLock;
use std::sync::mpsc::{Sender, channel};

/// The environment variable that makes the GPU tests mandatory, on Vulkan.
pub const REQUIRE_VULKAN: &str = "SLOSHSPH_REQUIRE_VULKAN";

type Job = Box<dyn FnOnce() + Send>;

/// Runs `f` on the binary's GPU thread and returns its result; a panic in `f` fails the calling
/// test with the same payload.
pub fn on_gpu_thread<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    thread_local!(static ON_GPU_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) });
    if ON_GPU_THREAD.get() {
        return f();
    }
    static JOBS: OnceLock<Sender<Job>> = OnceLock::new();
    let jobs = JOBS.get_or_init(|| {
        let (tx, rx) = channel::<Job>();
        std::thread::Builder::new()
            .name("gpu".into())
            .spawn(move || {
                ON_GPU_THREAD.set(true);
                for job in rx {
                    job();
                }
            })
            .expect("cannot start the GPU test thread");
        tx
    });
    let (back, result) = channel();
    let job: Job = Box::new(move || {
        let _ = back.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    });
    jobs.send(job).expect("the GPU test thread runs until the process exits");
    match result.recv().expect("the GPU test thread answers every job") {
        Ok(v) => v,
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// The backends of the adapters wgpu sees (Vulkan and GL, as `src/core/engine/gpu/context.rs` asks for).
fn backends() -> Vec<wgpu::Backend> {
    on_gpu_thread(|| {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
        let instance = wgpu::Instance::new(desc);
        pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
            .iter()
            .map(|a| a.get_info().backend)
            .collect()
    })
}

/// A line on stderr that the test harness does not capture (it is shown for passing tests too).
pub fn say(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{line}");
}

fn require_vulkan() -> bool {
    std::env::var(REQUIRE_VULKAN).is_ok_and(|v| v == "1")
}

/// `--adapter` for the GPU tests: "vulkan" (lavapipe or a hardware GPU), else "gl" (llvmpipe),
/// else None after printing, once per test binary, why the GPU tests are skipped.
pub fn adapter() -> Option<&'static str> {
    static CHOICE: OnceLock<Option<&'static str>> = OnceLock::new();
    *CHOICE.get_or_init(|| {
        let seen = backends();
        let pick = if seen.contains(&wgpu::Backend::Vulkan) {
            Some("vulkan")
        } else if require_vulkan() {
            panic!(
                "{REQUIRE_VULKAN}=1 but wgpu sees no Vulkan adapter (adapters: {seen:?}); \
                 install mesa-vulkan-drivers for lavapipe"
            );
        } else if seen.contains(&wgpu::Backend::Gl) {
            Some("gl")
        } else {
            None
        };
        match pick {
            Some(a) => say(&format!("GPU tests run on the {a} adapter (wgpu sees {seen:?})")),
            None => say(&format!(
                "GPU tests skipped: wgpu sees no adapter (no Vulkan or GL driver); \
                 {REQUIRE_VULKAN}=1 makes this a failure"
            )),
        }
        pick
    })
}

/// Whether wgpu sees an OpenGL adapter (llvmpipe), for the test that holds GL to the CPU's bits.
pub fn has_gl() -> bool {
    static GL: OnceLock<bool> = OnceLock::new();
    *GL.get_or_init(|| backends().contains(&wgpu::Backend::Gl))
}
