//! The `fbs` binary: everything lives in [`fbs::cli`].

/// The allocator the benches use too ([`mimalloc`]: see Cargo.toml).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    fbs::cli::main()
}
