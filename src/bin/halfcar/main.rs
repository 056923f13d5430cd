//! `halfcar` command-line tool over the library: runs a configuration, the
//! paper's study, or the deterministic analysis of the mean vehicle.
//! Exit status 2 and one message on stderr for bad input, 3 for a numerical
//! failure, 4 for an internal error (a bug).

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

/// The CLI needs threads and files; a wasm build of the crate (the page's
/// library) compiles this binary as an empty stub.
#[cfg(target_arch = "wasm32")]
fn main() {}
