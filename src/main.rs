//! The `fbs` binary: everything lives in [`fbs::cli`].

fn main() -> std::process::ExitCode {
    fbs::cli::main()
}
