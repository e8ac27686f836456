//! The `acs3d` binary: everything lives in the library; see `acs3d --help`.

fn main() -> std::process::ExitCode {
    acs3d::app::main()
}
