//! `bake-gpu`: the `bake` command with the viewer's wgpu renderer, for `--frames` contact
//! sheets. Everything else is the same as `bake`; see `bake-gpu --help`.

fn main() -> std::process::ExitCode {
    bake::cli::main_with_renderer(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        Some(&viewer::render::offscreen::ContactSheets),
    )
}
