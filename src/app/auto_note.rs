//! What `--backend auto` says when it takes the CPU. `auto` looks for a GPU on Vulkan, Metal and
//! DX12 only: initialising GL (EGL) in the run's process made completed runs crash at exit
//! (upstream wgpu #4285). So when it finds none, the GL adapters (llvmpipe, usually) are asked of
//! a child process, `sloshsph adapters`, whose GL state ends with it, and the note names them
//! instead of claiming that wgpu sees no adapter.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The note of a run whose core said `core_note`.
pub fn note(core_note: String) -> String {
    if !core_note.contains("sees no adapter") {
        return core_note;
    }
    match gl_adapters() {
        Some(gl) if !gl.is_empty() => format!(
            "auto: no hardware GPU (no Vulkan, Metal or DX12 adapter; wgpu sees only {} on GL, a software adapter: --backend gpu runs there); using the CPU backend",
            gl.join(", ")
        ),
        _ => "auto: wgpu sees no adapter (no GPU driver and no software Vulkan/GL); using the CPU backend".to_string(),
    }
}

/// The names of the GL adapters `sloshsph adapters` lists (None when it could not be asked
/// within a few seconds).
fn gl_adapters() -> Option<Vec<String>> {
    let exe = std::env::current_exe().ok()?;
    let mut child = Command::new(exe)
        .arg("adapters")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let deadline = Instant::now() + Duration::from_secs(10);
    while child.try_wait().ok()?.is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    Some(
        text.lines()
            .filter(|l| l.contains("— backend Gl"))
            .filter_map(|l| l.split(" — ").next())
            .map(str::to_string)
            .collect(),
    )
}
