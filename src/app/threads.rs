//! The `--threads` rule of every command that runs a case (`run`, `bench`, `sweep`, `sweep
//! run-one`): from 1 to 4 × the cores; more only slows a run down, and very many threads cannot
//! start.

/// The thread count to use, or the refusal (exit 2) in words.
pub fn count(threads: Option<usize>) -> Result<usize, String> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let n = threads.unwrap_or(cores);
    if n == 0 || n > 4 * cores {
        return Err(format!("--threads {n} is not allowed: from 1 to {} (4 × the {cores} cores)", 4 * cores));
    }
    Ok(n)
}
