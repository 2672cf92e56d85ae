//! `bake`: see `bake --help`.

fn main() -> std::process::ExitCode {
    bake::cli::main_with_args(std::env::args_os(), &mut std::io::stdout().lock())
}
